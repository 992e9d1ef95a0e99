#include "machines/controller/tank_controller.hpp"

#include <cmath>
#include "msg/units.hpp"

namespace ugv::controller {

using guidance::clamp;
using guidance::fresh;
using msg::wrap_pi;

void saturate_preserving_turn(double& left_radps, double& right_radps, double omega_max_radps) {
  const double common = 0.5 * (left_radps + right_radps);
  double half_turn = 0.5 * (left_radps - right_radps);
  if (std::fabs(half_turn) >= omega_max_radps) {
    // The turn alone is more than a track can do: turn on the spot, as hard as it can.
    half_turn = half_turn > 0.0 ? omega_max_radps : -omega_max_radps;
    left_radps = half_turn;
    right_radps = -half_turn;
    return;
  }
  const double room = omega_max_radps - std::fabs(half_turn);
  const double c = clamp(common, -room, room);
  left_radps = c + half_turn;
  right_radps = c - half_turn;
}

void TankController::compute(double heading_cmd_rad, double speed_cmd_mps, double heading_rad,
                             double speed_mps, double& left_radps, double& right_radps) const {
  const TankControllerParams& p = params_;
  const double e = msg::wrap_pi(heading_cmd_rad - heading_rad);
  const double turn_radps = clamp(p.heading_gain_per_s * e, -p.max_turn_rate_radps, p.max_turn_rate_radps);
  // Only cos e > 0 counts (|e| < pi/2), where its series to e^12 is within
  // 7e-9 of it: far cheaper than the library's cosine in software double.
  double cos_e = 0.0;
  if (e > -0.5 * msg::kPi && e < 0.5 * msg::kPi) {
    const double e2 = e * e;
    cos_e = 1.0 - e2 * (1.0 / 2 - e2 * (1.0 / 24 - e2 * (1.0 / 720 - e2 * (1.0 / 40320 - e2 * (1.0 / 3628800 - e2 * (1.0 / 479001600))))));
    if (cos_e < 0.0) cos_e = 0.0;
  }
  const double v_ref = clamp(speed_cmd_mps, -p.max_speed_mps, p.max_speed_mps) * cos_e;
  const double v = v_ref + p.speed_gain * (v_ref - speed_mps);
  // θ̇ = (v_left − v_right)/b  ⇒  v_left,right = v ± b·θ̇/2.
  const double half_diff_mps = 0.5 * p.track_width_m * turn_radps;
  left_radps = (v + half_diff_mps) / p.wheel_radius_m;
  right_radps = (v - half_diff_mps) / p.wheel_radius_m;
  saturate_preserving_turn(left_radps, right_radps, p.omega_max_radps);
}

void TankController::on_release() {
  const rt::Release& r = current_release();
  uint8_t causes = 0;

  msg::GuidanceCommand cmd{};
  if (command.bound()) cmd = command.read(r.tick).value;
  if (!cmd.valid || !std::isfinite(cmd.heading_rad) || !std::isfinite(cmd.speed_mps) ||
      !fresh(r.tick, cmd.stamp_tick, command_max_age_ticks_)) {
    causes |= kCommandStale;
  }
  if (cmd.stop) causes |= kStopFlag;

  msg::Pose p{};
  if (pose.bound()) p = pose.read(r.tick).value;
  if (!p.valid || !std::isfinite(p.heading_rad) || !std::isfinite(p.speed_mps) ||
      !fresh(r.tick, p.stamp_tick, pose_max_age_ticks_)) {
    causes |= kPoseStale;
  }

  msg::SensorStamps stamps{};
  if (sensors.bound()) stamps = sensors.read(r.tick).value;
  if (!stamps.scan_seen || !fresh(r.tick, stamps.scan_tick, scan_max_age_ticks_)) {
    causes |= kScanStale;
  }
  causes_ = causes;

  msg::WheelCommand w{};
  w.stamp_tick = r.tick;
  heading_error_rad_ = 0.0;
  if (causes == 0) {
    heading_error_rad_ = msg::wrap_pi(cmd.heading_rad - p.heading_rad);
    compute(cmd.heading_rad, cmd.speed_mps, p.heading_rad, p.speed_mps, w.left_radps, w.right_radps);
    w.enable = std::isfinite(w.left_radps) && std::isfinite(w.right_radps);
    if (!w.enable) w.left_radps = w.right_radps = 0.0;
  }
  w.hold_causes = causes;
  wheels_ = w;
  wheels_out.write(r.tick, w);
}

}  // namespace ugv::controller

UGV_REGISTER_MACHINE(ugv::controller::TankController);
