#pragma once
// The three nodes as the closed loop (simulation.cpp) drives them, in one of two
// forms: the node code linked into this process (host_node_set(), `ugv sim`), or
// each node's firmware image on an emulated Cortex-M3 (hostsim/pil, `ugv pil`).
// The loop owns the world, the sensors and the bus; a NodeSet only carries what
// crosses a node's pins: serial bytes, CAN frames, encoder counts, PWM duties —
// plus read-only views of the master for the run's report.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hostsim/bus/can_bus.hpp"
#include "machines/can/can_frame.hpp"
#include "machines/dead_reckoning/dead_reckoning.hpp"
#include "machines/pwm/pwm_out.hpp"
#include "nodes/compass/compass_node.hpp"
#include "nodes/master/master_node.hpp"
#include "runtime/ticklog.hpp"

namespace ugv::hostsim::sim {

struct NodeSetup {
  nodes::compass::Config compass{};
  nodes::master::Config master{};
  uint32_t compass_first_tick = 0, gps_lrf_first_tick = 0, master_first_tick = 0;
  bus::CanBus* bus = nullptr;
  int compass_node = -1, gps_lrf_node = -1, master_node = -1;  // bus indices
  std::function<void(uint32_t)> lrf_bitrate;                    // the node set the LRF line's rate
  std::function<msg::EncoderCounts()> read_encoders;
  std::function<void(const msg::PwmDuty&)> write_pwm;
  // The master's encoders and duties travel as drive frames (plant_encoders,
  // plant_pwm) over the bus instead: the loop puts a plant node on it.
  bool drive_frames = false;
  // Where each node's trace records go.
  rt::TickLogBase* compass_log = nullptr;
  rt::TickLogBase* gps_lrf_log = nullptr;
  rt::TickLogBase* master_log = nullptr;
};

// The master after a tick.
struct MasterTick {
  int waypoint_index = 0;
  bool waypoints_done = false;
  bool controller_stopped = false;
  uint32_t scans_mapped = 0;
};

struct TrackView {
  double x_m = 0, y_m = 0, r_m = 0;
  int hits = 0;
  bool confirmed = false;
};

struct MasterProbe {
  double est_x_m = 0, est_y_m = 0, est_heading_rad = 0;
  double vt_x_m = 0, vt_y_m = 0;
  double cmd_heading_rad = 0, cmd_speed_mps = 0;
  int follower_state = 0;
  std::vector<TrackView> tracks;
};

struct SlotFigures {
  std::string node, slot;
  uint32_t period_ticks = 0;
  uint32_t runs = 0, min_us = 0, max_us = 0;
  uint64_t total_us = 0;
  uint32_t overruns = 0, slips = 0;
};

// What the loop reports at the end.
struct NodeFinal {
  std::vector<SlotFigures> slots;
  nodes::master::Counters master{};
  uint32_t follower_traps = 0, follower_side_switches = 0;
  std::string follower_state;
  std::vector<TrackView> tracks;
  std::function<double(double x_m, double y_m)> threat;  // what guidance steered by
  double restricted_level = 0;
  uint32_t gps_lrf_scans_sent = 0, gps_lrf_scans_refused = 0, gps_lrf_nmea_rejected = 0,
           gps_lrf_scip_errors = 0, gps_lrf_can_dropped = 0;
  std::string master_status, compass_status, gps_lrf_status;
  uint64_t drive_encoder_frames_lost = 0, drive_pwm_frames_sent = 0;  // with drive frames
};

class NodeSet {
 public:
  virtual ~NodeSet() = default;
  virtual void start(const NodeSetup& setup) = 0;
  // Bytes received on the nodes' serial ports by this tick; return those lost.
  virtual uint64_t compass_rx(const std::vector<uint8_t>& bytes) = 0;
  virtual uint64_t gps_rx(const std::vector<uint8_t>& bytes) = 0;
  virtual uint64_t lrf_rx(const std::vector<uint8_t>& bytes) = 0;
  // Step 2 of the loop begins for sim tick k: the bus delivers next.
  virtual void bus_tick(uint64_t k) { (void)k; }
  // A frame from the bus for the master, stamped with its clock (time_us).
  virtual void master_can_rx(const can::CanFrame& frame) = 0;
  // Step 3 of the loop: every node runs its tick (sim tick k). The SCIP commands
  // the gps_lrf node sent are appended to `lrf_commands`. With `probe`, probe()
  // then tells the master's state; with `points`, a scan the master mapped in
  // this tick leaves its points in `laser_hits`.
  virtual void run_tick(uint64_t k, bool probe, bool points, std::string& lrf_commands,
                        std::vector<std::pair<float, float>>& laser_hits) = 0;
  virtual MasterTick master_tick() const = 0;
  virtual MasterProbe probe() const = 0;
  virtual NodeFinal finish() = 0;
};

// The nodes' code linked into this process (slot times from whichever clock the
// loop installed).
std::unique_ptr<NodeSet> host_node_set();

}  // namespace ugv::hostsim::sim
