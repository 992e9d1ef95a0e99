// ugv replay LOG: the master node offline, in lockstep, fed from a candump log
// of what it received; prints its decisions and checks them against the frames
// the master sent in the logged run.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "boards/sim/lockstep.hpp"
#include "hostsim/bus/candump.hpp"
#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/master_config.hpp"
#include "machines/can/message_map.hpp"
#include "nodes/master/master_node.hpp"
#include "tools/bench/master_feed.hpp"
#include "tools/bench/node_log.hpp"
#include "tools/command.hpp"
#include "tools/scenario_path.hpp"

namespace {

namespace bench = ugv::tools::bench;
namespace can = ugv::can;
namespace master = ugv::nodes::master;

constexpr const char* kUsage =
    "usage: ugv replay LOG [--scenario FILE] [--vehicle FILE] [--every S] [--quiet]\n"
    "\n"
    "Runs the master node offline, tick by tick, on the frames of a candump log:\n"
    "the log of `ugv node master --log FILE` (its first line gives the node's clock,\n"
    "vehicle and scenario), or the can.log of `ugv sim --drive-frames` (simulation time;\n"
    "the scenario, and a vehicle given to `ugv sim`, are read from the summary.json\n"
    "beside it). Every frame the master did not\n"
    "send reaches it at the tick it reached the live node (its receive stamp on the\n"
    "node's clock); encoder counts come from the log's plant_encoders frames.\n"
    "\n"
    "Prints the master's decisions every S seconds (default 1): commanded heading\n"
    "and speed, guidance mode, the waypoint it runs to. Then compares, message by\n"
    "message, the frames the replayed master sent with those the logged master sent:\n"
    "duties (plant_pwm), heartbeats, telemetry of pose, motion, target, commands and\n"
    "tracks (not slot times nor status counters: those are measured times).\n"
    "\n"
    "  --scenario FILE   the master's scenario (default: the one the log names; none: the\n"
    "                    default mission)\n"
    "  --vehicle FILE    the master's vehicle (default: the one the log names, else the\n"
    "                    scenario's, else thesis-tank)\n"
    "  --every S         seconds between decision lines (0: none)\n"
    "  --quiet           no decision lines\n"
    "\n"
    "Exit status: 0 the replay sent what the logged master sent (or the log holds\n"
    "no frame of the master to compare), 1 it differs, 2 bad arguments or log.\n";

constexpr double kRadToDeg = 57.295779513082320876798;

struct Capture {
  std::map<uint16_t, std::vector<can::CanFrame>> sent;
  static bool send(void* self, const can::CanFrame& f) {
    static_cast<Capture*>(self)->sent[f.id].push_back(f);
    return true;
  }
};

bool compared(uint16_t id) {
  const can::Message* m = can::find_message(id);
  return m != nullptr && m->sender == can::Node::master && id != can::id::telemetry_slot &&
         id != can::id::master_status;
}

std::string hex(const can::CanFrame& f) {
  char buf[40];
  int n = 0;
  for (uint8_t i = 0; i < f.dlc; ++i) n += std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), "%02X", f.data[i]);
  buf[n] = '\0';
  return buf;
}

