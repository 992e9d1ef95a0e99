#pragma once
// PwmOut: wheel angular speeds → four PWM duties (thesis §6.2.6): right forward,
// right back, left forward, left back. Polled in the control slot after the tank
// controller, whose wheels() it reads in the same release.
//
// The duty comes from the thesis's lookup (Tables 6.1/6.2, the motor + H-bridge
// model of its tank: duty 0 → 0, 0.3 → ω_max/100, 1 → ω_max, linear in between;
// the reverse table is the mirror image) inverted: for |ω| on the segment
// [0, ω_max/100] the duty is 0.3·|ω|/(ω_max/100), on [ω_max/100, ω_max] it is
// 0.3 + 0.7·(|ω| − ω_max/100)/(ω_max − ω_max/100), and 1 beyond. Forward ω drives
// the forward channel, reverse ω the back channel, never both:
//   - NaN and ±inf give zero on that side (a fault upstream must not drive);
//   - a side that reverses gets one release with both of its channels at zero
//     before the other channel comes on, so that a board writing the channels one
//     after the other never has forward and back of one side on together.
//
//                 enabled command
//   ┌─────┐          arm           ┌─────────┐
//   │ Off │──────────────────────▶│ Driving │
//   └─────┘◀──────────────────────└─────────┘
//            disarm (disabled or no command)
#include <cstdint>

#include "machines/controller/tank_controller.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"
#include "msg/messages.hpp"

namespace ugv::pwm {

// The board's PWM outputs.
class PwmSink {
 public:
  virtual void set_duty(const msg::PwmDuty& duty) = 0;

 protected:
  ~PwmSink() = default;
};

struct PwmOutParams {
  double omega_max_radps = controller::kDefaultOmegaMaxRadps;  // Tables 6.1/6.2: V_max / r_nominal
};

// The thesis lookup (Table 6.1, forward): duty → ω, for 0 ≤ duty ≤ 1.
double table_omega_from_duty(double duty, double omega_max_radps);
// Its inverse for a speed magnitude: |ω| → duty in [0, 1]; 0 for NaN.
double duty_from_omega(double omega_abs_radps, double omega_max_radps);

enum class PwmOutState : uint8_t { Off, Driving };

class PwmOut final : public rt::PolledMachine<PwmOut, PwmOutState> {
 public:
  using State = PwmOutState;
  static constexpr const char* kName = "pwm.out";
  static constexpr const char* kStateNames[] = {"Off", "Driving"};
  static const rt::Rule<PwmOut, State> kTable[2];

  explicit PwmOut(const PwmOutParams& params = PwmOutParams{}, const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Off), params_(params) {}

  // The controller's wheel speeds (an unbound input holds the vehicle) and
  // the board's outputs (none: the duties are only computed).
  rt::In<msg::WheelCommand> wheels;
  static constexpr auto kInputs = rt::inputs(&PwmOut::wheels);
  void set_sink(PwmSink* sink) { sink_ = sink; }

  const msg::PwmDuty& duty() const { return duty_; }
  uint32_t invalid_inputs() const { return invalid_; }
  uint32_t reversals() const { return reversals_; }

  void on_release();

 private:
  bool enabled() { return enabled_; }
  bool disabled() { return !enabled_; }
  // One side: its speed, its direction last release (−1, 0, +1) → its two channels.
  void drive_side(double omega_radps, int8_t& direction, double& forward, double& back);

  PwmOutParams params_;
  PwmSink* sink_ = nullptr;
  msg::PwmDuty duty_{};
  bool enabled_ = false;
  int8_t left_direction_ = 0;
  int8_t right_direction_ = 0;
  uint32_t invalid_ = 0;
  uint32_t reversals_ = 0;
};

inline constexpr rt::Rule<PwmOut, PwmOutState> PwmOut::kTable[2] = {
    {State::Off, State::Driving, "arm", &PwmOut::enabled, nullptr},
    {State::Driving, State::Off, "disarm", &PwmOut::disabled, nullptr},
};

}  // namespace ugv::pwm
