#pragma once
// The plant: hostsim's world in real time (or K times faster), for nodes that
// run as their own processes on a CAN interface — the bench without the tank.
//
//   GPS, LRF, compass byte streams ──pseudo-terminals──▶ gps_lrf and compass nodes
//   the LRF's commands             ◀─────────────────── (SCIP, 115200 → 750000 baud)
//   plant_encoders every 10 ms     ──CAN──▶ master node
//   four duties (plant_pwm)        ◀──CAN── master node, every control release
//
// The world advances one 1 ms step per tick of a Pacer at 1 ms / K, so the
// nodes must be told the same K. Sensor bytes are those hostsim's sensors put
// on their lines (at their baud rates, in world time); a byte sent at another
// rate than the node's end of the pty is dropped as a framing error. Duties
// older than pwm_timeout_s (a silent master) are zero: the motors stop, as an
// H-bridge board's watchdog would stop them.
//
// The plant also watches the whole bus (one unfiltered socket): its can.log is
// every frame on the bus, stamped in world time, and the bus load is counted
// as a 500 kbit/s bus would carry the frames in world time. The master's
// telemetry (1 Hz) gives what the plant cannot see itself: the master's pose
// estimate, its commands, the waypoint it runs to and the stop flag, and its
// obstacle tracks.
//
// The run ends when the master reports the mission finished (stop flag) and
// the vehicle is at rest, on a collision, at the time limit, or when `stop`
// is set. The result is ugv sim's SimResult, for the same summary.json; what a
// plant cannot know stays empty (see plant.cpp: run_plant).
#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "hostsim/plant/pty.hpp"
#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/simulation.hpp"
#include "machines/can/can_frame.hpp"

namespace ugv::hostsim::plant {

struct PlantOptions {
  std::string can_interface = "can0";
  double time_scale = 1.0;
  std::optional<double> time_limit_s;  // overrides the scenario's
  // Symbolic links made to the ptys' slaves (empty: none; the /dev/pts paths
  // are printed either way).
  std::string gps_link, lrf_link, compass_link;
  // Starts the world once the master, compass and gps_lrf heartbeats are heard.
  bool wait_for_nodes = true;
  double pwm_timeout_s = 0.1;
  double sample_period_s = 0.05;
  const std::atomic<bool>* stop = nullptr;
  // Status lines (the pty paths, waiting, progress about every 5 world seconds).
  std::function<void(const std::string&)> say;
  // When the world starts (CLOCK_REALTIME ns of world time 0), and every frame
  // received or sent from then on with its CLOCK_REALTIME stamp: for a log.
  std::function<void(int64_t start_realtime_ns)> on_start;
  std::function<void(const can::CanFrame& frame, int64_t realtime_ns)> on_frame;
};

// Throws std::runtime_error for what prevents the run (no CAN interface, no
// ptys), naming it.
sim::SimResult run_plant(const scenario::Scenario& scenario, const PlantOptions& options);

}  // namespace ugv::hostsim::plant
