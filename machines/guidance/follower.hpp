#pragma once
// Follower: the target follower of docs/design.md §7 — commanded heading and speed from
// the pose, the virtual target (VT) and the threat field (the map). The thesis
// used Zengin's rule-based gradient search, which is not published in full; this
// rule base is ours. In order of priority:
//   (0) the mission is finished (stop flag) or there is no fresh pose / no VT:
//       speed 0, heading held;
//   (1) inside a restricted area (f ≥ f_r): Escape, steer down the gradient −∇f
//       (at a saddle or a peak, where ∇f gives no direction, steer the candidate
//       heading of least exposure);
//   (2) the direct course to the VT, sampled up to the look-ahead, enters a
//       restricted area: Skirt, go round the area that blocks it on one side,
//       chosen when skirting begins and kept until the course is clear again (a
//       side chosen afresh every release flips at every tie, which is the
//       classic oscillation between two obstacles). Each release sweeps headings
//       from the VT bearing towards that side, in steps of 2π/skirt_headings,
//       and steers the first whose ray (the look-ahead,
//       skirt_ray_samples points) stays below skirt_level_fraction · f_r, a
//       little outside the boundary;
//       failing that, the first that stays out of the restricted area. The side
//       is the one whose sweep turns less from the VT bearing. Following the
//       iso-contour through the vehicle (⊥ ∇f) instead goes round whichever area
//       dominates the field where the vehicle is: between two areas, with the VT
//       behind the second, that is the first one, and the vehicle circles it;
//   (3) otherwise Pursue: steer the bearing to the VT.
// Speed: cruise, times a factor falling from 1 (restricted boundary at least
// slow_clearance_m away) to min_speed_fraction (on the boundary), times a factor
// falling to 0 inside the VT proximity circle (0.4 m in the thesis); a fixed slow
// speed while escaping.
//
// Local minima are caught by progress, not by pattern: the distance to the
// current waypoint (not to the VT, which keeps its distance ahead of a vehicle
// that is doing fine) must shrink by progress_m within stall_time_s. When it does
// not while skirting, the side is switched (switch_side, counted); after
// max_side_switches switches without progress the follower stops and reports
// Trapped (counted) until the plan changes. So any configuration, however
// symmetric, ends within (max_side_switches + 1) · stall_time_s of driving
// without progress: escaped or reported, never an endless oscillation.
//
//                  start                       blocked
//   ┌──────┐ ────────────────▶ ┌────────┐ ──────────────────▶ ┌───────┐ ◀──┐ switch_side
//   │ Hold │                   │ Pursue │                     │ Skirt │    │ (stalled:
//   │      │ ◀──────────────── │        │ ◀────────────────── │       │ ───┘  flip side)
//   └──────┘     pose_lost     └────────┘        clear        └───────┘
//    │ │  ▲                      │    ▲                         ▲  │  │
//    │ │  │               entered│    │ left_clear  left_blocked│  │  │ trapped (stalled,
//    │ │  │                      ▼    │                         │  │  │ no switch left)
//    │ │  │                    ┌────────┐ ──────────────────────┘  │  ▼
//    │ │  │                    │ Escape │ ◀────────────────────────┘ ┌─────────┐
//    │ │  │                    └────────┘     entered_skirting       │ Trapped │ speed 0,
//    │ │  └──────────────────────────────────── replanned ────────── └─────────┘ reported
//    │ └── start_inside ──▶ Escape        start_blocked ──▶ Skirt  (from Hold)
//    │
//    Hold, Pursue, Skirt, Escape ── stop_in_hold, stop, stop_skirting, stop_escaping ──▶ Stopped
//    Skirt, Escape ── lost_skirting, lost_escaping (no fresh pose / no VT) ──▶ Hold
//    Stopped ── restart (the stop flag cleared: a fresh mission) ──▶ Hold
//
// The command of a release is computed for the state the rules move to in that
// same release: on_release() senses, the rules fire (they only read what was
// sensed), switch_side's action and the entry actions do the bookkeeping of the
// state entered (kStateActions: the side is chosen on entering Skirt and
// forgotten on entering Pursue, Trapped or Stopped; entering Trapped counts a
// trap), and after_rules() computes the output in the state entered. So a
// raised stop flag or a lost pose gives speed 0 in the very release that sees it.
//
// Safety: the follower zeroes its own speed on the stop flag and on a stale pose
// because it cannot guide without them, but the guarantee that the vehicle stops
// within one control period when pose or sensor data go stale lives in the tank
// controller (machines/controller), which runs five times as often, checks the
// stamps of the pose, the laser data and this command itself (a stalled nav slot)
// and is the last stage before the PWM. The stop flag reaches the controller
// inside this command: the follower's speed is 0 in the release that sees the
// flag, and the controller applies it at its first release after the nav→control
// rate transition makes the command visible (one nav period, by design of the
// deterministic transfer).
#include <Eigen/Core>
#include <cstdint>

