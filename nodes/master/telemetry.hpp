#pragma once
// Telemetry: once a second the master's state as CAN frames for loggers and
// tools (message map 0x600…): pose, motion, target, command, one frame per
// obstacle track and one per slot of the schedule. It reads the other slots
// through their reports (rate transitions), never their machines.
//
//   ┌─────────┐ first_pose (dead reckoning has published) ┌───────────┐
//   │ Waiting │─────────────────────────────────────────▶│ Reporting │
//   └─────────┘                                           └───────────┘
#include <cstdint>

#include "machines/can/can_tx.hpp"
#include "machines/dead_reckoning/dead_reckoning.hpp"
#include "runtime/machine.hpp"
#include "runtime/rate_transition.hpp"
#include "runtime/scheduler.hpp"

namespace ugv::nodes::master {

// Telemetry carries the first 16 confirmed tracks (the map keeps 32): the thesis
// missions have one or two obstacles, and the master's RAM is scarce.
inline constexpr uint8_t kReportTracks = 16;

struct TrackSummary {
  float x_m = 0.0f;
  float y_m = 0.0f;
  float r_m = 0.0f;
  uint16_t id = 0;
  uint8_t hits = 0;
};

// Written by the nav slot's fan-out.
struct NavReport {
  float vt_x_m = 0.0f;
  float vt_y_m = 0.0f;
  float cmd_heading_rad = 0.0f;
  float cmd_speed_mps = 0.0f;
  uint8_t waypoint_index = 0;
  uint8_t guidance_mode = 3;  // telemetry_target::guidance_mode values
  bool stop = false;
  bool vt_waiting = false;
  uint8_t track_count = 0;  // confirmed tracks
  TrackSummary tracks[kReportTracks] = {};
};

// Written by the control slot's fan-out.
struct ControlReport {
  float left_radps = 0.0f;
  float right_radps = 0.0f;
  bool enable = false;
  uint8_t causes = 0;
};

enum class TelemetryState : uint8_t { Waiting, Reporting };

class Telemetry final : public rt::PolledMachine<Telemetry, TelemetryState> {
 public:
  using State = TelemetryState;
  static constexpr const char* kName = "master.telemetry";
  static constexpr const char* kStateNames[] = {"Waiting", "Reporting"};
  static const rt::Rule<Telemetry, State> kTable[1];

  struct Ports {
    rt::RateTransition<dead_reckoning::Pose>* pose = nullptr;
    rt::RateTransition<NavReport>* nav = nullptr;
    rt::RateTransition<ControlReport>* control = nullptr;
    const rt::SchedulerCore* schedule = nullptr;
    can::CanTx* tx = nullptr;
    uint32_t tick_us = 1000;
  };

  explicit Telemetry(const char* instance_name = nullptr) : PolledMachine(instance_name, State::Waiting) {}
  void connect(const Ports& ports) { ports_ = ports; }

  uint32_t reports() const { return reports_; }
  uint32_t frames_refused() const { return refused_; }  // by the transmit queue

  void on_release();

 private:
  bool have_pose() { return have_pose_; }
  void send(can::CanFrame& f);
  void report(uint32_t tick, const dead_reckoning::Pose& pose);

  Ports ports_{};
  bool have_pose_ = false;
  uint32_t reports_ = 0;
  uint32_t refused_ = 0;
};

inline constexpr rt::Rule<Telemetry, TelemetryState> Telemetry::kTable[1] = {
    {State::Waiting, State::Reporting, "first_pose", &Telemetry::have_pose, nullptr},
};

}  // namespace ugv::nodes::master
