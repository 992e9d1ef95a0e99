#pragma once
// Waypoints: the mission's ordered list of NF waypoints (thesis §6.2.4, §7.4.1).
// Polled in the nav slot, before the virtual target and the follower, which read
// its status() in the same release. The current waypoint is reached when the
// vehicle is inside its proximity circle (0.7 m in the thesis); reaching the last
// one raises the stop flag, which makes guidance command speed 0.
//
//                      load()                 inside the last one's circle
//   ┌───────┐  start   ┌────────┐   finish   ┌──────┐
//   │ Empty │────────▶│ Active │──────────▶│ Done │
//   └───────┘          └────────┘◀──────────└──────┘
//                      │ ▲   │ ▲   restart (load())
//       advance        │ │   │ │  replan (load() while active)
//   (inside the current└─┘   └─┘
//    one's circle, not the last)
//
// load() copies the list at once (one list, no second buffer: RAM is the master's
// scarcest resource); status() changes only at the next release, so the machines
// that read it see a whole mission change in one release. Without a fresh pose
// nothing is reached: a stale pose cannot prove the vehicle is anywhere.
#include <Eigen/Core>
#include <cstdint>

#include "machines/guidance/types.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::guidance {

struct WaypointsParams {
  double proximity_m = 0.7;      // thesis §7.4: waypoint proximity circle
  // A waypoint counts as reached when the pose is this far inside its circle:
  // the pose is an estimate, and the vehicle itself must be inside.
  double arrival_margin_m = 0.0;
  double pose_max_age_s = 0.25;  // older poses reach nothing
  double base_tick_s = kDefaultBaseTickS;
};

enum class WaypointsState : uint8_t { Empty, Active, Done };

class Waypoints final : public rt::PolledMachine<Waypoints, WaypointsState> {
 public:
  using State = WaypointsState;
  static constexpr const char* kName = "guidance.waypoints";
  static constexpr const char* kStateNames[] = {"Empty", "Active", "Done"};
  static const rt::Rule<Waypoints, State> kTable[5];
  static const rt::StateActions<Waypoints, State> kStateActions[2];
  static constexpr uint8_t kCapacity = 32;

  explicit Waypoints(const WaypointsParams& params = WaypointsParams{},
                     const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Empty), params_(params) {}

  rt::In<msg::Pose> pose;
  // Written whenever the mission's state changes.
  rt::Out<msg::WaypointStatus> status_out;
  static constexpr auto kInputs = rt::inputs(&Waypoints::pose);

  // Replaces the mission; status() follows at the next release. Refused (false, nothing
  // changes) for an empty list, more than kCapacity points or a non-finite point.
  bool load(const Eigen::Vector2d* points_nf_m, uint8_t count);

  const msg::WaypointStatus& status() const { return status_; }
  const WaypointsParams& params() const { return params_; }
  uint8_t count() const { return count_; }
  const Eigen::Vector2d& waypoint(uint8_t i) const { return list_[i < kCapacity ? i : 0]; }

  void on_release();

 private:
  bool pending() { return pending_; }
  bool reached_last() { return reached_ && index_ + 1 >= count_; }
  bool reached() { return reached_; }
  void begin_mission();
  void next_waypoint();
  void publish();

  WaypointsParams params_;
  Eigen::Vector2d list_[kCapacity];
  uint8_t count_ = 0;
  uint8_t index_ = 0;
  uint16_t generation_ = 0;
  bool pending_ = false;
  bool reached_ = false;  // this release: the vehicle is inside the current one's circle
  msg::WaypointStatus status_{};
};

inline constexpr rt::Rule<Waypoints, WaypointsState> Waypoints::kTable[5] = {
    {State::Empty, State::Active, "start", &Waypoints::pending, &Waypoints::begin_mission},
    {State::Active, State::Active, "replan", &Waypoints::pending, &Waypoints::begin_mission},
    {State::Active, State::Done, "finish", &Waypoints::reached_last, nullptr},
    {State::Active, State::Active, "advance", &Waypoints::reached, &Waypoints::next_waypoint},
    {State::Done, State::Active, "restart", &Waypoints::pending, &Waypoints::begin_mission},
};

// status() follows every transition (replan and advance enter Active again).
inline constexpr rt::StateActions<Waypoints, WaypointsState> Waypoints::kStateActions[2] = {
    {State::Active, &Waypoints::publish, nullptr},
    {State::Done, &Waypoints::publish, nullptr},
};

}  // namespace ugv::guidance