#include "machines/guidance/threat_field.hpp"
#include "machines/guidance/types.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::guidance {

struct FollowerParams {
  double vt_proximity_m = 0.4;      // thesis §7.4: speed 0 inside this circle around the VT
  double slow_radius_m = 1.0;       // full speed from here out; linear down to vt_proximity_m
  double cruise_speed_mps = 0.35;   // of a ~0.5 m/s vehicle: room left for the turn
  double escape_speed_mps = 0.15;   // inside a restricted area
  double min_speed_fraction = 0.3;  // of cruise, on the restricted boundary
  double slow_clearance_m = 0.5;    // boundary this far away: no slow-down
  double lookahead_m = 1.0;         // the direct course is checked this far (at most to the VT)
  uint8_t course_samples = 10;      // points along it (≤ kMaxCourseSamples): 0.1 m apart
  double clear_level_fraction = 0.1;  // Skirt → Pursue only when the course stays below this · f_r
  uint8_t skirt_headings = 32;         // (≤ kMaxCandidates) swept while skirting: 11.25° apart
  uint8_t skirt_ray_samples = 5;       // (≤ kMaxCourseSamples) along each swept ray: 0.2 m apart
  double skirt_level_fraction = 0.3;   // a skirting ray stays below this · f_r (~0.1 m outside)
  uint8_t candidate_headings = 16;     // (≤ kMaxCandidates) when ∇f gives no direction
  double flat_gradient_per_m = 1e-3;   // |∇f| < this · f: no direction (saddle, peak)
  double stall_time_s = 20.0;          // no progress for this long: a local minimum
  double progress_m = 0.3;             // what counts as progress towards the waypoint
  uint8_t max_side_switches = 2;
  double pose_max_age_s = 0.25;
  double base_tick_s = kDefaultBaseTickS;
};

enum class FollowerState : uint8_t { Hold, Pursue, Skirt, Escape, Trapped, Stopped };

class Follower final : public rt::PolledMachine<Follower, FollowerState> {
 public:
  using State = FollowerState;
  static constexpr const char* kName = "guidance.follower";
  static constexpr const char* kStateNames[] = {"Hold", "Pursue", "Skirt", "Escape", "Trapped", "Stopped"};
  static const rt::Rule<Follower, State> kTable[20];
  static const rt::StateActions<Follower, State> kStateActions[4];
  static constexpr uint8_t kMaxCourseSamples = 16;
  static constexpr uint8_t kMaxCandidates = 32;
  static constexpr uint8_t kCandidateSamples = 3;  // along each candidate heading

  explicit Follower(const FollowerParams& params = FollowerParams{}, const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Hold), params_(params) {}

  // Any of them may be null: no pose or no VT holds the vehicle; no field is an
  // empty map; no output channel leaves command() as the only output.
  rt::In<msg::Pose> pose;
  rt::In<msg::WaypointStatus> waypoints;
  rt::In<msg::VtStatus> vt;
  rt::Uses<ThreatField> field;
  rt::Out<msg::GuidanceCommand> command_out;
  static constexpr auto kInputs =
      rt::inputs(&Follower::pose, &Follower::waypoints, &Follower::vt, &Follower::field);

  const msg::GuidanceCommand& command() const { return command_; }
  const FollowerParams& params() const { return params_; }
  // +1: the restricted area is kept on the vehicle's left (passed on its right,
  // the vehicle turning clockwise around it); −1 the mirror; 0 not skirting.
  int8_t skirt_side() const { return side_; }
  uint32_t side_switches() const { return switches_total_; }
  uint32_t traps() const { return traps_; }
  // Estimated distance outside the restricted boundary at the vehicle (m;
  // negative inside; a large value when the map shows nothing near).
  double clearance_m() const { return sensed_.clearance_m; }

  void on_release();
  void after_rules();

 private:
  struct Sensed {
    bool pose_ok = false;
    bool ready = false;  // pose, VT and an active mission
    bool stop = false;
    bool inside = false;
    bool blocked = false;  // the course enters f ≥ f_r
    bool clear = false;    // the course stays below clear_level_fraction · f_r
    bool flat = true;      // ∇f gives no direction at the vehicle
    bool stalled = false;
    bool can_switch = false;
    bool plan_changed = false;  // since the follower became Trapped
    Eigen::Vector2d p_nf_m{0.0, 0.0};
    Eigen::Vector2d vt_nf_m{0.0, 0.0};
    Eigen::Vector2d grad{0.0, 0.0};
    double heading_rad = 0.0;
    double vt_bearing_rad = 0.0;
    double vt_distance_m = 0.0;
    double clearance_m = 1e9;
  };
  struct PlanKey {
    uint16_t generation = 0;
    uint8_t index = 0;
    bool stop = false;
    bool operator==(const PlanKey& o) const {
      return generation == o.generation && index == o.index && stop == o.stop;
    }
  };

