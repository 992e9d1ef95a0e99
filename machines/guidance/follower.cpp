#include "machines/guidance/follower.hpp"

#include <cmath>

#include "runtime/fault.hpp"
#include "msg/units.hpp"

namespace ugv::guidance {
namespace {

constexpr double kFarClearanceM = 1e9;

// The direction a vector points in, as an NF heading.
double heading_of(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

}  // namespace

void Follower::on_release() {
  const rt::Release& r = current_release();
  waypoints_ = waypoints.bound() ? &waypoints.read(r.tick).value : nullptr;
  vt_ = vt.bound() ? &vt.read(r.tick).value : nullptr;
  field_ = field.get();
  sense(r);
  update_progress(r);
  // After the progress of the period that ends now has been counted.
  sensed_.stalled = stall_ticks_ >= ticks_from_s(params_.stall_time_s, params_.base_tick_s);
  sensed_.can_switch = switches_ < params_.max_side_switches;
  sweep_known_ = false;
}

void Follower::after_rules() {
  const uint32_t tick = current_release().tick;
  compute_command(state(), tick);
  command_.mode = state() == State::Pursue   ? msg::GuidanceMode::Pursue
                  : state() == State::Skirt  ? msg::GuidanceMode::Skirt
                  : state() == State::Escape ? msg::GuidanceMode::Escape
                                             : msg::GuidanceMode::Stopped;
  command_out.write(tick, command_);
}

void Follower::sense(const rt::Release& r) {
  Sensed s{};
  s.clearance_m = kFarClearanceM;
  if (pose.bound()) {
    const msg::Pose& p = pose.read(r.tick).value;
    s.pose_ok = p.valid && finite(p.position_m()) && std::isfinite(p.heading_rad) &&
                fresh(r.tick, p.stamp_tick, ticks_from_s(params_.pose_max_age_s, params_.base_tick_s));
    if (s.pose_ok) {
      s.p_nf_m = p.position_m();
      s.heading_rad = p.heading_rad;
    }
  }
  s.stop = waypoints_ != nullptr && waypoints_->stop;
  const bool mission = waypoints_ != nullptr && waypoints_->active;
  const bool vt_ok = vt_ != nullptr && vt_->active && finite(vt_->p_nf_m);
  s.ready = s.pose_ok && mission && vt_ok;
  s.plan_changed = !(plan_key() == trapped_key_);
  if (s.ready) {
    s.vt_nf_m = vt_->p_nf_m;
    s.vt_distance_m = (s.vt_nf_m - s.p_nf_m).norm();
    s.vt_bearing_rad = bearing_rad(s.p_nf_m, s.vt_nf_m);
  }
  s.clear = true;
  if (s.ready && field_ != nullptr) {
    const double f_r = field_->restricted_level();
    const double f = field_->value(s.p_nf_m);
    s.grad = field_->gradient(s.p_nf_m);
    const double g = s.grad.norm();
    if (!(f_r > 0.0) || !std::isfinite(f_r) || !std::isfinite(f)) {
      // A map that cannot say where the vehicle is safe: hold, as without a pose.
      s.ready = false;
      sensed_ = s;
      return;
    }
    s.inside = f >= f_r;
    s.flat = !(f > 0.0) || !std::isfinite(g) || !(g >= params_.flat_gradient_per_m * f);
    if (!(f > 0.0)) {
      s.clearance_m = kFarClearanceM;
    } else if (s.flat) {
      s.clearance_m = 0.0;  // no estimate at a saddle or peak: be as slow as on the boundary
    } else {
      // One Newton step on ln f towards the level ln f_r: the distance to the
      // restricted boundary along the gradient. For one isotropic Gaussian it is
      // (d² − ρ²)/(2d), i.e. d − ρ to first order, whatever σ is.
      s.clearance_m = -std::log(f / f_r) * f / g;
    }
    // The direct course to the VT, up to the look-ahead (never past the VT).
    const double reach_m = s.vt_distance_m < params_.lookahead_m ? s.vt_distance_m : params_.lookahead_m;
    const Eigen::Vector2d u = heading_vector(s.vt_bearing_rad);
    const uint8_t n = params_.course_samples == 0 ? 1
                      : params_.course_samples > kMaxCourseSamples ? kMaxCourseSamples
                                                                   : params_.course_samples;
    const double clear_level = params_.clear_level_fraction * f_r;
    for (uint8_t i = 1; i <= n; ++i) {
      const double fi = field_->value(s.p_nf_m + (reach_m * i / n) * u);
      if (fi >= f_r || std::isnan(fi)) s.blocked = true;
      if (!(fi < clear_level)) s.clear = false;
    }
  }
  sensed_ = s;
}

Follower::PlanKey Follower::plan_key() const {
  PlanKey k{};
  if (waypoints_ != nullptr) {
    k.generation = waypoints_->generation;
    k.index = waypoints_->index;
    k.stop = waypoints_->stop;
  }
  return k;
}

// Progress is judged on the state the vehicle drove in during the period that
// ends now; it needs a pose, and a fresh waypoint starts the judgement afresh.
void Follower::update_progress(const rt::Release& r) {
  if (!sensed_.pose_ok || waypoints_ == nullptr) return;
  const double distance_m = (sensed_.p_nf_m - waypoints_->current_nf_m).norm();
  const PlanKey key = plan_key();
  if (!have_best_ || !(key == progress_key_)) {
    progress_key_ = key;
    have_best_ = true;
    best_distance_m_ = distance_m;
    stall_ticks_ = 0;
    switches_ = 0;
    return;
  }
  const State s = state();
  if (s != State::Pursue && s != State::Skirt && s != State::Escape) return;
  if (distance_m < best_distance_m_ - params_.progress_m) {
    best_distance_m_ = distance_m;
    stall_ticks_ = 0;
    switches_ = 0;
  } else {
    stall_ticks_ += r.period_ticks;
  }
}

// The committed side made no progress; try the other one.
void Follower::switch_side() {
  side_ = static_cast<int8_t>(-side_);
  ++switches_;
  ++switches_total_;
  stall_ticks_ = 0;
}

void Follower::count_trap() {
  ++traps_;
  trapped_key_ = plan_key();
  side_ = 0;
}

void Follower::choose_side() {
  if (side_ != 0) return;  // kept from skirting before (Escape, Hold), or just switched
  // The side whose sweep turns less from the VT bearing (at the skirting level,
  // else out of the restricted area); on an exact tie, or with no way open on
  // either side, the right-hand pass, so the choice is deterministic.
  int open_right = -1, open_left = -1;
  const int right = sweep_steps(1, open_right);
  const int left = sweep_steps(-1, open_left);
  const int r = right >= 0 ? right : open_right;
  const int l = left >= 0 ? left : open_left;
  side_ = 1;
  if (l >= 0 && (r < 0 || l < r)) side_ = -1;
  sweep_steps_ = side_ > 0 ? r : l;
  sweep_known_ = true;
}

double Follower::cruise_factor() const {
  const FollowerParams& p = params_;
  const double span_m = p.slow_radius_m - p.vt_proximity_m;
  const double proximity =
      span_m > 0.0 ? clamp((sensed_.vt_distance_m - p.vt_proximity_m) / span_m, 0.0, 1.0)
                   : (sensed_.vt_distance_m > p.vt_proximity_m ? 1.0 : 0.0);
  const double exposure =
      p.slow_clearance_m > 0.0 ? clamp(sensed_.clearance_m / p.slow_clearance_m, 0.0, 1.0) : 1.0;
  return proximity * (p.min_speed_fraction + (1.0 - p.min_speed_fraction) * exposure);
}

void Follower::compute_command(State now, uint32_t tick) {
  msg::GuidanceCommand c{};
  c.stamp_tick = tick;
  c.stop = sensed_.stop;
  c.valid = true;
  // Standing still: hold the heading the vehicle has (no turning on the spot
  // towards a target it is not going to drive to).
  c.heading_rad = sensed_.pose_ok ? msg::wrap_pi(sensed_.heading_rad) : command_.heading_rad;
  c.speed_mps = 0.0;
  const bool at_vt = sensed_.vt_distance_m < params_.vt_proximity_m;
  switch (now) {
    case State::Pursue:
      if (!at_vt) {
        c.heading_rad = msg::wrap_pi(sensed_.vt_bearing_rad);
        c.speed_mps = params_.cruise_speed_mps * cruise_factor();
      }
      break;
    case State::Skirt:
      if (!at_vt) {
        c.heading_rad = msg::wrap_pi(skirt_heading());
        c.speed_mps = params_.cruise_speed_mps * cruise_factor();
      }
      break;
    case State::Escape:
      c.heading_rad = msg::wrap_pi(sensed_.flat ? least_exposure_heading() : heading_of(-sensed_.grad));
      c.speed_mps = params_.escape_speed_mps;
      break;
    case State::Hold:
    case State::Trapped:
    case State::Stopped:
      break;
  }
  command_ = c;
}

// The sweep towards the committed side (see the header): the first heading at
// the skirting level, else the first out of the restricted area, else the least
// exposed one.
double Follower::skirt_heading() {
  int k = sweep_steps_;
  if (!sweep_known_) {
    int open_steps = -1;
    const int steps = sweep_steps(side_, open_steps);
    k = steps >= 0 ? steps : open_steps;
  }
  sweep_known_ = false;
  if (k < 0) return least_exposure_heading();
  return sensed_.vt_bearing_rad + static_cast<double>(side_) * (2.0 * msg::kPi * k / skirt_step_count());
}

uint8_t Follower::skirt_step_count() const {
  return params_.skirt_headings < 4 ? 4
         : params_.skirt_headings > kMaxCandidates ? kMaxCandidates
                                                   : params_.skirt_headings;
}

// Bounded: at most skirt_headings rays of skirt_ray_samples values, each ray given
// up at its first sample in the restricted area.
int Follower::sweep_steps(int8_t side, int& open_steps) const {
  open_steps = -1;
  if (field_ == nullptr) return 0;
  const double f_r = field_->restricted_level();
  const double level = params_.skirt_level_fraction * f_r;
  const uint8_t n = skirt_step_count();
  for (uint8_t k = 0; k < n; ++k) {
    const double highest = ray_highest(sensed_.vt_bearing_rad + static_cast<double>(side) * (2.0 * msg::kPi * k / n), f_r);
    if (!(highest < f_r)) continue;
    if (open_steps < 0) open_steps = k;
    if (highest < level) return k;
  }
  return -1;
}

// The highest exposure along the ray of the look-ahead, or the first value at or
// above `give_up` (NaN counts as above).
double Follower::ray_highest(double heading_rad, double give_up) const {
  const Eigen::Vector2d u = heading_vector(heading_rad);
  const uint8_t n = params_.skirt_ray_samples == 0 ? 1
                    : params_.skirt_ray_samples > kMaxCourseSamples ? kMaxCourseSamples
                                                                    : params_.skirt_ray_samples;
  double highest = 0.0;
  for (uint8_t i = 1; i <= n; ++i) {
    const double f = field_->value(sensed_.p_nf_m + (params_.lookahead_m * i / n) * u);
    if (!(f < give_up)) return std::isnan(f) ? give_up : f;
    if (f > highest) highest = f;
  }
  return highest;
}

// Candidate headings evenly spaced, starting at the VT bearing; each scored by the
// highest exposure on a short ray; the lowest wins, ties to the one nearer the VT
// bearing. Bounded: candidate_headings × kCandidateSamples field evaluations.
double Follower::least_exposure_heading() const {
  const double beta = sensed_.vt_bearing_rad;
  if (field_ == nullptr) return beta;
  const uint8_t k_count = params_.candidate_headings < 2 ? 2
                          : params_.candidate_headings > kMaxCandidates ? kMaxCandidates
                                                                        : params_.candidate_headings;
  double best_heading = beta;
  double best_score = 0.0;
  double best_offset = 0.0;
  for (uint8_t k = 0; k < k_count; ++k) {
    const double offset = msg::wrap_pi(2.0 * msg::kPi * k / k_count);
    const double psi = beta + offset;
    const Eigen::Vector2d u = heading_vector(psi);
    double score = 0.0;
    for (uint8_t j = 1; j <= kCandidateSamples; ++j) {
      const double f = field_->value(sensed_.p_nf_m + (params_.lookahead_m * j / kCandidateSamples) * u);
      if (f > score || !std::isfinite(f)) score = std::isfinite(f) ? f : 1e300;
    }
    // Equal up to rounding (mirror-image rays): the smaller turn from the VT bearing.
    const double tie = 1e-9 * (best_score > score ? best_score : score);
    const bool better = score < best_score - tie ||
                        (score <= best_score + tie && std::fabs(offset) < std::fabs(best_offset));
    if (k == 0 || better) {
      best_heading = psi;
      best_score = score;
      best_offset = offset;
    }
  }
  return best_heading;
}

}  // namespace ugv::guidance

UGV_REGISTER_MACHINE(ugv::guidance::Follower);
