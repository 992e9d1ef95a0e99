#pragma once
// Telemetry: once a second the master's state as CAN frames for loggers and
// tools (message map 0x600…): pose, motion, target, command, one frame per
// obstacle track and one per slot of the schedule. It reads the other slots
// through its input ports, never their machines: the pose, the nav slot's
// report (NavReporter, below) and the wheel command.
//
// NavReporter, last in the nav slot: what the nav slot decided, condensed for
// the 1 Hz telemetry (virtual target, command, waypoint, mode, tracks).
//
//   ┌─────────┐ first_report ┌───────────┐
//   │ Waiting │─────────────▶│ Reporting │
//   └─────────┘              └───────────┘
//
//   ┌─────────┐ first_pose (dead reckoning has published) ┌───────────┐
//   │ Waiting │─────────────────────────────────────────▶│ Reporting │
//   └─────────┘                                           └───────────┘
#include <cstdint>

#include "machines/can/can_tx.hpp"
#include "machines/mapper/tracks.hpp"
#include "msg/messages.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"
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

// Written by NavReporter.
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

enum class TelemetryState : uint8_t { Waiting, Reporting };

class Telemetry final : public rt::PolledMachine<Telemetry, TelemetryState> {
 public:
  using State = TelemetryState;
  static constexpr const char* kName = "master.telemetry";
  static constexpr const char* kStateNames[] = {"Waiting", "Reporting"};
  static const rt::Rule<Telemetry, State> kTable[1];

  // Sends through `tx`; reports the slots of `schedule` (either may be null).
  Telemetry(can::CanTx* tx, const rt::SchedulerCore* schedule, const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Waiting), tx_(tx), schedule_(schedule) {}

  rt::In<msg::Pose> pose;
  rt::In<NavReport> nav;
  rt::In<msg::WheelCommand> wheels;
  static constexpr auto kInputs = rt::inputs(&Telemetry::pose, &Telemetry::nav, &Telemetry::wheels);

  uint32_t reports() const { return reports_; }
  uint32_t frames_refused() const { return refused_; }  // by the transmit queue

  void on_release();

 private:
  bool have_pose() { return have_pose_; }
  void send(can::CanFrame& f);
  void report(uint32_t tick, const msg::Pose& pose);

  can::CanTx* tx_;
  const rt::SchedulerCore* schedule_;
  bool have_pose_ = false;
  uint32_t reports_ = 0;
  uint32_t refused_ = 0;
};

inline constexpr rt::Rule<Telemetry, TelemetryState> Telemetry::kTable[1] = {
    {State::Waiting, State::Reporting, "first_pose", &Telemetry::have_pose, nullptr},
};

enum class NavReporterState : uint8_t { Waiting, Reporting };

class NavReporter final : public rt::PolledMachine<NavReporter, NavReporterState> {
 public:
  using State = NavReporterState;
  static constexpr const char* kName = "master.nav_reporter";
  static constexpr const char* kStateNames[] = {"Waiting", "Reporting"};
  static const rt::Rule<NavReporter, State> kTable[1];

  explicit NavReporter(const char* instance_name = nullptr) : PolledMachine(instance_name, State::Waiting) {}

  rt::In<msg::VtStatus> vt;
  rt::In<msg::WaypointStatus> waypoints;
  rt::In<msg::GuidanceCommand> command;
  rt::Uses<mapper::TrackTable> tracks;
  rt::Out<NavReport> report;
  static constexpr auto kInputs =
      rt::inputs(&NavReporter::vt, &NavReporter::waypoints, &NavReporter::command, &NavReporter::tracks);

  void on_release();

 private:
  bool always() { return true; }
};

inline constexpr rt::Rule<NavReporter, NavReporterState> NavReporter::kTable[1] = {
    {State::Waiting, State::Reporting, "first_report", &NavReporter::always, nullptr},
};

}  // namespace ugv::nodes::master
