#include "hostsim/world/tank.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include "msg/units.hpp"

namespace ugv::hostsim::world {

double forward_channel_omega_radps(double duty, double omega_max_radps, double stall_duty) {
  if (duty < stall_duty) return 0.0;
  // Table 6.1 between its points (0.3, ω_max/100) and (1, ω_max).
  const double low = omega_max_radps / 100.0;
  return low + (omega_max_radps - low) * (duty - stall_duty) / (1.0 - stall_duty);
}

double reverse_channel_omega_radps(double duty, double omega_max_radps, double stall_duty) {
  return -forward_channel_omega_radps(duty, omega_max_radps, stall_duty);
}

double side_omega_radps(double forward_duty, double back_duty, double omega_max_radps, double stall_duty) {
  return forward_channel_omega_radps(forward_duty, omega_max_radps, stall_duty) +
         reverse_channel_omega_radps(back_duty, omega_max_radps, stall_duty);
}

MotorGains gains_for_drift(const TankParams& p) {
  const double drift_rad = p.drift_deg_per_10m * msg::kPi / 180.0;
  const double k = drift_rad * p.effective_track_m / (2.0 * 10.0);
  if (!(std::abs(k) < 1.0)) {
    throw std::invalid_argument("tank drift of " + std::to_string(p.drift_deg_per_10m) +
                                " deg per 10 m cannot be reached with effective track " +
                                std::to_string(p.effective_track_m) + " m");
  }
  const double q = (1.0 + k) / (1.0 - k);
  const double a = 1.0 - p.slip_left, c = 1.0 - p.slip_right;
  const double eps = (q * c - a) / (a + q * c);
  return {1.0 + eps, 1.0 - eps};
}

std::pair<bool, bool> quadrature_ab(int64_t count) {
  switch (count & 3) {
    case 0: return {false, false};
    case 1: return {true, false};
    case 2: return {true, true};
    default: return {false, true};
  }
}

Tank::Tank(const TankParams& p, const msg::Pose& start) : params_(p), gains_(gains_for_drift(p)), pose_(start) {}

void Tank::set_duties(const PwmDuties& d) {
  const auto check = [](double v, const char* name) {
    if (!(v >= 0.0 && v <= 1.0)) {
      throw std::invalid_argument(std::string("tank: PWM duty ") + name + " must be in [0, 1], got " +
                                  std::to_string(v));
    }
  };
  check(d.right_forward, "right_forward");
  check(d.right_back, "right_back");
  check(d.left_forward, "left_forward");
  check(d.left_back, "left_back");
  duties_ = d;
  commands_known_ = false;
}

void Tank::step(double dt_s) {
  if (!commands_known_) {
    const double wmax = omega_max_radps();
    const double stall = params_.stall_duty;
    command_left_radps_ = gains_.left * side_omega_radps(duties_.left_forward, duties_.left_back, wmax, stall);
    command_right_radps_ = gains_.right * side_omega_radps(duties_.right_forward, duties_.right_back, wmax, stall);
    commands_known_ = true;
  }
  const double cmd_l = command_left_radps_, cmd_r = command_right_radps_;

  // Exact first-order response and its mean over the step.
  if (dt_s != lag_dt_s_) {  // e^{-h/τ} and (τ/h)(1 − e^{-h/τ}), fixed for a fixed tick
    lag_dt_s_ = dt_s;
    lag_decay_ = 0.0;
    lag_mean_weight_ = 0.0;
    if (params_.motor_lag_s > 0.0) {
      lag_decay_ = std::exp(-dt_s / params_.motor_lag_s);
      lag_mean_weight_ = params_.motor_lag_s / dt_s * (1.0 - lag_decay_);
    }
  }
  const double decay = lag_decay_, mean_weight = lag_mean_weight_;
  const double mean_l = cmd_l + (omega_left_radps_ - cmd_l) * mean_weight;
  const double mean_r = cmd_r + (omega_right_radps_ - cmd_r) * mean_weight;
  omega_left_radps_ = cmd_l + (omega_left_radps_ - cmd_l) * decay;
  omega_right_radps_ = cmd_r + (omega_right_radps_ - cmd_r) * decay;

  const double r = params_.sprocket_radius_m;
  travel_left_m_ += r * mean_l * dt_s;
  travel_right_m_ += r * mean_r * dt_s;
  count_left_ = static_cast<int64_t>(std::floor(travel_left_m_ * params_.encoder_ticks_per_m));
  count_right_ = static_cast<int64_t>(std::floor(travel_right_m_ * params_.encoder_ticks_per_m));

  v_left_mps_ = (1.0 - params_.slip_left) * r * mean_l;
  v_right_mps_ = (1.0 - params_.slip_right) * r * mean_r;
  const double v = 0.5 * (v_left_mps_ + v_right_mps_);
  const double w = (v_left_mps_ - v_right_mps_) / params_.effective_track_m;
  speed_mps_ = v;
  yaw_rate_radps_ = w;

  const double th0 = pose_.heading_rad;
  const double dth = w * dt_s;
  if (std::abs(dth) < 1e-9) {
    // Straight (the arc's limit); the midpoint heading keeps it second order.
    const double th_mid = th0 + 0.5 * dth;
    pose_.x_m += v * dt_s * std::cos(th_mid);
    pose_.y_m += v * dt_s * std::sin(th_mid);
  } else {
    const double radius = v / w;
    trig_.at(th0);
    const double sin0 = trig_.sin, cos0 = trig_.cos;
    trig_.at(th0 + dth);
    pose_.x_m += radius * (trig_.sin - sin0);
    pose_.y_m -= radius * (trig_.cos - cos0);
  }
  pose_.heading_rad = wrap_two_pi(th0 + dth);
}

double Tank::motor_current_a() const {
  return params_.motor_current_full_a *
         (duties_.left_forward + duties_.left_back + duties_.right_forward + duties_.right_back);
}

}  // namespace ugv::hostsim::world
