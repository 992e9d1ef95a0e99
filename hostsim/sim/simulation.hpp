#pragma once
// The closed loop (docs/design.md §9): the scenario's world and sensors, the three
// nodes — compass, gps_lrf and master, the same code as on the vehicle — and the
// CAN bus among them, advanced together one 1 ms base tick at a time.
//
// Per tick t (in this order, so that what a node sees at t was complete at t):
//   1. the sensors put their bytes on their lines up to t (UART pacing at their
//      baud rates); bytes received by t go into the nodes' UART rings, and the
//      LRF takes the commands the gps_lrf node sent;
//   2. the bus runs up to t: frames whose end of frame is ≤ t reach the master's
//      receive ring, stamped with the master's clock;
//   3. each node runs its slots due at its own tick (the nodes boot at different
//      instants, so their clocks differ, as on the vehicle); their frames enter
//      their mailboxes at t;
//   4. the master's duties drive the tank, whose encoders it read in step 3;
//      the world steps to t + 1 ms.
// Nothing depends on the wall clock but the slot execution times (host
// measurements); the same scenario and seed give byte-identical logs.
//
// The nodes are single instances with static storage (as on their boards), so
// one Simulation runs at a time in a process.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/master_config.hpp"
#include "hostsim/sim/truth.hpp"
#include "machines/can/can_frame.hpp"
#include "nodes/master/master_node.hpp"

namespace ugv::hostsim::sim {

struct SimOptions {
  // Host: slot times are measured with the host's clock (they, and the frames
  // and tick-log durations that carry them, differ between runs). Virtual: the
  // lockstep clock, slot times zero, every output byte-identical between runs.
  enum class SlotClock { Host, Virtual };
  SlotClock slot_clock = SlotClock::Host;
  std::optional<uint64_t> seed;          // overrides the scenario's
  std::optional<double> time_limit_s;    // overrides the scenario's
  double sample_period_s = 0.05;         // trajectory and time-series samples
  bool keep_laser_hits = true;
  bool keep_can_log = true;              // every frame on the wire, in SimResult::can_log
  // When set, every frame on the wire is also written to this file (candump
  // format) as it ends, instead of being formatted from can_log afterwards.
  std::string can_log_file;
  bool keep_contours = true;             // restricted areas of the final map, for the plot
  // The bench's wiring instead of the tank's: encoder counts and duties travel
  // as drive frames (plant_encoders every 10 ms, plant_pwm) on the bus between
  // the master and a plant node, through the same board code as `ugv node
  // master` (boards/host PlantLink). The can.log then holds everything the
  // master received, so `ugv replay` can run the master from it.
  bool drive_frames = false;
  // Called about once a simulated second with (simulated s, time limit s).
  std::function<void(double, double)> progress;
};

struct Sample {
  double t_s;
  double x_m, y_m, heading_rad, speed_mps;           // the truth
  double est_x_m, est_y_m, est_heading_rad;          // the master's pose
  double vt_x_m, vt_y_m;
  double cmd_heading_rad, cmd_speed_mps;
  double clearance_m;
  int waypoint_index;
  int guidance_mode;  // follower state index
};

struct WaypointReached {
  int index;
  double x_m, y_m;
  double t_s;
};

struct ObstacleResult {
  double x_m, y_m, r_m;  // the truth
  bool mapped = false;
  double mapped_x_m = 0, mapped_y_m = 0, mapped_r_m = 0;
  double centre_error_m = 0, radius_error_m = 0;  // at the end, NF against the truth
  int hits = 0;
  // The map's own error: the mapped centre seen from the pose the master
  // believed, against the true centre seen from the true pose (body frame), over
  // the samples with the obstacle 0.5–3.5 m away and mapped. The navigation
  // error (GPS wander, compass bias) is in centre_error_m, not here.
  double relative_error_mean_m = 0, relative_error_max_m = 0;
  int relative_samples = 0;
};

struct SlotResult {
  std::string node, slot;
  uint32_t period_ticks;
  uint32_t runs;
  uint32_t max_us;
  double mean_us;
  uint32_t overruns, slips;
};

struct CanLogLine {
  int64_t t_ns;
  can::CanFrame frame;
};

struct SimResult {
  std::string scenario;
  std::string vehicle;  // the vehicle file, when another than the scenario's (`--vehicle`)
  uint64_t seed = 0;
  // By the truth (hostsim/sim/truth.hpp): the world's vehicle inside every
  // waypoint's circle, in order, without a collision.
  bool success = false;
  // By the master's belief: it reached every waypoint (waypoints_reached), without a collision.
  bool believed_success = false;
  // "mission complete", "waypoint missed" (the master believed the mission
  // complete, the truth says otherwise), "collision", "time limit", ...
  std::string outcome;
  std::vector<WaypointReached> waypoints_reached;  // as the master reported them
  std::vector<TrueWaypoint> true_waypoints;        // every waypoint, by the truth
  double proximity_m = 0;
  int waypoint_count = 0;
  bool collision = false;
  std::optional<double> collision_t_s;
  double min_clearance_m = 0;
  double path_length_m = 0;
  double mission_time_s = 0;
  double final_x_m = 0, final_y_m = 0;
  // The master's pose against the truth, over the samples.
  double pose_error_mean_m = 0, pose_error_max_m = 0;
  double heading_error_mean_deg = 0, heading_error_max_deg = 0;
  std::vector<ObstacleResult> obstacles;
  double bus_load_mean = 0, bus_load_peak = 0;
  uint64_t bus_frames = 0;
  std::vector<SlotResult> slots;
  double wall_s = 0;
  double sim_speed = 0;  // simulated seconds per wall second
  // Node counters worth a look when something went wrong.
  std::vector<std::pair<std::string, uint64_t>> counters;
  // For the plots and logs.
  std::vector<Sample> samples;
  std::vector<std::pair<float, float>> laser_hits;  // NF, as the master placed them
  std::vector<std::vector<std::pair<double, double>>> restricted_contours;
  std::vector<CanLogLine> can_log;
  std::string can_log_file;  // where the frames were written during the run, if anywhere
  std::vector<std::pair<std::string, std::vector<uint8_t>>> ticklogs;  // per node, serialised
  std::string final_guidance;  // the follower's state at the end
  std::string master_status, compass_status, gps_lrf_status;
  std::string bus_stats;
};

class NodeSet;

// The loop with the nodes linked into this process (`ugv sim`).
SimResult run(const scenario::Scenario& scenario, const SimOptions& options = SimOptions{});
// The same loop with another form of the nodes (hostsim/pil: firmware images on
// emulated Cortex-M3s).
SimResult run(const scenario::Scenario& scenario, const SimOptions& options, NodeSet& nodes);

}  // namespace ugv::hostsim::sim
