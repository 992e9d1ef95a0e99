// ugv plant: hostsim's world in real time for nodes that run as their own
// processes (ugv node … --can IFACE): sensor byte streams on pseudo-terminals,
// encoder counts and duties as CAN frames (hostsim/plant).
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hostsim/plant/plant.hpp"
#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/outputs.hpp"
#include "tools/bench/node_log.hpp"
#include "tools/command.hpp"
#include "tools/scenario_path.hpp"

namespace {

constexpr const char* kUsage =
    "usage: ugv plant [--can IFACE] [--scenario FILE] [--time-scale K] [--gps PATH] [--lrf PATH]\n"
    "                 [--compass PATH] [--out DIR] [--log FILE] [--time-limit S] [--no-wait] [--quiet]\n"
    "\n"
    "The simulated vehicle and its world for nodes running as processes on a CAN\n"
    "interface (ugv node compass|gps-lrf|master --can IFACE): the scenario's tank,\n"
    "obstacles and sensors in real time, or K times faster. It makes one\n"
    "pseudo-terminal per sensor line and prints their paths (the nodes open them as\n"
    "serial ports): the GPS sends GGA/RMC, the compass HDT, the Hokuyo URG-04LX\n"
    "answers SCIP 2.0 at its real byte timing. Encoder counts go to the master as\n"
    "plant_encoders frames every 10 ms; the master's duties (plant_pwm) drive the\n"
    "tracks, and stop them when none has come for 100 ms. The world starts once the\n"
    "master, compass and gps_lrf heartbeats are heard.\n"
    "\n"
    "The run ends when the master reports the mission finished and the vehicle is at\n"
    "rest, on a collision, at the time limit, or on SIGINT/SIGTERM. Then it prints a\n"
    "summary and writes into DIR (default out/plant-<scenario>/) what `ugv sim` writes:\n"
    "summary.json, can.log (every frame on the bus, in world time), trajectory.svg,\n"
    "heading.svg. What only the master knows comes from its telemetry (1 Hz): its\n"
    "pose (pose errors), its tracks (obstacle errors), the waypoint it runs to.\n"
    "Slot statistics are each node's own: they print them when they stop.\n"
    "\n"
    "  --can IFACE       the CAN interface (default can0)\n"
    "  --scenario FILE   a scenario file or name (default thesis-obstacle-1); give the\n"
    "                    master the same one (ugv node master --scenario)\n"
    "  --time-scale K    K times faster than real time; every node needs the same K\n"
    "                    (default 1)\n"
    "  --gps PATH, --lrf PATH, --compass PATH\n"
    "                    also make PATH a symbolic link to that pseudo-terminal\n"
    "                    (an existing link is replaced, a file never)\n"
    "  --out DIR         where the files go\n"
    "  --log FILE        every frame received and sent, candump format with wall-clock\n"
    "                    stamps (as ugv node --log)\n"
    "  --time-limit S    stop after S world seconds (default: the scenario's)\n"
    "  --no-wait         start the world at once, without waiting for the nodes\n"
    "  --quiet           no status lines\n"
    "\n"
    "Exit status: 0 the mission succeeded by the truth (the world's vehicle inside every\n"
    "waypoint's circle, in order, no collision), 1 it did not, 2 bad arguments, scenario,\n"
    "CAN interface or pseudo-terminals.\n";

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

int run(const std::vector<std::string>& args) {
  namespace plant = ugv::hostsim::plant;
  plant::PlantOptions o;
  std::string scenario_arg = "thesis-obstacle-1", out_dir, log_path;
  bool quiet = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--no-wait") {
      o.wait_for_nodes = false;
      continue;
    }
    if (a == "--quiet") {
      quiet = true;
      continue;
    }
    const bool takes_value = a == "--can" || a == "--scenario" || a == "--time-scale" || a == "--gps" ||
                             a == "--lrf" || a == "--compass" || a == "--out" || a == "--log" ||
                             a == "--time-limit";
    if (!takes_value) return ugv::tools::usage_error("plant", "unknown option " + a);
    if (i + 1 >= args.size()) return ugv::tools::usage_error("plant", a + " needs a value");
    const std::string& v = args[++i];
    if (a == "--can") {
      o.can_interface = v;
    } else if (a == "--scenario") {
      scenario_arg = v;
    } else if (a == "--gps") {
      o.gps_link = v;
    } else if (a == "--lrf") {
      o.lrf_link = v;
    } else if (a == "--compass") {
      o.compass_link = v;
    } else if (a == "--out") {
      out_dir = v;
    } else if (a == "--log") {
      log_path = v;
    } else {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(x > 0) || !std::isfinite(x)) {
        return ugv::tools::usage_error("plant", "bad number for " + a + ": " + v);
      }
      if (a == "--time-scale") {
        if (x > 1000) return ugv::tools::usage_error("plant", "time scale above 1000: " + v);
        o.time_scale = x;
      } else {
        o.time_limit_s = x;
      }
    }
  }
  ugv::hostsim::scenario::Scenario scenario;
  std::string scenario_path;
  try {
    scenario_path = ugv::hostsim::scenario::resolve_scenario(scenario_arg, ugv::tools::scenarios_dir()).string();
    scenario = ugv::hostsim::scenario::load_scenario(scenario_path);
  } catch (const std::exception& e) {
    std::cerr << "ugv plant: " << e.what() << '\n';
    return 2;
  }
  if (out_dir.empty()) out_dir = "out/plant-" + scenario.name;

  std::unique_ptr<ugv::tools::bench::NodeLog> log;
  std::string log_error;
  if (!log_path.empty()) {
    o.on_start = [&](int64_t start_ns) {
      ugv::tools::bench::NodeLogHeader h;
      h.node = "plant";
      h.interface = o.can_interface;
      h.clock.first_tick = 0;
      h.clock.epoch_us = start_ns / 1000;
      h.clock.time_scale = o.time_scale;
      h.scenario = scenario_path;
      log = std::make_unique<ugv::tools::bench::NodeLog>(log_path, h);
    };
    o.on_frame = [&](const ugv::can::CanFrame& f, int64_t t_ns) {
      if (log) log->write(f, t_ns);
    };
  }
  if (!quiet) {
    o.say = [](const std::string& line) { std::fprintf(stderr, "ugv plant: %s\n", line.c_str()); };
  }
  o.stop = &g_stop;
  struct sigaction sa {};
  sa.sa_handler = &on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  if (!quiet) {
    std::fprintf(stderr, "ugv plant: %s, %g× real time, on %s\n", scenario.name.c_str(), o.time_scale,
                 o.can_interface.c_str());
  }

  ugv::hostsim::sim::SimResult result;
  try {
    result = plant::run_plant(scenario, o);
  } catch (const std::exception& e) {
    std::cerr << "ugv plant: " << e.what() << '\n';
    return 2;
  }
  try {
    if (log) log->flush();
    ugv::hostsim::sim::write_outputs(result, scenario, out_dir);
  } catch (const std::exception& e) {
    std::cerr << "ugv plant: " << e.what() << '\n';
    return 1;
  }
  std::cout << ugv::hostsim::sim::human_summary(result) << "  written to " << out_dir << "/\n";
  return result.success ? 0 : 1;
}

}  // namespace

UGV_COMMAND(plant, "plant", "the simulated vehicle in real time for nodes on a CAN interface", kUsage, &run);
