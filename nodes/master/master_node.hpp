#pragma once
// The master node (docs/design.md §1, §4–§7): from the CAN frames of the sensor nodes
// and the tracks' encoder counts to the four PWM duties of the H-bridges.
//
//   slot            period phase   machines (in order)
//   can_rx            1 ms    0    CanRx → compass/gps_lrf NodeMonitor, CompassInput, GpsInput,
//                                  ScanReceiver, ScanInput
//   can_tx            1 ms    0    CanTx
//   dead_reckoning   10 ms    1    EncoderInput, DeadReckoning, GpsAiding, PoseRecorder
//   control          20 ms    3    TankController, PwmOut
//   nav             100 ms    5    Mapper, Waypoints, VirtualTarget, Follower, NavReporter
//   heartbeat       100 ms    7    NodeBeat (master_heartbeat; master_status every 10th)
//   telemetry      1000 ms    9    Telemetry (pose, motion, target, command, tracks, slots)
//
// The node is one declaration (master_node.cpp): the node object's machines,
// the slot table above and a channel table {writer port, reader port}, from
// which the runtime derives every crossing between slots (runtime/node.hpp):
// compass samples, GPS fixes and laser scans can_rx → dead_reckoning / nav;
// the pose dead_reckoning → nav, control, telemetry; the guidance command and
// the map's stamp nav → control (unit delay); the wheel command and the nav
// report → telemetry.
//
// Clocks. Sensor frames carry their node's clock; the NodeMonitor of each sensor
// node relates it to ours through the heartbeats, and every sample is put on
// the master's clock where it arrives. The master's clock is tick · msg::kTickUs.
//
// Safety (machines/controller): speed zero within one control period when the
// pose, the map's newest scan or the guidance command is stale, and on the stop
// flag (mission finished). The pose is stale, too, while the board has no fresh
// encoder counts. A silent gps_lrf node stops the scans, so the map
// goes stale and the vehicle stops; a silent compass leaves dead reckoning on
// the encoders (flagged), which can still drive.
//
// Static storage only (no heap): the node object is rebuilt in place by start(),
// so the node can be restarted (tests, simulation runs) with a fresh state.
#include <cstdint>

#include <Eigen/Core>

#include "machines/can/can_frame.hpp"
#include "machines/can/can_tx.hpp"
#include "machines/controller/tank_controller.hpp"
#include "machines/dead_reckoning/dead_reckoning.hpp"
#include "machines/dead_reckoning/gps_aiding.hpp"
#include "machines/guidance/follower.hpp"
#include "machines/guidance/virtual_target.hpp"
#include "machines/guidance/waypoints.hpp"
#include "machines/mapper/mapper.hpp"
#include "machines/pwm/pwm_out.hpp"
#include "nodes/master/gps_input.hpp"
#include "nodes/master/inputs.hpp"
#include "nodes/master/master_config.hpp"
#include "runtime/ring.hpp"
#include "runtime/scheduler.hpp"
#include "runtime/text.hpp"
#include "msg/units.hpp"

namespace ugv::nodes::master {

// At 500 kbit/s at most ~4.5 frames arrive per ms; 16 per release drains that
// with room, and the ring holds 8 ms of a saturated bus.
inline constexpr size_t kCanRxRing = 32;
inline constexpr uint16_t kCanRxBudget = 16;
// Telemetry sends 4 + one per track + one per slot frames at once.
inline constexpr uint16_t kCanQueue = 48;
// 1.00 s at 100 Hz: over twice the oldest a scan can be when it is mapped (100 ms
// sweep, ~50 ms on the bus, up to 100 ms to the nav release, 3 releases waiting
// for the pose).
inline constexpr uint16_t kPoseHistory = 100;

// Prepares the node to run from logical tick `first_tick`. May be called again:
// every machine, ring and counter starts afresh.
void start(uint32_t first_tick, can::CanPort port, const Board& board, const Config& config = Config{});

// One base tick: every slot due at `tick` (`now_tick`: the board's current tick).
void run_tick(uint32_t tick, uint32_t now_tick);

// Filled by the board's CAN receive interrupt (time_us stamped on arrival,
// master clock).
rt::Ring<can::CanFrame, kCanRxRing>& can_rx();

rt::SchedulerCore& scheduler();
// How many slots the node's table has (known before start(): a PIL image tells
// its host at boot).
uint8_t slot_count();

// Read-only views for tools, tests and the simulation's report.
const dead_reckoning::DeadReckoning& dead_reckoning();
const dead_reckoning::GpsAiding& gps_aiding();
const GpsInput& gps_input();
const mapper::Mapper& mapper();
const guidance::ThreatField& threat_field();  // what guidance steers by
const guidance::Waypoints& waypoints();
const guidance::VirtualTarget& virtual_target();
const guidance::Follower& follower();
const controller::TankController& controller();
const pwm::PwmOut& pwm_out();
const can::NodeMonitor& compass_monitor();
const can::NodeMonitor& gps_lrf_monitor();

struct Counters {
  uint32_t compass_samples = 0;
  uint32_t compass_no_clock = 0;   // compass frames before the compass node's clock was known
  uint32_t encoders_stale = 0;     // dead-reckoning releases without fresh encoder counts
  uint32_t gps_fixes = 0;
  uint32_t scans_received = 0;
  uint32_t scans_dropped = 0;      // by the receiver (gaps, CRC, timeouts)
  uint32_t scans_unusable = 0;     // complete, but not a scan the mapper can take
  uint32_t scans_mapped = 0;
  uint32_t can_rx_overflows = 0;
  uint32_t can_sent = 0;
  uint32_t can_dropped = 0;
  uint32_t slot_overruns = 0;
  uint32_t telemetry_reports = 0;
};
Counters counters();

void format_status(rt::Text& out);

}  // namespace ugv::nodes::master
