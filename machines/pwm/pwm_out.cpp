#include "machines/pwm/pwm_out.hpp"

#include <cmath>

namespace ugv::pwm {
namespace {

// Tables 6.1/6.2: the knee of the motor curve (the H-bridge needs 30 % duty
// before the tracks move noticeably).
constexpr double kKneeDuty = 0.3;
constexpr double kKneeOmegaFraction = 0.01;  // ω at the knee = ω_max / 100

}  // namespace

double table_omega_from_duty(double duty, double omega_max_radps) {
  const double knee_radps = kKneeOmegaFraction * omega_max_radps;
  if (!(duty > 0.0)) return 0.0;
  if (duty >= 1.0) return omega_max_radps;
  if (duty <= kKneeDuty) return knee_radps * duty / kKneeDuty;
  return knee_radps + (omega_max_radps - knee_radps) * (duty - kKneeDuty) / (1.0 - kKneeDuty);
}

double duty_from_omega(double omega_abs_radps, double omega_max_radps) {
  if (!(omega_max_radps > 0.0) || !(omega_abs_radps > 0.0)) return 0.0;  // also NaN
  if (omega_abs_radps >= omega_max_radps) return 1.0;
  const double knee_radps = kKneeOmegaFraction * omega_max_radps;
  if (omega_abs_radps <= knee_radps) return kKneeDuty * omega_abs_radps / knee_radps;
  return kKneeDuty + (1.0 - kKneeDuty) * (omega_abs_radps - knee_radps) / (omega_max_radps - knee_radps);
}

void PwmOut::drive_side(double omega_radps, int8_t& direction, double& forward, double& back) {
  forward = 0.0;
  back = 0.0;
  if (!std::isfinite(omega_radps)) {
    ++invalid_;
    direction = 0;
    return;
  }
  const double d = duty_from_omega(std::fabs(omega_radps), params_.omega_max_radps);
  const int8_t wanted = d == 0.0 ? 0 : (omega_radps > 0.0 ? 1 : -1);
  if (wanted != 0 && direction != 0 && wanted != direction) {
    ++reversals_;
    direction = 0;  // dead time: both channels off for this release
    return;
  }
  direction = wanted;
  if (wanted > 0) forward = d;
  if (wanted < 0) back = d;
}

void PwmOut::on_release() {
  const msg::WheelCommand w = wheels.bound() ? wheels.read(current_release().tick).value : msg::WheelCommand{};
  enabled_ = w.enable;
  msg::PwmDuty out{};
  if (enabled_) {
    drive_side(w.right_radps, right_direction_, out.duty[msg::kRightForward], out.duty[msg::kRightBack]);
    drive_side(w.left_radps, left_direction_, out.duty[msg::kLeftForward], out.duty[msg::kLeftBack]);
  } else {
    left_direction_ = 0;
    right_direction_ = 0;
  }
  duty_ = out;
  if (sink_ != nullptr) sink_->set_duty(duty_);
}

}  // namespace ugv::pwm

UGV_REGISTER_MACHINE(ugv::pwm::PwmOut);
