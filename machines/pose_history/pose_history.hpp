#pragma once
// PoseHistory: the master's memory of where the vehicle was, so that a laser
// return taken at time t is placed with the pose of time t (docs/design.md §5), not
// with whatever pose is newest when the scan has crossed the bus.
//
// A fixed ring of timestamped poses, appended in time order at the dead-reckoning
// rate. A query inside the ring interpolates (linear in position and speed,
// shortest arc in heading across ±π); a query outside it says so (TooOld,
// InFuture) instead of extrapolating, and a query that falls between two poses
// further apart than `max_interval_us` says Gap (dead reckoning stopped there;
// a straight line across the hole would be an extrapolation in disguise).
//
// Time is the master's clock in microseconds (uint32_t, wraps after 71 min) and
// is compared by unsigned difference, so the ring works straight through the
// wrap as long as it spans less than 2^31 us.
//
// RAM: 20 bytes per entry (floats: 7 significant digits keep 0.1 mm at 1 km and
// 0.3 urad of heading), so PoseHistoryBuffer<384> (3.84 s at 100 Hz) is 7.7 KiB.
#include <cstddef>
#include <cstdint>
#include "msg/messages.hpp"

namespace ugv::pose_history {

// How the ring keeps a msg::Pose: its time and the four fields interpolation
// needs, in floats (20 bytes instead of 56). Queries answer a msg::Pose in double.
struct PoseRecord {
  uint32_t t_us = 0;        // master clock
  float x_m = 0.0f;         // NF north
  float y_m = 0.0f;         // NF east
  float heading_rad = 0.0f;
  float speed_mps = 0.0f;   // along the heading, negative when reversing
};


inline PoseRecord record_of(const msg::Pose& p) {
  PoseRecord r;
  r.t_us = p.stamp_tick * msg::kTickUs;
  r.x_m = static_cast<float>(p.x_m);
  r.y_m = static_cast<float>(p.y_m);
  r.heading_rad = static_cast<float>(p.heading_rad);
  r.speed_mps = static_cast<float>(p.speed_mps);
  return r;
}

enum class Lookup : uint8_t {
  Ok,        // interpolated (or exactly on an entry)
  Empty,     // nothing recorded yet
  TooOld,    // before the oldest entry (overwritten, or before the start)
  InFuture,  // after the newest entry: the pose is not known yet
  Gap,       // between two entries further apart than max_interval_us
};

const char* lookup_name(Lookup l);

class PoseHistory {
 public:
  PoseHistory(const PoseHistory&) = delete;
  PoseHistory& operator=(const PoseHistory&) = delete;

  // Appends a pose; refuses (and counts) one that is not strictly newer than the
  // newest, because a ring out of time order cannot be searched.
  bool push(const PoseRecord& pose);

  // The pose at t_us.
  Lookup at(uint32_t t_us, msg::Pose& out) const;
  // Whether the whole interval [from_us, to_us] can be interpolated: the first
  // failing end's reason (TooOld is reported before InFuture).
  Lookup covers(uint32_t from_us, uint32_t to_us) const;

  // The entry (counted from the oldest) at or before t_us, for callers that walk
  // the intervals themselves; t_us must be inside [oldest, newest] (clamped).
  uint16_t locate(uint32_t t_us) const;

  void clear();
  uint16_t size() const { return size_; }
  uint16_t capacity() const { return capacity_; }
  // Entry k counted from the oldest (k < size()).
  const PoseRecord& entry(uint16_t k) const { return storage_[index(k)]; }
  const PoseRecord& oldest() const { return entry(0); }
  const PoseRecord& newest() const { return entry(static_cast<uint16_t>(size_ - 1u)); }
  uint32_t refused() const { return refused_; }
  uint32_t max_interval_us() const { return max_interval_us_; }

 protected:
  PoseHistory(PoseRecord* storage, uint16_t capacity, uint32_t max_interval_us)
      : storage_(storage), capacity_(capacity), max_interval_us_(max_interval_us) {}
  ~PoseHistory() = default;

 private:
  uint16_t index(uint16_t k) const {
    const uint32_t i = static_cast<uint32_t>(head_) + k;
    return static_cast<uint16_t>(i >= capacity_ ? i - capacity_ : i);
  }

  PoseRecord* storage_;
  uint16_t capacity_;
  uint16_t head_ = 0;  // storage index of the oldest entry
  uint16_t size_ = 0;
  uint32_t max_interval_us_;
  uint32_t refused_ = 0;
};

// The ring with its storage. Default capacity: 3.84 s at 100 Hz, several times the
// longest delay between a laser return and the scan's arrival at the mapper
// (100 ms revolution + bus transfer + one 100 ms nav period).
template <uint16_t N = 384>
class PoseHistoryBuffer final : public PoseHistory {
  static_assert(N >= 2, "interpolation needs two poses");

 public:
  // 50 ms: five missed dead-reckoning periods are a hole, not a pose.
  explicit PoseHistoryBuffer(uint32_t max_interval_us = 50000)
      : PoseHistory(storage_, N, max_interval_us) {}

 private:
  PoseRecord storage_[N];
};

}  // namespace ugv::pose_history
