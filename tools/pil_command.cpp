// ugv pil: the mission with each node's firmware image on an emulated Cortex-M3
// (processor in the loop), closing the loop with the simulated world and bus.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hostsim/pil/qemu_node_set.hpp"
#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/outputs.hpp"
#include "hostsim/sim/simulation.hpp"
#include "tools/command.hpp"

namespace {

constexpr const char* kUsage =
    "usage: ugv pil [SCENARIO] [--vehicle V] [--seed N] [--out DIR] [--time-limit S] [--images DIR] [--json]\n"
    "               [--quiet]\n"
    "\n"
    "Runs SCENARIO (default thesis-obstacle-1) processor in the loop: the compass, gps_lrf\n"
    "and master nodes' firmware images (compass_node_pil.elf, gps_lrf_node_pil.elf,\n"
    "master_node_pil.elf), each in its own `qemu-system-arm -M mps2-an385 -icount shift=0`,\n"
    "their serial ports and CAN controllers routed over a framed link (COBS, CRC-16,\n"
    "sequence numbers; two host FIFOs the images read and write by semihosting) to the\n"
    "simulated world, sensors and CAN bus of `ugv sim`. The host\n"
    "advances the three one 1 ms tick at a time, so a run is reproducible. Writes into DIR\n"
    "(default out/pil-<scenario>/) what `ugv sim` writes (summary.json, can.log, tick logs with\n"
    "the targets' slot times, trajectory.svg, heading.svg), and adds to summary.json\n"
    "`target_slots`: per node and slot the runs, max and mean instructions measured on the\n"
    "target (CMSDK timer 1 around each slot, 40 instructions a count at shift=0), the CPU\n"
    "share of a 25 MHz core, overruns; and `target_nodes`: per node the clock calibration,\n"
    "CPU share and link counters. Prints the slot table.\n"
    "\n"
    "  --vehicle V       the vehicle instead of the scenario's (a file, or a name in the\n"
    "                    vehicles folder); the host sends its master's parameters to the\n"
    "                    master's image with the mission\n"
    "  --seed N          the noise seed (default: the scenario's)\n"
    "  --out DIR         where the files go\n"
    "  --time-limit S    stop after S simulated seconds (default: the scenario's)\n"
    "  --images DIR      the folder of the *_pil.elf images (default: the source tree's\n"
    "                    build/cortex-m3/boards/qemu_mps2_an385; UGV_PIL_IMAGES overrides)\n"
    "  --json            print summary.json on standard output instead of the summary\n"
    "  --quiet           no progress line\n"
    "\n"
    "Needs qemu-system-arm (Debian package qemu-system-arm) and the cortex-m3 build\n"
    "(cmake --preset cortex-m3 && cmake --build build/cortex-m3).\n"
    "Exit status: 0 the mission succeeded by the truth (the world's vehicle inside every\n"
    "waypoint's circle, in order, no collision), 1 it did not or a node failed, 2 bad\n"
    "arguments.\n";

std::filesystem::path scenarios_dir() {
  if (const char* env = std::getenv("UGV_SCENARIOS")) return env;
  if (std::filesystem::is_directory("scenarios")) return "scenarios";
  return std::filesystem::path(UGV_SOURCE_DIR) / "scenarios";
}

std::filesystem::path default_images() {
  if (const char* env = std::getenv("UGV_PIL_IMAGES")) return env;
  return std::filesystem::path(UGV_SOURCE_DIR) / "build/cortex-m3/boards/qemu_mps2_an385";
}

// Instructions per LRF scan on the gps_lrf node: everything its lrf_uart slot
// (SCIP parser and driver) and scan_tx slot (packing into CAN frames) spent over
// the run, divided by the scans sent; an upper bound, as idle releases count too.
double instructions_per_scan(const ugv::hostsim::pil::QemuNodeSet& nodes, uint64_t scans) {
  uint64_t total = 0;
  for (const auto& s : nodes.target_slots()) {
    if (s.node == "gps_lrf" && (s.slot == "lrf_uart" || s.slot == "scan_tx")) total += s.total_instructions;
  }
  return scans == 0 ? 0.0 : static_cast<double>(total) / static_cast<double>(scans);
}

std::string slot_table(const ugv::hostsim::pil::QemuNodeSet& nodes) {
  std::string out = "target slots (Cortex-M3 in QEMU, -icount shift=0; CPU share of 25 MHz):\n";
  char line[200];
  std::snprintf(line, sizeof line, "  %-8s %-15s %6s %8s %11s %11s %8s %4s\n", "node", "slot", "period", "runs",
                "max instr", "mean instr", "cpu %", "ovr");
  out += line;
  for (const auto& s : nodes.target_slots()) {
    std::snprintf(line, sizeof line, "  %-8s %-15s %6u %8u %11llu %11.0f %8.3f %4u\n", s.node.c_str(), s.slot.c_str(),
                  s.period_ticks, s.runs, static_cast<unsigned long long>(s.max_instructions), s.mean_instructions,
                  100.0 * s.cpu_share, s.overruns);
    out += line;
  }
  for (const auto& n : nodes.target_nodes()) {
    std::snprintf(line, sizeof line, "  %-8s total %.2f %% of 25 MHz; stack %u of %u B; clock check %.5f; link %llu B in, %llu B out\n",
                  n.node.c_str(), 100.0 * n.cpu_share, n.stack_used, n.stack_size, n.clock_ratio,
                  static_cast<unsigned long long>(n.link_bytes_to_node),
                  static_cast<unsigned long long>(n.link_bytes_from_node));
    out += line;
  }
  return out;
}

int run(const std::vector<std::string>& args) {
  std::string name = "thesis-obstacle-1";
  std::string out_dir, vehicle;
  bool json = false, quiet = false, named = false;
  ugv::hostsim::sim::SimOptions options;
  options.slot_clock = ugv::hostsim::sim::SimOptions::SlotClock::Virtual;  // the host's nodes are never ticked
  ugv::hostsim::pil::PilOptions pil;
  pil.image_dir = default_images();
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--json") {
      json = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--seed" || a == "--out" || a == "--time-limit" || a == "--images" || a == "--vehicle") {
      if (i + 1 >= args.size()) return ugv::tools::usage_error("pil", a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--vehicle") {
        vehicle = v;
      } else if (a == "--out") {
        out_dir = v;
      } else if (a == "--images") {
        if (!std::filesystem::is_directory(v)) return ugv::tools::usage_error("pil", "no such folder: " + v);
        pil.image_dir = v;
      } else if (a == "--seed") {
        uint64_t seed = 0;
        if (!ugv::tools::parse_seed(v, seed)) return ugv::tools::usage_error("pil", "bad seed: " + v);
        options.seed = seed;
      } else {
        double limit = 0.0;
        if (!ugv::tools::parse_seconds(v, limit)) return ugv::tools::usage_error("pil", "bad time limit: " + v);
        options.time_limit_s = limit;
      }
    } else if (!a.empty() && a[0] == '-') {
      return ugv::tools::usage_error("pil", "unknown option " + a);
    } else if (named) {
      return ugv::tools::usage_error("pil", "one scenario at a time (got " + name + " and " + a + ")");
    } else {
      name = a;
      named = true;
    }
  }
  ugv::hostsim::scenario::Scenario scenario;
  try {
    scenario = ugv::hostsim::scenario::load_scenario(ugv::hostsim::scenario::resolve_scenario(name, scenarios_dir()));
    if (!vehicle.empty()) ugv::hostsim::scenario::use_vehicle(scenario, ugv::hostsim::scenario::find_vehicle(vehicle));
  } catch (const std::exception& e) {
    std::cerr << "ugv pil: " << e.what() << '\n';
    return 2;
  }
  if (out_dir.empty()) out_dir = "out/pil-" + scenario.name;
  const auto wall_start = std::chrono::steady_clock::now();
  bool printed = false;
  if (!quiet) {
    options.progress = [&](double t_s, double limit_s) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      printed = true;
      std::fprintf(stderr, "\rugv pil: %s %.0f s simulated (limit %.0f s), %.0f s wall", scenario.name.c_str(), t_s,
                   limit_s, wall);
      std::fflush(stderr);
    };
  }
  ugv::hostsim::sim::SimResult result;
  nlohmann::json summary;
  std::string table;
  try {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    pil.qemu.console_log = std::filesystem::absolute(std::filesystem::path(out_dir) / "qemu-console.log");
    ugv::hostsim::pil::QemuNodeSet nodes(pil);
    const auto loop_start = std::chrono::steady_clock::now();
    result = ugv::hostsim::sim::run(scenario, options, nodes);
    const double loop_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
    if (printed) std::fprintf(stderr, "\n");
    ugv::hostsim::sim::write_outputs(result, scenario, out_dir);
    summary = ugv::hostsim::sim::summary_json(result);
    summary["mode"] = "processor in the loop (QEMU mps2-an385, -icount shift=0)";
    nlohmann::json slots = nlohmann::json::array();
    for (const auto& s : nodes.target_slots()) {
      slots.push_back({{"node", s.node}, {"slot", s.slot}, {"period_ticks", s.period_ticks}, {"runs", s.runs},
                       {"max_instructions", s.max_instructions}, {"mean_instructions", s.mean_instructions},
                       {"total_instructions", s.total_instructions}, {"cpu_share_25mhz", s.cpu_share},
                       {"overruns", s.overruns}});
    }
    summary["target_slots"] = slots;
    nlohmann::json tn = nlohmann::json::object();
    bool link_clean = true;
    for (const auto& n : nodes.target_nodes()) {
      tn[n.node] = {{"cpu_share_25mhz", n.cpu_share},
                    {"clock_check", n.clock_ratio},
                    {"link_bytes_to_node", n.link_bytes_to_node},
                    {"link_bytes_from_node", n.link_bytes_from_node},
                    {"link_frames_dropped", n.link_dropped_host + n.link_dropped_node},
                    {"link_sequence_gaps", n.link_gaps_host + n.link_gaps_node},
                    {"trace_records_dropped", n.trace_dropped},
                    {"stack_bytes_used", n.stack_used},
                    {"stack_bytes", n.stack_size}};
      link_clean = link_clean && n.link_dropped_host + n.link_dropped_node + n.link_gaps_host + n.link_gaps_node == 0;
      // The paint is gone to the stack's bottom: it overflowed into .bss (or
      // came within a few words of it), and what the node computed is suspect.
      if (n.stack_used + 32 > n.stack_size) {
        throw std::runtime_error(n.node + ": the stack reached " + std::to_string(n.stack_used) + " of its " +
                                 std::to_string(n.stack_size) + " bytes");
      }
      if (std::abs(n.clock_ratio - 1.0) > 1e-3) {
        throw std::runtime_error(n.node + ": the board's timer measured " + std::to_string(n.clock_ratio) +
                                 " times the calibration loop's instructions: QEMU not at -icount shift=0?");
      }
    }
    summary["target_nodes"] = tn;
    table = slot_table(nodes);
    {
      // Where the wall time went: the nodes are asked in turn (compass, gps_lrf,
      // master) after all three were sent their tick, so a node's wait is what was
      // left of its work once the ones before it had answered.
      double waited = 0;
      char wl[300];
      for (const auto& n : nodes.target_nodes()) waited += n.wait_s;
      std::snprintf(wl, sizeof wl, "  wall %.1f s in the loop: host %.1f s, waiting on compass %.1f s, gps_lrf %.1f s, master %.1f s\n",
                    loop_wall, loop_wall - waited, nodes.target_nodes().at(0).wait_s,
                    nodes.target_nodes().at(1).wait_s, nodes.target_nodes().at(2).wait_s);
      table += wl;
    }
    uint64_t scans = 0;
    for (const auto& c : result.counters) {
      if (c.first == "gps_lrf.scans_sent") scans = c.second;
    }
    const double per_scan = instructions_per_scan(nodes, scans);
    char line[200];
    std::snprintf(line, sizeof line,
                  "  gps_lrf  %.0f instructions per scan (lrf_uart + scan_tx over %llu scans; budget 150000)\n",
                  per_scan, static_cast<unsigned long long>(scans));
    table += line;
    summary["target_instructions_per_scan"] = per_scan;
    summary["slot_times_measured_on"] = "target (us of a 25 MHz Cortex-M3, 1 instruction per cycle)";
    std::ofstream f(std::filesystem::path(out_dir) / "summary.json");
    f << summary.dump(2) << '\n';
    if (!f) throw std::runtime_error("cannot write " + out_dir + "/summary.json");
    if (!link_clean) throw std::runtime_error("the PIL link lost frames (summary.json: target_nodes)");
  } catch (const std::exception& e) {
    if (printed) std::fprintf(stderr, "\n");
    std::cerr << "ugv pil: " << e.what() << '\n';
    return 1;
  }
  if (json) {
    std::cout << summary.dump(2) << '\n';
  } else {
    std::cout << ugv::hostsim::sim::human_summary(result) << table << "  written to " << out_dir << "/\n";
  }
  return result.success ? 0 : 1;
}

}  // namespace

UGV_COMMAND(pil, "pil", "the mission with every node's firmware on an emulated Cortex-M3 (processor in the loop)",
            kUsage, &run);
