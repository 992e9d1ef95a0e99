// ugv sim: one scenario in the closed-loop simulation (hostsim/sim): the three
// nodes, the CAN bus and the world, byte for byte as on the vehicle.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/campaign.hpp"
#include "hostsim/sim/outputs.hpp"
#include "hostsim/sim/simulation.hpp"
#include "tools/command.hpp"
#include "tools/scenario_path.hpp"

#include <nlohmann/json.hpp>

namespace {

constexpr const char* kUsage =
    "usage: ugv sim [SCENARIO] [--vehicle V] [--seed N] [--out DIR] [--json] [--time-limit S]\n"
    "               [--reproducible] [--drive-frames] [--quiet]\n"
    "       ugv sim --campaign random [--vehicle V] [--runs N] [--seed S] [--jobs J] [--out DIR] [--json]\n"
    "\n"
    "Runs SCENARIO (a file, or a name in the scenarios folder; default thesis-obstacle-1)\n"
    "in the lockstep simulation: the compass, gps_lrf and master nodes, the CAN bus at\n"
    "500 kbit/s with arbitration and real frame lengths, the tank and its sensors emitting\n"
    "NMEA and SCIP byte streams. Then prints a short summary and writes into DIR\n"
    "(default out/<scenario>/):\n"
    "  summary.json      success by the truth (the true vehicle inside every waypoint's\n"
    "                    circle, in order, no collision) and by the master's belief, the\n"
    "                    waypoints the master reached with times, per waypoint the true\n"
    "                    time and miss distance, collision, min clearance, path length,\n"
    "                    mission time, mapped obstacles and their errors, bus load, slot\n"
    "                    times per node, simulation speed\n"
    "  can.log           every frame on the bus (candump format: `(sec.usec) can0 ID#DATA`)\n"
    "  compass.ticklog, gps_lrf.ticklog, master.ticklog   binary tick logs (ugv log decode FILE)\n"
    "  trajectory.svg    obstacles, restricted areas of the final map, laser hits, vehicle\n"
    "                    and virtual-target paths, waypoints with their circles (north up)\n"
    "  heading.svg       commanded vs actual heading and speed over time\n"
    "\n"
    "  --vehicle V       the vehicle instead of the scenario's (a file, or a name in the\n"
    "                    vehicles folder): the tank as built and its master's parameters;\n"
    "                    the scenario's slip and drift stay (summary.json names it)\n"
    "  --seed N          the noise seed (default: the scenario's)\n"
    "  --out DIR         where the files go\n"
    "  --json            print summary.json on standard output instead of the summary\n"
    "  --time-limit S    stop after S simulated seconds (default: the scenario's)\n"
    "  --reproducible    slot times from the simulation's clock (all zero) instead of the\n"
    "                    host's: every file is then byte-identical between runs\n"
    "  --drive-frames    the bench's wiring: encoder counts and duties go over the bus as\n"
    "                    drive frames between the master and a plant node (as with\n"
    "                    ugv plant), so can.log holds all the master received and\n"
    "                    `ugv replay` can run the master from it\n"
    "  --quiet           no progress line\n"
    "\n"
    "Campaign: N random fields (3-8 cylinders of radius 0.1-0.3 m near the legs of a random\n"
    "3-5 waypoint mission, always with a passage of vehicle width + 0.2 m; run i uses seed\n"
    "S + i, default N 100, S 1, J 1 worker process). Prints and writes campaign.json (default\n"
    "DIR out/campaign-random/): success rate (by the truth, and as the master believed it),\n"
    "collisions, mean ratio of the path to the straight legs, and the seeds of the failed\n"
    "runs and of the closest passes; re-run one alone, with all its files, as\n"
    "`ugv sim random:SEED`.\n"
    "\n"
    "The same scenario and seed give the same run, frame for frame (apart from the measured\n"
    "slot times, which telemetry and the tick logs carry too). Scenario names are\n"
    "looked up in ./scenarios, then in the source tree's scenarios/ (UGV_SCENARIOS\n"
    "overrides both).\n"
    "Exit status: 0 the mission succeeded by the truth (the true vehicle inside every\n"
    "waypoint's circle, in order, no collision), 1 it did not, 2 bad arguments or scenario.\n";

using ugv::tools::scenarios_dir;

bool parse_count(const std::string& v, int& out) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < 1 || n > 1000000) return false;
  out = static_cast<int>(n);
  return true;
}