  // Rule conditions: they read only sensed_.
  bool stop_raised() { return sensed_.stop; }
  bool ready_inside() { return sensed_.ready && sensed_.inside; }
  bool ready_blocked() { return sensed_.ready && sensed_.blocked; }
  bool ready() { return sensed_.ready; }
  bool not_ready() { return !sensed_.ready; }
  bool inside() { return sensed_.inside; }
  bool blocked() { return sensed_.blocked; }
  bool stalled_can_switch() { return sensed_.stalled && sensed_.can_switch; }
  bool stalled() { return sensed_.stalled; }
  bool clear() { return sensed_.clear; }
  bool outside_clear() { return !sensed_.inside && sensed_.clear; }
  bool outside() { return !sensed_.inside; }
  bool plan_changed() { return sensed_.plan_changed; }
  bool stop_cleared() { return !sensed_.stop; }
  // Rule and entry actions.
  void switch_side();
  void choose_side();
  void forget_side() { side_ = 0; }
  void count_trap();

  void sense(const rt::Release& r);
  void update_progress(const rt::Release& r);
  void compute_command(State now, uint32_t tick);
  double skirt_heading();
  // Steps of the sweep towards `side` to the first ray below the skirting level
  // (−1: none); to the first out of the restricted area in `open_steps` (−1: none).
  int sweep_steps(int8_t side, int& open_steps) const;
  double ray_highest(double heading_rad, double give_up) const;
  uint8_t skirt_step_count() const;
  double least_exposure_heading() const;
  double cruise_factor() const;
  PlanKey plan_key() const;

  FollowerParams params_;
  // This release's view of the inputs (null where unbound).
  const msg::WaypointStatus* waypoints_ = nullptr;
  const msg::VtStatus* vt_ = nullptr;
  const ThreatField* field_ = nullptr;

  Sensed sensed_{};
  msg::GuidanceCommand command_{};
  int8_t side_ = 0;
  int sweep_steps_ = -1;       // of the side chosen in this release's choose_side(), or −1
  bool sweep_known_ = false;
  // Progress towards the current waypoint.
  PlanKey progress_key_{};
  bool have_best_ = false;
  double best_distance_m_ = 0.0;
  uint32_t stall_ticks_ = 0;
  uint8_t switches_ = 0;  // since the last progress
  uint32_t switches_total_ = 0;
  uint32_t traps_ = 0;
  PlanKey trapped_key_{};
};

inline constexpr rt::Rule<Follower, FollowerState> Follower::kTable[20] = {
    {State::Hold, State::Stopped, "stop_in_hold", &Follower::stop_raised, nullptr},
    {State::Hold, State::Escape, "start_inside", &Follower::ready_inside, nullptr},
    {State::Hold, State::Skirt, "start_blocked", &Follower::ready_blocked, nullptr},
    {State::Hold, State::Pursue, "start", &Follower::ready, nullptr},
    {State::Pursue, State::Stopped, "stop", &Follower::stop_raised, nullptr},
    {State::Pursue, State::Hold, "pose_lost", &Follower::not_ready, nullptr},
    {State::Pursue, State::Escape, "entered", &Follower::inside, nullptr},
    {State::Pursue, State::Skirt, "blocked", &Follower::blocked, nullptr},
    {State::Skirt, State::Stopped, "stop_skirting", &Follower::stop_raised, nullptr},
    {State::Skirt, State::Hold, "lost_skirting", &Follower::not_ready, nullptr},
    {State::Skirt, State::Escape, "entered_skirting", &Follower::inside, nullptr},
    {State::Skirt, State::Skirt, "switch_side", &Follower::stalled_can_switch, &Follower::switch_side},
    {State::Skirt, State::Trapped, "trapped", &Follower::stalled, nullptr},
    {State::Skirt, State::Pursue, "clear", &Follower::clear, nullptr},
    {State::Escape, State::Stopped, "stop_escaping", &Follower::stop_raised, nullptr},
    {State::Escape, State::Hold, "lost_escaping", &Follower::not_ready, nullptr},
    {State::Escape, State::Pursue, "left_clear", &Follower::outside_clear, nullptr},
    {State::Escape, State::Skirt, "left_blocked", &Follower::outside, nullptr},
    {State::Trapped, State::Hold, "replanned", &Follower::plan_changed, nullptr},
    {State::Stopped, State::Hold, "restart", &Follower::stop_cleared, nullptr},
};

// The side is kept through Escape and Hold (it is the skirting's, chosen when
// skirting begins), so that a brief excursion does not choose afresh.
inline constexpr rt::StateActions<Follower, FollowerState> Follower::kStateActions[4] = {
    {State::Pursue, &Follower::forget_side, nullptr},
    {State::Skirt, &Follower::choose_side, nullptr},
    {State::Trapped, &Follower::count_trap, nullptr},
    {State::Stopped, &Follower::forget_side, nullptr},
};

}  // namespace ugv::guidance
