#include "machines/guidance/virtual_target.hpp"

#include <cmath>

namespace ugv::guidance {

void VirtualTarget::on_release() {
  const rt::Release& r = current_release();
  pose_ok_ = false;
  waypoints_ = waypoints.bound() ? &waypoints.read(r.tick).value : nullptr;
  field_ = field.get();
  if (pose.bound()) {
    const msg::Pose& p = pose.read(r.tick).value;
    pose_ok_ = p.valid && finite(p.position_m()) &&
               fresh(r.tick, p.stamp_tick, ticks_from_s(params_.pose_max_age_s, params_.base_tick_s));
    if (pose_ok_) vehicle_nf_m_ = p.position_m();
  }
  mission_active_ = waypoints_ != nullptr && waypoints_->active;
  mission_done_ = waypoints_ != nullptr && waypoints_->stop;
  if (waypoints_ != nullptr) target_nf_m_ = waypoints_->current_nf_m;

  reached_ = false;
  leash_bound_ = false;
  hidden_ = hidden();
  if (state() == State::Moving && pose_ok_ && mission_active_) {
    move(vehicle_nf_m_, static_cast<double>(r.period_ticks) * params_.base_tick_s);
  }
  reached_ = state() == State::Moving && mission_active_ && status_.p_nf_m == target_nf_m_;
  target_changed_ = waypoints_ != nullptr && (waypoints_->generation != waited_generation_ ||
                                              waypoints_->index != waited_index_);
  hidden_ = hidden();
  slack_ = pose_ok_ &&
           (status_.p_nf_m - vehicle_nf_m_).norm() <= params_.leash_m - params_.leash_hysteresis_m;
  status_out.write(r.tick, status_);
}

// Moves towards the current waypoint by the step of one release, shortened so
// that the target stays within the leash of the vehicle: the largest s ≥ 0 with
// |q + s·u − p| ≤ L, i.e. the larger root of s² + 2s(d·u) + |d|² − L² = 0,
// d = q − p. A target already at or beyond the leash (the vehicle fell back)
// does not move at all.
void VirtualTarget::move(const Eigen::Vector2d& vehicle_nf_m, double dt_s) {
  Eigen::Vector2d& q = status_.p_nf_m;
  const Eigen::Vector2d to_target = target_nf_m_ - q;
  const double remaining_m = to_target.norm();
  if (remaining_m == 0.0) return;
  const Eigen::Vector2d u = to_target / remaining_m;
  const double step_m = params_.speed_mps * dt_s;
  const Eigen::Vector2d d = q - vehicle_nf_m;
  const double b = d.dot(u);
  const double c = d.squaredNorm() - params_.leash_m * params_.leash_m;
  double allowed_m = 0.0;
  if (c < 0.0) allowed_m = -b + std::sqrt(b * b - c);  // b² − c > 0 when c < 0
  const double want_m = step_m < remaining_m ? step_m : remaining_m;
  if (allowed_m < want_m && !hidden_) {
    leash_bound_ = true;
    if (allowed_m > 0.0) q += allowed_m * u;
    return;
  }
  if (want_m == remaining_m) {
    q = target_nf_m_;  // exactly on the waypoint, so "reached" is an equality
  } else {
    q += want_m * u;
  }
}

// Bounded: at most kMaxSightSamples map values.
bool VirtualTarget::hidden() const {
  if (field_ == nullptr || !pose_ok_) return false;
  const Eigen::Vector2d d = status_.p_nf_m - vehicle_nf_m_;
  const double n_wanted = std::ceil(d.norm() / 0.1);
  const uint8_t n = n_wanted < 1.0 ? 1 : n_wanted > kMaxSightSamples ? kMaxSightSamples : static_cast<uint8_t>(n_wanted);
  for (uint8_t i = 1; i <= n; ++i) {
    if (field_->restricted(vehicle_nf_m_ + (static_cast<double>(i) / n) * d)) return true;
  }
  return false;
}

void VirtualTarget::start_at_vehicle() { status_.p_nf_m = vehicle_nf_m_; }

void VirtualTarget::park_on_last() {
  status_.p_nf_m = target_nf_m_;  // the waypoint manager's current one is the last once done
}

void VirtualTarget::wait_here() {
  waited_generation_ = waypoints_->generation;
  waited_index_ = waypoints_->index;
}

void VirtualTarget::publish() {
  const State s = state();
  status_.active = s == State::Moving || s == State::Waiting || s == State::Leashed;
  status_.waiting = s == State::Waiting;
  status_out.write(current_release().tick, status_);
}

}  // namespace ugv::guidance

UGV_REGISTER_MACHINE(ugv::guidance::VirtualTarget);
