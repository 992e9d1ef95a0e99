#include "machines/guidance/waypoints.hpp"

namespace ugv::guidance {

bool Waypoints::load(const Eigen::Vector2d* points_nf_m, uint8_t count) {
  if (points_nf_m == nullptr || count == 0 || count > kCapacity) return false;
  for (uint8_t i = 0; i < count; ++i) {
    if (!finite(points_nf_m[i])) return false;
  }
  for (uint8_t i = 0; i < count; ++i) list_[i] = points_nf_m[i];
  count_ = count;
  pending_ = true;
  return true;
}

void Waypoints::on_release() {
  reached_ = false;
  if (pending_ || state() != State::Active || !pose.bound()) return;
  const rt::Release& r = current_release();
  const msg::Pose& p = pose.read(r.tick).value;
  if (!p.valid || !finite(p.position_m()) ||
      !fresh(r.tick, p.stamp_tick, ticks_from_s(params_.pose_max_age_s, params_.base_tick_s))) {
    return;
  }
  reached_ = (p.position_m() - list_[index_]).norm() <= params_.proximity_m - params_.arrival_margin_m;
}

void Waypoints::begin_mission() {
  pending_ = false;
  index_ = 0;
  ++generation_;
}

void Waypoints::next_waypoint() { ++index_; }

void Waypoints::publish() {
  const bool stop = state() == State::Done;
  status_.current_nf_m = list_[index_];
  status_.index = index_;
  status_.count = count_;
  status_.generation = generation_;
  status_.stop = stop;
  status_.active = !stop;
  status_out.write(current_release().tick, status_);
}

}  // namespace ugv::guidance

UGV_REGISTER_MACHINE(ugv::guidance::Waypoints);