int run_campaign(const std::string& out_dir_arg, int runs, std::optional<uint64_t> seed, int jobs, bool json,
                 bool quiet, const std::string& vehicle) {
  namespace sim = ugv::hostsim::sim;
  ugv::hostsim::scenario::Scenario base;
  try {
    base = ugv::hostsim::scenario::load_scenario(
        ugv::hostsim::scenario::resolve_scenario("thesis-obstacle-1", scenarios_dir()));
    if (!vehicle.empty()) ugv::hostsim::scenario::use_vehicle(base, ugv::hostsim::scenario::find_vehicle(vehicle));
  } catch (const std::exception& e) {
    std::cerr << "ugv sim: " << e.what() << '\n';
    return 2;
  }
  sim::CampaignOptions o;
  o.runs = runs;
  o.seed = seed.value_or(1);
  o.jobs = jobs;
  const auto start = std::chrono::steady_clock::now();
  if (!quiet) {
    o.progress = [&](int done, int total) {
      std::fprintf(stderr, "\rugv sim: campaign %d/%d runs", done, total);
      std::fflush(stderr);
    };
  }
  sim::CampaignResult r;
  try {
    r = sim::run_campaign(base, o);
  } catch (const std::exception& e) {
    std::cerr << "\nugv sim: " << e.what() << '\n';
    return 1;
  }
  if (!quiet) std::fprintf(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json j;
  j["runs"] = runs;
  j["first_seed"] = o.seed;
  j["successes"] = r.successes;
  j["success_rate"] = runs == 0 ? 0.0 : static_cast<double>(r.successes) / runs;
  j["believed_successes"] = r.believed_successes;
  j["believed_success_rate"] = runs == 0 ? 0.0 : static_cast<double>(r.believed_successes) / runs;
  j["collisions"] = r.collisions;
  j["collisions_in_successful_runs"] = r.collisions_in_successful;
  j["mean_path_ratio"] = r.mean_path_ratio;
  j["failed_seeds"] = r.failed_seeds;
  j["closest_pass_seeds"] = r.closest_seeds;
  j["wall_s"] = wall;
  nlohmann::json list = nlohmann::json::array();
  for (const sim::CampaignRun& c : r.runs) {
    list.push_back({{"seed", c.seed}, {"success", c.success}, {"believed_success", c.believed_success},
                    {"outcome", c.outcome}, {"collision", c.collision},
                    {"waypoints_reached", c.waypoints_reached}, {"true_waypoints_reached", c.true_waypoints_reached},
                    {"worst_miss_m", c.worst_miss_m}, {"waypoint_count", c.waypoint_count},
                    {"obstacles", c.obstacles}, {"path_ratio", c.path_ratio},
                    {"min_clearance_m", std::isfinite(c.min_clearance_m) ? nlohmann::json(c.min_clearance_m)
                                                                          : nlohmann::json(nullptr)},
                    {"mission_time_s", c.mission_time_s}});
  }
  j["run_list"] = list;
  const std::string out_dir = out_dir_arg.empty() ? "out/campaign-random" : out_dir_arg;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  std::ofstream f(std::filesystem::path(out_dir) / "campaign.json");
  f << j.dump(2) << '\n';
  if (!f) {
    std::cerr << "ugv sim: cannot write " << out_dir << "/campaign.json\n";
    return 1;
  }
  if (json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("campaign random, %d runs from seed %llu: %d succeeded by the truth (%.1f %%; the master "
                "believed %d), %d collisions (%d in successful runs), mean path / straight legs %.3f; %.0f s\n",
                runs, static_cast<unsigned long long>(o.seed), r.successes, 100.0 * r.successes / runs,
                r.believed_successes, r.collisions, r.collisions_in_successful, r.mean_path_ratio, wall);
    std::printf("  failed seeds:");
    for (size_t i = 0; i < r.failed_seeds.size() && i < 20; ++i) std::printf(" %llu", static_cast<unsigned long long>(r.failed_seeds[i]));
    if (r.failed_seeds.size() > 20) std::printf(" … (%zu, all in campaign.json)", r.failed_seeds.size());
    std::printf("%s\n  closest passes:", r.failed_seeds.empty() ? " none" : "");
    for (uint64_t sd : r.closest_seeds) std::printf(" %llu", static_cast<unsigned long long>(sd));
    std::printf("\n  re-run one: ugv sim random:SEED; written to %s/campaign.json\n", out_dir.c_str());
  }
  return r.successes == runs ? 0 : 1;
}

int run(const std::vector<std::string>& args) {
  std::string name = "thesis-obstacle-1";
  std::string out_dir;
  bool json = false, quiet = false, named = false;
  std::string campaign, vehicle;
  int runs = 100, jobs = 1;
  ugv::hostsim::sim::SimOptions options;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--json") {
      json = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--drive-frames") {
      options.drive_frames = true;
    } else if (a == "--reproducible") {
      options.slot_clock = ugv::hostsim::sim::SimOptions::SlotClock::Virtual;
    } else if (a == "--seed" || a == "--out" || a == "--time-limit" || a == "--campaign" || a == "--runs" ||
               a == "--jobs" || a == "--vehicle") {
      if (i + 1 >= args.size()) return ugv::tools::usage_error("sim", a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--vehicle") {
        vehicle = v;
      } else if (a == "--campaign") {
        if (v != "random") return ugv::tools::usage_error("sim", "the only campaign is `random`, not " + v);
        campaign = v;
      } else if (a == "--runs") {
        if (!parse_count(v, runs)) return ugv::tools::usage_error("sim", "bad run count: " + v);
      } else if (a == "--jobs") {
        if (!parse_count(v, jobs) || jobs > 64) return ugv::tools::usage_error("sim", "bad job count: " + v);
      } else if (a == "--out") {
        out_dir = v;
      } else if (a == "--seed") {
        uint64_t seed = 0;
        if (!ugv::tools::parse_seed(v, seed)) return ugv::tools::usage_error("sim", "bad seed: " + v);
        options.seed = seed;
      } else {
        double limit = 0.0;
        if (!ugv::tools::parse_seconds(v, limit)) return ugv::tools::usage_error("sim", "bad time limit: " + v);
        options.time_limit_s = limit;
      }
    } else if (!a.empty() && a[0] == '-') {
      return ugv::tools::usage_error("sim", "unknown option " + a);
    } else if (named) {
      return ugv::tools::usage_error("sim", "one scenario at a time (got " + name + " and " + a + ")");
    } else {
      name = a;
      named = true;
    }
  }
  if (!campaign.empty()) {
    if (named) return ugv::tools::usage_error("sim", "a campaign makes its own scenarios (got " + name + ")");
    return run_campaign(out_dir, runs, options.seed, jobs, json, quiet, vehicle);
  }
  ugv::hostsim::scenario::Scenario scenario;
  try {
    if (name.rfind("random:", 0) == 0) {
      int seed = 0;
      if (!parse_count(name.substr(7), seed)) return ugv::tools::usage_error("sim", "bad random field: " + name);
      const auto base = ugv::hostsim::scenario::load_scenario(
          ugv::hostsim::scenario::resolve_scenario("thesis-obstacle-1", scenarios_dir()));
      scenario = ugv::hostsim::sim::random_scenario(base, static_cast<uint64_t>(seed));
    } else {
      scenario = ugv::hostsim::scenario::load_scenario(ugv::hostsim::scenario::resolve_scenario(name, scenarios_dir()));
    }
    if (!vehicle.empty()) ugv::hostsim::scenario::use_vehicle(scenario, ugv::hostsim::scenario::find_vehicle(vehicle));
  } catch (const std::exception& e) {
    std::cerr << "ugv sim: " << e.what() << '\n';
    return 2;
  }
  if (out_dir.empty()) {
    std::string dir_name = scenario.name;
    for (char& c : dir_name) c = c == ':' ? '-' : c;
    out_dir = "out/" + dir_name;
  }
  const auto wall_start = std::chrono::steady_clock::now();
  auto last_print = wall_start;
  bool printed = false;
  if (!quiet) {
    options.progress = [&](double t_s, double limit_s) {
      const auto now = std::chrono::steady_clock::now();
      if (now - wall_start < std::chrono::seconds(2) || now - last_print < std::chrono::milliseconds(500)) return;
      last_print = now;
      printed = true;
      std::fprintf(stderr, "\rugv sim: %s %.0f s simulated (limit %.0f s)", scenario.name.c_str(), t_s, limit_s);
      std::fflush(stderr);
    };
  }
  ugv::hostsim::sim::SimResult result;
  try {
    // can.log is written as the run goes, not kept in memory.
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw std::runtime_error("cannot create " + out_dir + ": " + ec.message());
    options.can_log_file = (std::filesystem::path(out_dir) / "can.log").string();
    options.keep_can_log = false;
    result = ugv::hostsim::sim::run(scenario, options);
    if (printed) std::fprintf(stderr, "\n");
    ugv::hostsim::sim::write_outputs(result, scenario, out_dir);
  } catch (const std::exception& e) {
    if (printed) std::fprintf(stderr, "\n");
    std::cerr << "ugv sim: " << e.what() << '\n';
    return 1;
  }
  if (json) {
    std::cout << ugv::hostsim::sim::summary_json(result).dump(2) << '\n';
  } else {
    std::cout << ugv::hostsim::sim::human_summary(result) << "  written to " << out_dir << "/\n";
  }
  return result.success ? 0 : 1;
}

}  // namespace

UGV_COMMAND(sim, "sim", "run a scenario in the closed-loop simulation (the README's first command)", kUsage, &run);
