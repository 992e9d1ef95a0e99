#pragma once
// The tracked vehicle: four PWM duties in, pose and encoder counters out.
//
//   duty ──lookup (thesis Tables 6.1/6.2)──> ω_cmd ──× motor gain──> first-order lag τ ──> ω (sprocket)
//     ω ──r──> sprocket speed (what the encoder counts)
//     ω ──r·(1 − slip)──> track ground speed v_left, v_right
//     Ẋ = v cos θ, Ẏ = v sin θ, θ̇ = (v_left − v_right) / b_eff,  v = (v_left + v_right) / 2
//
// Signs as docs/design.md §4: θ clockwise from north, left track faster turns right
// (θ increases). The thesis's eq. 6.3 has the opposite sign.
//
// Integration per step h (the 1 ms base tick): the lag is solved exactly
// (ω → ω_cmd + (ω − ω_cmd) e^{−h/τ}), and the pose moves along the circular arc
// of the step's mean track speeds (the exact mean of the exponential). That is
// exact while the speeds are constant and second order in h while they change.
#include <cstdint>
#include <utility>

#include "hostsim/world/geometry.hpp"

namespace ugv::hostsim::world {

// Duties 0..1 of the four H-bridge channels. The PWM machine never drives
// forward and back of one side together; the tank sums them anyway, as the
// thesis's model does.
struct PwmDuties {
  double right_forward = 0.0;
  double right_back = 0.0;
  double left_forward = 0.0;
  double left_back = 0.0;
};

struct TankParams {
  double length_m = 0.60;
  double width_m = 0.50;
  // b_eff: the track separation that turns a speed difference into a yaw rate;
  // wider than the track centres (~0.42 m on a 0.5 m hull) because tracks skid.
  double effective_track_m = 0.55;
  double sprocket_radius_m = 0.04;  // r_Nominal
  double top_speed_mps = 0.5;       // V_max: sprocket surface speed at duty 1
  double stall_duty = 0.3;          // below it the motor cannot overcome friction
  double motor_lag_s = 0.1;         // time constant of ω following the commanded ω
  double slip_left = 0.02;          // fraction of sprocket speed lost to the ground
  double slip_right = 0.02;
  // Heading change over a straight 10 m run on equal duties (positive = drifts
  // right, clockwise). The per-side motor gains are derived from it
  // (gains_for_drift); default: the middle of the thesis's 8–12° (§7.2.1.5).
  double drift_deg_per_10m = 10.0;
  double encoder_ticks_per_m = 8000.0;  // counts per metre of sprocket travel
  double motor_current_full_a = 3.0;    // one motor's current at duty 1
};

// Thesis Table 6.1 (forward channel): duty 0 → 0, 0.3 → ω_max/100, 1 → ω_max,
// linear in between; Table 6.2 is its mirror for the reverse channel (negative
// ω). The thesis states that below duty 0.3 the motor does not move the
// vehicle (§6.3.1), so the table's 0..0.3 segment (at most ω_max/100) is zero
// here: the motor stalls below stall_duty.
double forward_channel_omega_radps(double duty, double omega_max_radps, double stall_duty = 0.3);
double reverse_channel_omega_radps(double duty, double omega_max_radps, double stall_duty = 0.3);
// One side: the forward and reverse channels summed (thesis §6.3.1).
double side_omega_radps(double forward_duty, double back_duty, double omega_max_radps, double stall_duty = 0.3);

struct MotorGains {
  double left;
  double right;
};

// The per-side motor gains (1 + ε, 1 − ε) that make a straight run on equal
// duties turn by drift_deg_per_10m over 10 m, slips included. With ground
// speeds v_l = a (1+ε) rω, v_r = c (1−ε) rω (a, c = 1 − slip) the heading
// changes by 2 (v_l − v_r) / ((v_l + v_r) b_eff) per metre, so with
// k = Δθ b_eff / (2 · 10 m) and q = (1 + k) / (1 − k):  ε = (q c − a) / (a + q c)
// (ε = k when the slips are equal). Default: Δθ = 10°, b_eff = 0.55 m →
// ε = 0.0048, the left motor 0.96 % stronger than the right. The ratio holds
// through the lag too (both sides share τ), so the drift is exact per metre.
MotorGains gains_for_drift(const TankParams& p);

// Quadrature lines (A, B) of a counter value: A leads B when counting up.
std::pair<bool, bool> quadrature_ab(int64_t count);

class Tank {
 public:
  explicit Tank(const TankParams& p, const msg::Pose& start = {});

  // Throws std::invalid_argument naming the channel if a duty is outside 0..1
  // or not a number: a PWM output that leaves that range is a bug upstream.
  void set_duties(const PwmDuties& d);
  const PwmDuties& duties() const { return duties_; }
  void step(double dt_s);

  const msg::Pose& pose() const { return pose_; }
  // std::cos and std::sin of pose().heading_rad (mostly left over from step()).
  void heading_trig(double& cos_heading, double& sin_heading) const {
    trig_.at(pose_.heading_rad);
    cos_heading = trig_.cos;
    sin_heading = trig_.sin;
  }
  // Means over the last step.
  double speed_mps() const { return speed_mps_; }
  double yaw_rate_radps() const { return yaw_rate_radps_; }
  double left_ground_speed_mps() const { return v_left_mps_; }
  double right_ground_speed_mps() const { return v_right_mps_; }
  double sprocket_left_radps() const { return omega_left_radps_; }
  double sprocket_right_radps() const { return omega_right_radps_; }

  // The 16-bit counter registers the master reads (wrap at 65536), and the
  // unwrapped counts behind them.
  uint16_t encoder_left() const { return static_cast<uint16_t>(count_left_ & 0xFFFF); }
  uint16_t encoder_right() const { return static_cast<uint16_t>(count_right_ & 0xFFFF); }
  int64_t encoder_left_count() const { return count_left_; }
  int64_t encoder_right_count() const { return count_right_; }

  // Both motors' current, proportional to the duty each side is driven with.
  double motor_current_a() const;

  double omega_max_radps() const { return params_.top_speed_mps / params_.sprocket_radius_m; }
  const TankParams& params() const { return params_; }
  MotorGains gains() const { return gains_; }
  Footprint footprint() const { return {params_.length_m, params_.width_m}; }

 private:
  TankParams params_;
  MotorGains gains_;
  msg::Pose pose_;
  PwmDuties duties_;
  // The commanded sprocket speeds of duties_ (the duties change a few times a
  // second, the tank steps a thousand).
  bool commands_known_ = false;
  double command_left_radps_ = 0.0, command_right_radps_ = 0.0;
  double omega_left_radps_ = 0.0, omega_right_radps_ = 0.0;  // sprocket, after the lag
  double travel_left_m_ = 0.0, travel_right_m_ = 0.0;        // sprocket surface travel
  int64_t count_left_ = 0, count_right_ = 0;
  double speed_mps_ = 0.0, yaw_rate_radps_ = 0.0;
  double v_left_mps_ = 0.0, v_right_mps_ = 0.0;
  double lag_dt_s_ = -1.0, lag_decay_ = 0.0, lag_mean_weight_ = 0.0;  // for the last step length
  // The end heading of an arc is the next step's start: its sine and cosine are kept.
  mutable TrigCache trig_;
};

}  // namespace ugv::hostsim::world
