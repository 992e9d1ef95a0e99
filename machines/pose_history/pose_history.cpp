#include "machines/pose_history/pose_history.hpp"
#include "msg/units.hpp"

namespace ugv::pose_history {

const char* lookup_name(Lookup l) {
  switch (l) {
    case Lookup::Ok: return "ok";
    case Lookup::Empty: return "empty";
    case Lookup::TooOld: return "too_old";
    case Lookup::InFuture: return "in_future";
    case Lookup::Gap: return "gap";
  }
  return "?";
}

bool PoseHistory::push(const PoseRecord& pose) {
  // Signed difference: "newer" means less than 2^31 us ahead, across the wrap.
  if (size_ > 0 && static_cast<int32_t>(pose.t_us - newest().t_us) <= 0) {
    ++refused_;
    return false;
  }
  if (size_ < capacity_) {
    storage_[index(size_)] = pose;
    ++size_;
  } else {
    storage_[head_] = pose;  // overwrite the oldest, which becomes the newest
    head_ = static_cast<uint16_t>(head_ + 1u == capacity_ ? 0u : head_ + 1u);
  }
  return true;
}

void PoseHistory::clear() {
  head_ = 0;
  size_ = 0;
}

Lookup PoseHistory::covers(uint32_t from_us, uint32_t to_us) const {
  if (size_ == 0) return Lookup::Empty;
  if (static_cast<int32_t>(from_us - oldest().t_us) < 0) return Lookup::TooOld;
  if (static_cast<int32_t>(to_us - newest().t_us) > 0) return Lookup::InFuture;
  return Lookup::Ok;
}

uint16_t PoseHistory::locate(uint32_t t_us) const {
  if (size_ == 0) return 0;
  const uint32_t t0 = oldest().t_us;
  if (static_cast<int32_t>(t_us - t0) < 0) return 0;
  // Offsets from the oldest entry grow monotonically along the ring (the ring
  // spans < 2^31 us), so a binary search on them is valid across the wrap.
  const uint32_t d = t_us - t0;
  uint16_t lo = 0;                                  // offset(lo) <= d
  uint16_t hi = static_cast<uint16_t>(size_ - 1u);  // answer <= hi
  while (lo < hi) {
    const uint16_t mid = static_cast<uint16_t>((lo + hi + 1u) / 2u);
    if (entry(mid).t_us - t0 <= d) {
      lo = mid;
    } else {
      hi = static_cast<uint16_t>(mid - 1u);
    }
  }
  return lo;
}

Lookup PoseHistory::at(uint32_t t_us, msg::Pose& out) const {
  if (size_ == 0) return Lookup::Empty;
  if (static_cast<int32_t>(t_us - oldest().t_us) < 0) return Lookup::TooOld;
  if (static_cast<int32_t>(t_us - newest().t_us) > 0) return Lookup::InFuture;
  const uint16_t lo = locate(t_us);
  const PoseRecord& a = entry(lo);
  if (lo + 1u == size_ || a.t_us == t_us) {
    out.x_m = a.x_m;
    out.y_m = a.y_m;
    out.heading_rad = a.heading_rad;
    out.speed_mps = a.speed_mps;
    return Lookup::Ok;
  }
  const PoseRecord& b = entry(static_cast<uint16_t>(lo + 1u));
  const uint32_t interval = b.t_us - a.t_us;
  if (interval > max_interval_us_) return Lookup::Gap;
  const double u = static_cast<double>(t_us - a.t_us) / static_cast<double>(interval);
  out.x_m = a.x_m + u * (static_cast<double>(b.x_m) - a.x_m);
  out.y_m = a.y_m + u * (static_cast<double>(b.y_m) - a.y_m);
  out.speed_mps = a.speed_mps + u * (static_cast<double>(b.speed_mps) - a.speed_mps);
  // Shortest arc: from 179 deg to -179 deg is +2 deg, not -358 deg.
  const double turn = msg::wrap_pi(static_cast<double>(b.heading_rad) - a.heading_rad);
  out.heading_rad = msg::wrap_pi(a.heading_rad + u * turn);
  return Lookup::Ok;
}

}  // namespace ugv::pose_history
