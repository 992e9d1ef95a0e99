#pragma once
// VirtualTarget: the point the follower pursues (thesis §6.2.4, §7.4.1). It starts
// at the vehicle, runs towards the current waypoint at a set speed, parks on the
// waypoint until the waypoint manager moves on (the vehicle is inside that
// waypoint's proximity circle), and never runs more than a leash ahead of the
// vehicle, so a vehicle that is held up (an obstacle, a detour) is not left with
// a target it can only reach by cutting corners. Polled in the nav slot after
// the waypoints and before the follower.
//
//              mission active
//   ┌──────┐       start       ┌────────┐  reached (on the waypoint)  ┌─────────┐
//   │ Idle │ ────────────────▶ │ Moving │ ──────────────────────────▶ │ Waiting │
//   └──────┘                   │        │ ◀────────────────────────── │         │
//                              └────────┘  released (the waypoint     └─────────┘
//               leashed  │   ▲    │    ▲    manager moved on)              │
//        (at the leash)  ▼   │    │    │ restart (a fresh mission)          │ finished (the
//                 ┌─────────┐│    │    └─────────────────┐                │ vehicle is in
//                 │ Leashed ││    │ overtaken (the        │                │ the last circle)
//                 └─────────┘│    │ vehicle was in the   ┌──────┐          │
//                    │ slack ┘    └─ last circle first) ▶│ Done │ ◀────────┘
//                    └ (back within leash − hysteresis,   └──────┘
//                       or the mission is done)
//
// The motion of a release follows the state the release starts in; the rules then
// describe where that motion left the target. While Moving it heads straight for
// the current waypoint, so after a waypoint was reached early (the vehicle got
// into its circle first) it cuts across to the next one instead of finishing the
// old leg. Without a fresh pose it holds still: the leash cannot be checked.
//
// The leash does not hold a target the vehicle cannot see: one inside a
// restricted area of the map (when the target is given the map), or behind one,
// the straight line to it crossing an area. Such a target cannot be reached
// straight, the follower skirts with the course to the target blocked on every
// side, and the vehicle circles (round a cluster of areas with the target in a
// pocket inside it, for ever). The target runs on along the leg at its speed
// until the vehicle sees it again, or parks on the waypoint.
#include <Eigen/Core>
#include <cstdint>

#include "machines/guidance/threat_field.hpp"
#include "machines/guidance/types.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::guidance {

struct VirtualTargetParams {
  double speed_mps = 0.3;           // below the follower's cruise speed, so the vehicle keeps up
  double leash_m = 1.5;             // furthest ahead of the vehicle
  double leash_hysteresis_m = 0.2;  // resume only this much inside the leash (no chatter)
  double pose_max_age_s = 0.25;
  double base_tick_s = kDefaultBaseTickS;
};

enum class VtState : uint8_t { Idle, Moving, Waiting, Leashed, Done };

class VirtualTarget final : public rt::PolledMachine<VirtualTarget, VtState> {
 public:
  using State = VtState;
  static constexpr const char* kName = "guidance.virtual_target";
  static constexpr const char* kStateNames[] = {"Idle", "Moving", "Waiting", "Leashed", "Done"};
  static const rt::Rule<VirtualTarget, State> kTable[8];
  static const rt::StateActions<VirtualTarget, State> kStateActions[4];
  // The line of sight is sampled every 0.1 m, at most this many points.
  static constexpr uint8_t kMaxSightSamples = 32;

  explicit VirtualTarget(const VirtualTargetParams& params = VirtualTargetParams{},
                         const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Idle), params_(params) {}

  // The mission (none: idle), the pose (none: never starts) and the map whose
  // restricted areas hide the target (none: an empty map).
  rt::In<msg::WaypointStatus> waypoints;
  rt::In<msg::Pose> pose;
  rt::Uses<ThreatField> field;
  // Written at every release.
  rt::Out<msg::VtStatus> status_out;
  static constexpr auto kInputs = rt::inputs(&VirtualTarget::waypoints, &VirtualTarget::pose, &VirtualTarget::field);

  const msg::VtStatus& status() const { return status_; }
  const Eigen::Vector2d& position() const { return status_.p_nf_m; }
  const VirtualTargetParams& params() const { return params_; }

  void on_release();

 private:
  bool can_start() { return mission_active_ && pose_ok_; }
  bool mission_done() { return mission_done_; }
  bool reached() { return reached_; }
  bool leash_bound() { return leash_bound_; }
  bool target_changed() { return target_changed_; }
  bool slack() { return slack_ || mission_done_ || hidden_; }
  void start_at_vehicle();
  void park_on_last();
  void wait_here();
  void publish();
  void move(const Eigen::Vector2d& vehicle_nf_m, double dt_s);
  bool hidden() const;

  VirtualTargetParams params_;
  // This release's view of the mission (null without one).
  const msg::WaypointStatus* waypoints_ = nullptr;
  const ThreatField* field_ = nullptr;
  Eigen::Vector2d vehicle_nf_m_{0.0, 0.0};
  Eigen::Vector2d target_nf_m_{0.0, 0.0};  // the waypoint being run to
  uint16_t waited_generation_ = 0;         // which waypoint a Waiting target sits on
  uint8_t waited_index_ = 0;
  // What this release found (the rules read only these).
  bool pose_ok_ = false;
  bool mission_active_ = false;
  bool mission_done_ = false;
  bool reached_ = false;
  bool leash_bound_ = false;
  bool target_changed_ = false;
  bool slack_ = false;
  bool hidden_ = false;  // the line from the vehicle to the target crosses a restricted area
  msg::VtStatus status_{};
};

inline constexpr rt::Rule<VirtualTarget, VtState> VirtualTarget::kTable[8] = {
    {State::Idle, State::Moving, "start", &VirtualTarget::can_start, &VirtualTarget::start_at_vehicle},
    {State::Moving, State::Done, "overtaken", &VirtualTarget::mission_done, &VirtualTarget::park_on_last},
    {State::Moving, State::Waiting, "reached", &VirtualTarget::reached, &VirtualTarget::wait_here},
    {State::Moving, State::Leashed, "leashed", &VirtualTarget::leash_bound, nullptr},
    {State::Waiting, State::Done, "finished", &VirtualTarget::mission_done, &VirtualTarget::park_on_last},
    {State::Waiting, State::Moving, "released", &VirtualTarget::target_changed, nullptr},
    {State::Leashed, State::Moving, "slack", &VirtualTarget::slack, nullptr},
    {State::Done, State::Moving, "restart", &VirtualTarget::can_start, &VirtualTarget::start_at_vehicle},
};

// status() tells the state entered (active, waiting) from the release that enters it.
inline constexpr rt::StateActions<VirtualTarget, VtState> VirtualTarget::kStateActions[4] = {
    {State::Moving, &VirtualTarget::publish, nullptr},
    {State::Waiting, &VirtualTarget::publish, nullptr},
    {State::Leashed, &VirtualTarget::publish, nullptr},
    {State::Done, &VirtualTarget::publish, nullptr},
};

}  // namespace ugv::guidance
