#pragma once
// DeadReckoning: polled at the dead-reckoning rate (100 Hz by default, every 10
// base ticks). Quadrature counts of both tracks and the compass give the pose in
// the navigation frame NF (docs/design.md §4: X true north, Y east, heading θ from X
// towards Y, clockwise seen from above) at every release, with its time stamp.
//
//   ┌───────────────────┐ first_compass (a fresh sample)  ┌──────────────┐
//   │ WaitingForCompass │───────────────────────────────▶│ CompassFresh │◀──────────┐
//   └───────────────────┘                                 └──────────────┘           │
//        │ no_compass                  compass_stale       │        ▲ compass_back   │
//        │ (none within                (newest sample      ▼        │ (fresh again)  │
//        │  startup_wait_ticks)         older than      ┌──────────────┐             │
//        │                              compass_fresh)  │ CompassStale │             │
//        │                                              └──────────────┘             │
//        │                        compass_lost (older than  │                        │
//        ▼                        compass_lost_ticks)       ▼                        │
//   ┌──────────────┐◀───────────────────────────────────────┘   compass_found       │
//   │ EncodersOnly │──────────────────────────────────────────────(a fresh sample)───┘
//   └──────────────┘
//
// Every release, whatever the state:
//   counts   the 16-bit hardware counters wrap; the step is their difference
//            taken modulo 2^16 as a signed number, right while a side moves
//            less than 32767 counts per release (3.3 km/s at 1000 counts/m).
//   heading  integrated track difference, θ̇ = (v_left − v_right)/b_eff (left
//            faster turns right = clockwise = positive), unless a compass sample
//            arrives that is fresh (age ≤ compass_fresh_ticks): then θ = compass
//            at the sample's own time plus the encoders' turn since that time
//            (from a short history), so a late sample is not a stale heading.
//            WaitingForCompass integrates from the initial heading (set_pose,
//            default 0) and flags the heading as not absolute.
//   position the step of the track centre, d = (d_left + d_right)/2, along the
//            chord of the arc turned in the step: exact for constant curvature.
//   speed    signed (forward positive), over the last speed_window_releases
//            releases, because one release holds only a few counts.
//
// Inputs are plain setter calls, or ports (rt::In, bound by the node) read at
// each release, a fresh value being one with a fresh sequence number:
//   encoders  the raw counters, read in the same slot before this machine;
//   compass   true heading (radians) and the base tick it was measured at;
//   pose_out  this machine's output (the pose history, telemetry, guidance).
// GPS correction comes from GpsAiding (gps_aiding.hpp) through shift_position().
#include <cstdint>

#include "runtime/machine.hpp"
#include "runtime/port.hpp"
#include "msg/units.hpp"
#include "msg/messages.hpp"

namespace ugv::dead_reckoning {


struct DeadReckoningParams {
  // Counts per metre of track travel; negative for a counter that counts down
  // while its side drives forward.
  double left_counts_per_m = 1000.0;
  double right_counts_per_m = 1000.0;
  // Effective track width b_eff: larger than the geometric one on tracks, whose
  // turns skid; calibrated by turning in place against the compass.
  double track_width_m = 0.5;
  double base_tick_s = 0.001;
  // Added to the compass reading to give the heading of the body x axis.
  double compass_offset_rad = 0.0;
  uint32_t compass_fresh_ticks = 150;   // ≤ the history span (see kHistory)
  uint32_t compass_lost_ticks = 2000;   // stale this long: encoders only
  uint32_t startup_wait_ticks = 2000;   // no compass at all this long: encoders only
  uint8_t speed_window_releases = 10;   // 1..kHistory−1
  double max_track_speed_mps = 3.0;     // a larger step is a counter fault
};

enum class DeadReckoningState : uint8_t { WaitingForCompass, CompassFresh, CompassStale, EncodersOnly };

class DeadReckoning final : public rt::PolledMachine<DeadReckoning, DeadReckoningState> {
 public:
  using State = DeadReckoningState;
  static constexpr const char* kName = "dead_reckoning";
  static constexpr const char* kStateNames[] = {"WaitingForCompass", "CompassFresh", "CompassStale",
                                                "EncodersOnly"};
  static const rt::Rule<DeadReckoning, State> kTable[6];
  // Releases of pose history kept for late compass samples and GPS fixes: 310 ms
  // at 100 Hz. Time-stamped inputs older than that cannot be aligned.
  static constexpr uint8_t kHistory = 32;

  explicit DeadReckoning(const DeadReckoningParams& params = {}, const char* instance_name = nullptr);

