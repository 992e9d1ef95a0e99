#pragma once
// TankController: commanded heading and speed → left/right wheel (sprocket)
// angular speeds (thesis §6.2.5: two proportional loops). Polled in the control
// slot, before the PWM output that reads wheels() in the same release.
//
//   heading loop: e = wrap(θ_cmd − θ) ∈ (−π, π], turn rate θ̇ = k_θ·e, limited;
//                 with θ clockwise (docs/design.md §4) θ̇ = (v_left − v_right)/b, so a
//                 heading to the right (e > 0) makes the left track faster;
//   speed loop:   v = v_ref + k_v·(v_ref − v_measured), where the reference is the
//                 commanded speed times max(0, cos e): a vehicle pointing the wrong
//                 way turns first instead of driving off at full speed. (The
//                 feed-forward term carries the set point; a bare proportional
//                 loop would settle short of it.)
//   saturation:   when |ω_left| or |ω_right| would exceed ω_max the common part
//                 gives first and the difference (the turn) is kept; only a turn
//                 that alone exceeds ω_max is itself limited.
//
// Safety lives here, not in the follower: the controller is the last stage before
// the PWM and runs at the control rate (50 Hz, five times the nav rate), so it is
// the one place that can guarantee "speed zero within one control period". Each
// release checks the stamps of the pose (dead reckoning), of the laser data (the
// map the guidance steers by) and of the guidance command itself (a stalled or
// overrunning nav slot), and the command's stop flag; any stale, missing or
// non-finite input, or a raised stop flag, gives zero wheel speeds in that same
// release (computed from the conditions, not from the state, which records them).
//
//                 fresh, no stop              stale
//   ┌──────┐       start        ┌─────────┐──────────▶┌──────┐
//   │ Idle │──────────────────▶│ Driving │  recover   │ Safe │
//   └──────┘                    └─────────┘◀──────────└──────┘
//                                 │    ▲                  │
//                            stop │    │ resume           │ stop_when_fresh
//                                 ▼    │ (stop cleared)   │ (fresh again, stop raised)
//                               ┌─────────┐◀──────────────┘
//                               │ Stopped │
//                               └─────────┘
#include <cstdint>

#include "machines/guidance/types.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"
#include "msg/messages.hpp"

namespace ugv::controller {

// The vehicle's drive: a ~0.5 m wide tracked vehicle, ~0.5 m/s top speed.
inline constexpr double kDefaultWheelRadiusM = 0.04;
inline constexpr double kDefaultTrackWidthM = 0.45;  // effective b (skid-steer b_eff)
inline constexpr double kDefaultOmegaMaxRadps = 12.5;  // 0.5 m/s / 0.04 m

struct TankControllerParams {
  double wheel_radius_m = kDefaultWheelRadiusM;
  double track_width_m = kDefaultTrackWidthM;
  double omega_max_radps = kDefaultOmegaMaxRadps;
  double heading_gain_per_s = 2.0;
  double max_turn_rate_radps = 1.5;
  double speed_gain = 0.5;  // dimensionless: < 1 keeps the discrete loop stable on a stiff drive
  double max_speed_mps = 0.5;
  double pose_max_age_s = 0.1;      // dead reckoning runs at 100 Hz
  double scan_max_age_s = 0.5;      // the laser scans at 10 Hz: five scans missed
  double command_max_age_s = 0.35;  // the nav slot (10 Hz, unit delay) plus one missed release
  double base_tick_s = guidance::kDefaultBaseTickS;
};

// Limits (left, right) to |ω| ≤ ω_max keeping left − right where possible.
void saturate_preserving_turn(double& left_radps, double& right_radps, double omega_max_radps);

enum class TankControllerState : uint8_t { Idle, Driving, Safe, Stopped };

class TankController final : public rt::PolledMachine<TankController, TankControllerState> {
 public:
  using State = TankControllerState;
  static constexpr const char* kName = "controller.tank";
  static constexpr const char* kStateNames[] = {"Idle", "Driving", "Safe", "Stopped"};
  static const rt::Rule<TankController, State> kTable[6];

  // Why the last release did not drive (bits), for telemetry and tests.
  enum Cause : uint8_t {
    kPoseStale = 1u << 0,
    kScanStale = 1u << 1,
    kCommandStale = 1u << 2,
    kStopFlag = 1u << 3,
  };

  explicit TankController(const TankControllerParams& params = TankControllerParams{},
                          const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Idle),
        params_(params),
        command_max_age_ticks_(guidance::ticks_from_s(params.command_max_age_s, params.base_tick_s)),
        pose_max_age_ticks_(guidance::ticks_from_s(params.pose_max_age_s, params.base_tick_s)),
        scan_max_age_ticks_(guidance::ticks_from_s(params.scan_max_age_s, params.base_tick_s)) {}

  // An input left unbound reads as never received (the vehicle is held).
  rt::In<msg::GuidanceCommand> command;
  rt::In<msg::Pose> pose;
  rt::In<msg::SensorStamps> sensors;
  rt::Out<msg::WheelCommand> wheels_out;
  static constexpr auto kInputs = rt::inputs(&TankController::command, &TankController::pose,
                                             &TankController::sensors);

  const msg::WheelCommand& wheels() const { return wheels_; }
  const TankControllerParams& params() const { return params_; }
  uint8_t causes() const { return causes_; }
  double heading_error_rad() const { return heading_error_rad_; }
  uint32_t safe_entries() const { return safe_entries_; }

  // The loops alone (no stamps): wheel speeds for a command and a measured state.
  void compute(double heading_cmd_rad, double speed_cmd_mps, double heading_rad, double speed_mps,
               double& left_radps, double& right_radps) const;

  void on_release();

 private:
  bool fresh_go() { return causes_ == 0; }
  bool stale() { return (causes_ & (kPoseStale | kScanStale | kCommandStale)) != 0; }
  bool stop_raised() { return (causes_ & kStopFlag) != 0; }
  bool fresh_stop() { return causes_ == kStopFlag; }
  void count_safe() { ++safe_entries_; }

  TankControllerParams params_;
  // The ages above in base ticks, worked out once (a division each in software
  // double is a share of the control slot on the target).
  uint32_t command_max_age_ticks_;
  uint32_t pose_max_age_ticks_;
  uint32_t scan_max_age_ticks_;
  msg::WheelCommand wheels_{};
  uint8_t causes_ = kPoseStale | kScanStale | kCommandStale;
  double heading_error_rad_ = 0.0;
  uint32_t safe_entries_ = 0;
};

inline constexpr rt::Rule<TankController, TankControllerState> TankController::kTable[6] = {
    {State::Idle, State::Driving, "start", &TankController::fresh_go, nullptr},
    {State::Driving, State::Safe, "stale", &TankController::stale, &TankController::count_safe},
    {State::Driving, State::Stopped, "stop", &TankController::stop_raised, nullptr},
    {State::Safe, State::Stopped, "stop_when_fresh", &TankController::fresh_stop, nullptr},
    {State::Safe, State::Driving, "recover", &TankController::fresh_go, nullptr},
    {State::Stopped, State::Driving, "resume", &TankController::fresh_go, nullptr},
};

}  // namespace ugv::controller