int run(const std::vector<std::string>& args) {
  std::string log_path, scenario_arg, vehicle_arg;
  double every_s = 1.0;
  bool quiet = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--quiet") {
      quiet = true;
    } else if (a == "--scenario" || a == "--vehicle" || a == "--every") {
      if (i + 1 >= args.size()) return ugv::tools::usage_error("replay", a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--scenario") {
        scenario_arg = v;
      } else if (a == "--vehicle") {
        vehicle_arg = v;
      } else {
        char* end = nullptr;
        every_s = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !(every_s >= 0) || !std::isfinite(every_s)) {
          return ugv::tools::usage_error("replay", "bad interval: " + v);
        }
      }
    } else if (!a.empty() && a[0] == '-') {
      return ugv::tools::usage_error("replay", "unknown option " + a);
    } else if (log_path.empty()) {
      log_path = a;
    } else {
      return ugv::tools::usage_error("replay", "one LOG at a time");
    }
  }
  if (log_path.empty()) return ugv::tools::usage_error("replay", "which LOG");

  // The node's clock, from the header; a log without one is a simulation's:
  // simulation time, the master booted at tick 1 (hostsim/sim).
  ugv::boards::host::NodeClock clock{1, 0, 1.0, 1000};
  std::vector<bench::NodeLogRecord> records;
  try {
    const std::optional<bench::NodeLogHeader> header = bench::read_header(log_path);
    if (header) {
      if (header->node != "master") {
        std::cerr << "ugv replay: " << log_path << " is the " << header->node
                  << " node's log; replay runs the master from the master's log\n";
        return 2;
      }
      clock = header->clock;
      if (scenario_arg.empty()) scenario_arg = header->scenario;
      if (vehicle_arg.empty()) vehicle_arg = header->vehicle;
    } else if (scenario_arg.empty()) {
      const auto summary = std::filesystem::path(log_path).parent_path() / "summary.json";
      std::ifstream f(summary);
      if (f) {
        const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
        if (j.is_object() && j.contains("scenario") && j["scenario"].is_string()) scenario_arg = j["scenario"];
        if (vehicle_arg.empty() && j.is_object() && j.contains("vehicle") && j["vehicle"].is_string()) {
          vehicle_arg = j["vehicle"];
        }
      }
    }
    records = bench::read_node_log(log_path);
  } catch (const std::exception& e) {
    std::cerr << "ugv replay: " << e.what() << '\n';
    return 2;
  }
  ugv::hostsim::sim::MasterSetup setup;
  try {
    setup = ugv::hostsim::sim::master_setup(scenario_arg, vehicle_arg, ugv::tools::scenarios_dir());
  } catch (const std::exception& e) {
    std::cerr << "ugv replay: " << e.what() << '\n';
    return 2;
  }
  const master::Config& config = setup.config;
  const std::string scenario_name =
      (setup.scenario_file.empty() ? std::string("the default mission")
                                   : std::filesystem::path(setup.scenario_file).stem().string()) +
      ", vehicle " + setup.vehicle_name;
  if (records.empty()) {
    std::cerr << "ugv replay: " << log_path << " holds no frames\n";
    return 2;
  }

  std::map<uint16_t, std::vector<can::CanFrame>> live;
  std::map<uint16_t, std::vector<int64_t>> live_t_ns;
  size_t received = 0;
  for (const auto& r : records) {
    const can::Message* m = can::find_message(r.frame.id);
    if (m != nullptr && m->sender == can::Node::master) {
      live[r.frame.id].push_back(r.frame);
      live_t_ns[r.frame.id].push_back(r.t_ns);
    } else {
      ++received;
    }
  }

  // Lockstep: slot times from the replay's own clock, not the host's.
  ugv::boards::sim::Lockstep virtual_clock(clock.tick_us);
  virtual_clock.install();
  Capture capture;
  const can::CanPort port{&capture, &Capture::send};
  bench::MasterFeed feed(clock, port);
  feed.start(port, config);

  const int64_t last_stamp_us = records.back().t_ns / 1000;
  const uint32_t last_tick = clock.node_us(last_stamp_us) / clock.tick_us + 2;
  const uint32_t every_ticks = every_s > 0 ? static_cast<uint32_t>(std::llround(every_s * 1e6 / clock.tick_us)) : 0;
  if (!quiet && every_ticks > 0) {
    std::printf("replaying %s: %zu frames to the master, scenario %s\n", log_path.c_str(), received,
                scenario_name.c_str());
    std::printf("%9s %12s %10s %-8s %s\n", "t_s", "heading_deg", "speed_mps", "mode", "waypoint");
  }
  size_t next = 0;
  uint32_t ticks = 0;
  for (uint32_t tick = clock.first_tick; static_cast<int32_t>(tick - last_tick) <= 0; ++tick, ++ticks) {
    // In log order, each at the tick the live node read it (its stamp's tick,
    // or the later one a note gives). The master's own frames are stamped when
    // it sent them, which says nothing of when it read the others: passed over.
    while (next < records.size()) {
      const bench::NodeLogRecord& r = records[next];
      const can::Message* m = can::find_message(r.frame.id);
      if (m != nullptr && m->sender == can::Node::master) {
        ++next;
        continue;
      }
      if (!clock.due_by(clock.node_us(r.t_ns / 1000), tick)) break;
      if (r.read_tick && static_cast<int32_t>(tick - *r.read_tick) < 0) break;
      feed.receive(r.frame, r.t_ns / 1000, tick);
      ++next;
    }
    feed.run_tick(tick, tick);
    virtual_clock.advance();
    if (!quiet && every_ticks > 0 && ticks % every_ticks == every_ticks - 1) {
      const ugv::msg::GuidanceCommand& c = master::follower().command();
      double heading_deg = std::fmod(c.heading_rad * kRadToDeg, 360.0);
      if (heading_deg < 0) heading_deg += 360.0;
      std::printf("%9.3f %12.2f %10.3f %-8s %d/%d%s\n", (ticks + 1) * clock.tick_us * 1e-6, heading_deg,
                  c.speed_mps, master::follower().state_name(), master::waypoints().status().index + 1,
                  master::waypoints().status().count, c.stop ? " stop" : "");
    }
  }

  // Message by message: the first difference of each, with the live frame's
  // time on the node's clock.
  size_t compared_frames = 0;
  bool equal = true;
  std::vector<std::string> differences;
  for (const auto& [id, frames] : live) {
    if (!compared(id)) continue;
    const std::vector<can::CanFrame>& mine = capture.sent[id];
    const std::vector<int64_t>& times = live_t_ns[id];
    const char* name = can::message(id).name;
    for (size_t i = 0; i < frames.size(); ++i) {
      if (i >= mine.size()) {
        differences.push_back(std::string(name) + ": the replay sent " + std::to_string(mine.size()) +
                              ", the live master " + std::to_string(frames.size()));
        break;
      }
      if (mine[i].dlc != frames[i].dlc || std::memcmp(mine[i].data, frames[i].data, frames[i].dlc) != 0) {
        char at[32];
        std::snprintf(at, sizeof at, "%.3f", (clock.node_us(times[i] / 1000) - clock.first_tick * clock.tick_us) * 1e-6);
        differences.push_back(std::string(name) + " #" + std::to_string(i + 1) + " at " + at + " s: live " +
                              hex(frames[i]) + ", replay " + hex(mine[i]));
        break;
      }
      ++compared_frames;
    }
  }
  equal = differences.empty();
  const master::Counters mc = master::counters();
  std::printf("replayed %u ticks (%.1f s): %zu frames in, master sent %zu plant_pwm, %zu telemetry_command\n", ticks,
              ticks * clock.tick_us * 1e-6, received, capture.sent[can::id::plant_pwm].size(),
              capture.sent[can::id::telemetry_command].size());
  std::printf("final: waypoint %d/%d, follower %s, scans mapped %u, gps fixes %u\n",
              master::waypoints().status().index + 1, master::waypoints().status().count,
              master::follower().state_name(), mc.scans_mapped, mc.gps_fixes);
  if (compared_frames == 0 && equal) {
    std::printf("the log holds no frame the master sent: nothing to compare\n");
    return 0;
  }
  if (equal) {
    std::printf("the replay sent what the logged master sent: %zu frames equal (duties, heartbeats, telemetry)\n",
                compared_frames);
    return 0;
  }
  std::printf("the replay DIFFERS from the logged master (%zu frames equal before the first difference of each "
              "message):\n", compared_frames);
  for (const std::string& d : differences) std::printf("  %s\n", d.c_str());
  return 1;
}

}  // namespace

UGV_COMMAND(replay, "replay", "run the master offline from a candump log and check its decisions", kUsage, &run);