  rt::In<msg::EncoderCounts> encoders;
  rt::In<msg::CompassSample> compass;
  // Published at every release (and again when a GPS fix shifts it). Valid when
  // this release had fresh encoder counts: without them the pose is a guess.
  rt::Out<msg::Pose> pose_out;
  static constexpr auto kInputs = rt::inputs(&DeadReckoning::encoders, &DeadReckoning::compass);

  // Inputs for the next release (instead of, or as well as, the ports).
  void set_encoders(const msg::EncoderCounts& counts);
  void set_compass(const msg::CompassSample& sample);
  // Puts the vehicle at a pose (start, or a known position); keeps the state.
  void set_pose(double x_m, double y_m, double heading_rad);
  // GPS correction: moves the position (and its recent history) by (dx, dy) and
  // re-publishes the pose.
  void shift_position(double dx_m, double dy_m);
  void set_gps_aided(bool aided) { gps_aided_ = aided; }

  // Position at a recent base tick, linearly interpolated in the history; false
  // if the tick is older than the history or newer than the last release.
  bool position_at(uint32_t tick, double& x_m, double& y_m) const;

  const msg::Pose& pose() const { return pose_; }
  const DeadReckoningParams& params() const { return params_; }
  uint32_t compass_used() const { return compass_used_; }
  uint32_t compass_rejected() const { return compass_rejected_; }  // late, from the future, or not finite
  uint32_t encoder_faults() const { return encoder_faults_; }
  double odometer_m() const { return odometer_m_; }  // signed distance driven

  void on_release();

 private:
  void cos_sin(double angle_rad, double& c, double& s);
  double left_m_per_count_ = 0.0;
  double right_m_per_count_ = 0.0;
  double inv_track_width_ = 0.0;
  // The last cos_sin: its angle, results and how many steps since the library's.
  double trig_rad_ = 0.0;
  double trig_cos_ = 1.0;
  double trig_sin_ = 0.0;
  uint8_t trig_steps_ = 0;
  bool trig_valid_ = false;

  struct Entry {
    uint32_t tick;
    double x_m, y_m;
    double encoder_heading_rad;  // the integrated track difference alone, wrapped
    double odometer_m;
  };

  bool compass_fresh() { return has_compass_ && age(last_compass_tick_) <= params_.compass_fresh_ticks; }
  bool compass_old() { return !compass_fresh(); }
  bool compass_gone() { return has_compass_ && age(last_compass_tick_) > params_.compass_lost_ticks; }
  bool startup_over() { return age(first_tick_) >= params_.startup_wait_ticks; }

  int64_t age(uint32_t tick) const { return static_cast<int32_t>(now_ - tick); }
  void read_ports();
  void apply_compass(double encoder_turn_rad);
  double encoder_heading_at(uint32_t tick) const;
  const Entry& entry(uint8_t back) const;  // 0 = newest
  void publish();

  DeadReckoningParams params_;
  uint32_t encoder_seq_ = 0;
  uint32_t compass_seq_ = 0;

  msg::EncoderCounts counts_{};
  msg::EncoderCounts previous_counts_{};
  bool counts_pending_ = false;
  bool have_counts_ = false;
  msg::CompassSample compass_{};
  bool compass_pending_ = false;
  bool has_compass_ = false;
  uint32_t last_compass_tick_ = 0;

  bool started_ = false;
  uint32_t first_tick_ = 0;
  uint32_t now_ = 0;
  uint32_t last_tick_ = 0;
  double x_m_ = 0.0, y_m_ = 0.0;
  double heading_rad_ = 0.0;
  double encoder_heading_rad_ = 0.0;
  double odometer_m_ = 0.0;
  bool gps_aided_ = false;

  Entry history_[kHistory]{};
  uint8_t newest_ = 0;
  uint8_t count_ = 0;

  msg::Pose pose_{};
  uint32_t compass_used_ = 0;
  uint32_t compass_rejected_ = 0;
  uint32_t encoder_faults_ = 0;
};

inline constexpr rt::Rule<DeadReckoning, DeadReckoningState> DeadReckoning::kTable[6] = {
    {State::WaitingForCompass, State::CompassFresh, "first_compass", &DeadReckoning::compass_fresh, nullptr},
    {State::WaitingForCompass, State::EncodersOnly, "no_compass", &DeadReckoning::startup_over, nullptr},
    {State::CompassFresh, State::CompassStale, "compass_stale", &DeadReckoning::compass_old, nullptr},
    {State::CompassStale, State::CompassFresh, "compass_back", &DeadReckoning::compass_fresh, nullptr},
    {State::CompassStale, State::EncodersOnly, "compass_lost", &DeadReckoning::compass_gone, nullptr},
    {State::EncodersOnly, State::CompassFresh, "compass_found", &DeadReckoning::compass_fresh, nullptr},
};

}  // namespace ugv::dead_reckoning
