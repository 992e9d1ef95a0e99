#include "machines/dead_reckoning/dead_reckoning.hpp"

#include <cmath>

#include "machines/guidance/types.hpp"
#include "msg/units.hpp"

namespace ugv::dead_reckoning {

// The same wrap as guidance's: (−π, π], a step within a turn, remainder()
// beyond (exact, no drift from repeated ±2π).

namespace {
// sin(h)/h: the chord of an arc of length d that turns by 2h is d·sin(h)/h.
double chord_factor(double half_turn_rad) {
  const double h2 = half_turn_rad * half_turn_rad;
  // The series: rounding-free near 0, and to h^6 within 3e-14 below 0.1 rad (a
  // release turns far less), where the library's sine costs thousands of
  // instructions in software double.
  if (h2 < 1e-2) return 1.0 - h2 * (1.0 / 6.0 - h2 * (1.0 / 120.0 - h2 * (1.0 / 5040.0)));
  return std::sin(half_turn_rad) / half_turn_rad;
}
}  // namespace

DeadReckoning::DeadReckoning(const DeadReckoningParams& params, const char* instance_name)
    : PolledMachine(instance_name, State::WaitingForCompass), params_(params) {
  // Keep the parameters inside what the history can serve.
  const uint8_t max_window = kHistory - 1;
  if (params_.speed_window_releases < 1) params_.speed_window_releases = 1;
  if (params_.speed_window_releases > max_window) params_.speed_window_releases = max_window;
  if (params_.compass_lost_ticks < params_.compass_fresh_ticks) {
    params_.compass_lost_ticks = params_.compass_fresh_ticks;
  }
  // Multiplications per release instead of divisions (each ~250 instructions in
  // software double on the target).
  left_m_per_count_ = 1.0 / params_.left_counts_per_m;
  right_m_per_count_ = 1.0 / params_.right_counts_per_m;
  inv_track_width_ = 1.0 / params_.track_width_m;
}

void DeadReckoning::set_encoders(const msg::EncoderCounts& counts) {
  counts_ = counts;
  counts_pending_ = true;
}

void DeadReckoning::set_compass(const msg::CompassSample& sample) {
  compass_ = sample;
  compass_pending_ = true;
}

void DeadReckoning::set_pose(double x_m, double y_m, double heading_rad) {
  const double dx = x_m - x_m_, dy = y_m - y_m_;
  x_m_ = x_m;
  y_m_ = y_m;
  heading_rad_ = msg::wrap_pi(heading_rad);
  for (Entry& e : history_) {
    e.x_m += dx;
    e.y_m += dy;
  }
  pose_.x_m = x_m_;
  pose_.y_m = y_m_;
  pose_.heading_rad = heading_rad_;
}

void DeadReckoning::shift_position(double dx_m, double dy_m) {
  x_m_ += dx_m;
  y_m_ += dy_m;
  // Later fixes are compared with the history: it must carry the correction too,
  // or the same error would be corrected twice.
  for (Entry& e : history_) {
    e.x_m += dx_m;
    e.y_m += dy_m;
  }
  pose_.x_m = x_m_;
  pose_.y_m = y_m_;
  if (started_) pose_out.write(now_, pose_);
}

const DeadReckoning::Entry& DeadReckoning::entry(uint8_t back) const {
  return history_[(newest_ + kHistory - back) % kHistory];
}

bool DeadReckoning::position_at(uint32_t tick, double& x_m, double& y_m) const {
  if (count_ == 0) return false;
  const Entry& newest = entry(0);
  if (static_cast<int32_t>(tick - newest.tick) > 0) return false;
  for (uint8_t i = 0; i < count_; ++i) {
    const Entry& e = entry(i);
    const int32_t after = static_cast<int32_t>(tick - e.tick);
    if (after < 0) continue;
    if (i == 0 || after == 0) {
      x_m = e.x_m;
      y_m = e.y_m;
      return true;
    }
    const Entry& later = entry(static_cast<uint8_t>(i - 1));
    const double f = static_cast<double>(after) / static_cast<double>(static_cast<int32_t>(later.tick - e.tick));
    x_m = e.x_m + f * (later.x_m - e.x_m);
    y_m = e.y_m + f * (later.y_m - e.y_m);
    return true;
  }
  return false;
}

double DeadReckoning::encoder_heading_at(uint32_t tick) const {
  // A sample from before the history (or before the start) takes the oldest
  // entry: nothing is known of the turn before it.
  for (uint8_t i = 0; i < count_; ++i) {
    const Entry& e = entry(i);
    const int32_t after = static_cast<int32_t>(tick - e.tick);
    if (after < 0) continue;
    if (i == 0 || after == 0) return e.encoder_heading_rad;
    const Entry& later = entry(static_cast<uint8_t>(i - 1));
    const double f = static_cast<double>(after) / static_cast<double>(static_cast<int32_t>(later.tick - e.tick));
    return msg::wrap_pi(e.encoder_heading_rad + f * msg::wrap_pi(later.encoder_heading_rad - e.encoder_heading_rad));
  }
  return count_ > 0 ? entry(static_cast<uint8_t>(count_ - 1)).encoder_heading_rad : encoder_heading_rad_;
}

void DeadReckoning::read_ports() {
  if (encoders.bound()) {
    const rt::Sample<msg::EncoderCounts>& s = encoders.read(now_);
    if (s.seq != 0 && s.seq != encoder_seq_) {
      encoder_seq_ = s.seq;
      set_encoders(s.value);
    }
  }
  if (compass.bound()) {
    const rt::Sample<msg::CompassSample>& s = compass.read(now_);
    if (s.seq != 0 && s.seq != compass_seq_) {
      compass_seq_ = s.seq;
      set_compass(s.value);
    }
  }
}

// Called after the encoders' turn of this release has been added to the
// encoder heading (and its history entry written).
void DeadReckoning::apply_compass(double encoder_turn_rad) {
  if (!compass_pending_) {
    heading_rad_ = msg::wrap_pi(heading_rad_ + encoder_turn_rad);
    return;
  }
  compass_pending_ = false;
  const int64_t sample_age = age(compass_.sample_tick);
  const int64_t future_slack = static_cast<int64_t>(current_release().period_ticks);
  if (!std::isfinite(compass_.heading_rad) || sample_age < -future_slack ||
      sample_age > static_cast<int64_t>(params_.compass_fresh_ticks)) {
    ++compass_rejected_;
    heading_rad_ = msg::wrap_pi(heading_rad_ + encoder_turn_rad);
    return;
  }
  // The compass at its sample time, advanced by what the tracks turned since.
  const double turned_since = msg::wrap_pi(encoder_heading_rad_ - encoder_heading_at(compass_.sample_tick));
  heading_rad_ = msg::wrap_pi(compass_.heading_rad + params_.compass_offset_rad + turned_since);
  // A sample newer than the last used one decides freshness; an older one
  // (reordered on the bus) still corrects the heading but does not refresh it.
  if (!has_compass_ || static_cast<int32_t>(compass_.sample_tick - last_compass_tick_) > 0) {
    last_compass_tick_ = compass_.sample_tick;
  }
  has_compass_ = true;
  ++compass_used_;
}

// The heading moves by a small angle from one release to the next, so its
// cosine and sine are the last ones turned by that angle (guidance::cos_sin's
// series) instead of the library's, which take
// thousands of instructions in software double; the library's every 64th time,
// and after a larger jump, so rounding cannot build up.
void DeadReckoning::cos_sin(double angle_rad, double& c, double& s) {
  const double d = msg::wrap_pi(angle_rad - trig_rad_);
  if (trig_valid_ && trig_steps_ < 64 && d > -0.1 && d < 0.1) {
    double cd = 1.0, sd = 0.0;
    guidance::cos_sin(d, cd, sd);
    c = trig_cos_ * cd - trig_sin_ * sd;
    s = trig_sin_ * cd + trig_cos_ * sd;
    ++trig_steps_;
  } else {
    c = std::cos(angle_rad);
    s = std::sin(angle_rad);
    trig_steps_ = 0;
    trig_valid_ = std::isfinite(c) && std::isfinite(s);
  }
  trig_rad_ = angle_rad;
  trig_cos_ = c;
  trig_sin_ = s;
}

void DeadReckoning::on_release() {
  now_ = current_release().tick;
  read_ports();
  if (!started_) {
    started_ = true;
    first_tick_ = now_;
    last_tick_ = now_;
  }
  const double dt_s = static_cast<double>(static_cast<int32_t>(now_ - last_tick_)) * params_.base_tick_s;
  last_tick_ = now_;

  // Track travel since the last release.
  double d_left_m = 0.0, d_right_m = 0.0;
  pose_.valid = counts_pending_;  // fresh counts in this release
  if (counts_pending_) {
    counts_pending_ = false;
    if (have_counts_) {
      const int16_t dl = static_cast<int16_t>(static_cast<uint16_t>(counts_.left - previous_counts_.left));
      const int16_t dr = static_cast<int16_t>(static_cast<uint16_t>(counts_.right - previous_counts_.right));
      d_left_m = dl * left_m_per_count_;
      d_right_m = dr * right_m_per_count_;
      // More than the track can drive (plus a count of quantisation) is a
      // counter fault: drop the step rather than teleport the vehicle.
      const double limit_m = params_.max_track_speed_mps * dt_s;
      if (std::fabs(d_left_m) > limit_m + std::fabs(left_m_per_count_) ||
          std::fabs(d_right_m) > limit_m + std::fabs(right_m_per_count_)) {
        ++encoder_faults_;
        d_left_m = 0.0;
        d_right_m = 0.0;
      }
    }
    previous_counts_ = counts_;
    have_counts_ = true;
  }
  const double turn_rad = (d_left_m - d_right_m) * inv_track_width_;  // clockwise positive
  const double d_m = 0.5 * (d_left_m + d_right_m);
  encoder_heading_rad_ = msg::wrap_pi(encoder_heading_rad_ + turn_rad);
  odometer_m_ += d_m;

  // Append this release to the history first, so that a compass sample taken
  // between the last release and this one finds both ends to interpolate.
  newest_ = static_cast<uint8_t>((newest_ + 1) % kHistory);
  if (count_ < kHistory) ++count_;
  Entry& e = history_[newest_];
  e.tick = now_;
  e.encoder_heading_rad = encoder_heading_rad_;
  e.odometer_m = odometer_m_;

  apply_compass(turn_rad);

  // Along the chord of the arc: its direction is the heading halfway through the
  // turn, the heading at the end being the best estimate (compass included).
  const double half = 0.5 * turn_rad;
  const double chord_m = d_m * chord_factor(half);
  const double mid_rad = heading_rad_ - half;
  double c = 0.0, s = 0.0;
  cos_sin(mid_rad, c, s);
  x_m_ += chord_m * c;
  y_m_ += chord_m * s;
  e.x_m = x_m_;
  e.y_m = y_m_;

  // Speed over the window (or what the history has of it).
  const uint8_t back = count_ - 1 < params_.speed_window_releases ? static_cast<uint8_t>(count_ - 1)
                                                                  : params_.speed_window_releases;
  const Entry& old = entry(back);
  const double span_s = static_cast<double>(static_cast<int32_t>(now_ - old.tick)) * params_.base_tick_s;
  pose_.speed_mps = span_s > 0.0 ? (odometer_m_ - old.odometer_m) / span_s : 0.0;
  pose_.yaw_rate_radps = dt_s > 0.0 ? turn_rad / dt_s : 0.0;
  publish();
}

void DeadReckoning::publish() {
  pose_.stamp_tick = now_;
  pose_.x_m = x_m_;
  pose_.y_m = y_m_;
  pose_.heading_rad = heading_rad_;
  uint8_t flags = 0;
  if (has_compass_) flags |= msg::kHeadingAbsolute;
  if (compass_fresh()) flags |= msg::kCompassFresh;
  if (gps_aided_) flags |= msg::kGpsAided;
  if (have_counts_) flags |= msg::kEncodersValid;
  pose_.flags = flags;
  pose_out.write(now_, pose_);
}

}  // namespace ugv::dead_reckoning

UGV_REGISTER_MACHINE(ugv::dead_reckoning::DeadReckoning);
