// The closed loop: the thesis missions in simulation with every node, the bus and
// the sensors' byte streams; reproducibility; the files `ugv sim` writes.
#include "hostsim/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hostsim/bus/candump.hpp"
#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/outputs.hpp"

using namespace ugv::hostsim;

namespace {

scenario::Scenario load(const std::string& name) {
  return scenario::load_scenario(std::filesystem::path(UGV_SOURCE_DIR) / "scenarios" / (name + ".json"));
}

// A GPS whose every solution is off by the same offset all run long: σ per axis
// with a correlation time of 10⁶ s, drawn once from the seed.
void steady_gps_bias(scenario::Scenario& s, double sigma_m) {
  for (sensors::GpsErrorModel* m : {&s.gps.single, &s.gps.differential, &s.gps.rtk_float, &s.gps.fixed_static,
                                    &s.gps.fixed_moving}) {
    *m = {sigma_m, 1e6};
  }
}

void expect_truly_reached(const sim::SimResult& r, const std::string& name) {
  ASSERT_EQ(static_cast<int>(r.true_waypoints.size()), r.waypoint_count) << name;
  for (const sim::TrueWaypoint& w : r.true_waypoints) {
    EXPECT_TRUE(w.t_s.has_value()) << name << ": waypoint " << w.index + 1;
    ASSERT_TRUE(w.miss_m.has_value()) << name << ": waypoint " << w.index + 1;
    EXPECT_EQ(*w.miss_m, 0.0) << name << ": waypoint " << w.index + 1;
  }
  EXPECT_TRUE(r.believed_success) << name;
}

}  // namespace

TEST(Simulation, ThesisObstacleOneIsMappedAndAvoided) {
  const scenario::Scenario s = load("thesis-obstacle-1");
  const sim::SimResult r = sim::run(s);
  std::printf("%s", sim::human_summary(r).c_str());
  EXPECT_TRUE(r.success) << r.outcome << "\n" << r.master_status << r.gps_lrf_status << r.compass_status;
  EXPECT_FALSE(r.collision);
  EXPECT_EQ(static_cast<int>(r.waypoints_reached.size()), r.waypoint_count);
  expect_truly_reached(r, "thesis-obstacle-1");
  ASSERT_EQ(r.obstacles.size(), 1u);
  EXPECT_TRUE(r.obstacles[0].mapped);
  // The map's own error, seen from the vehicle; against the truth in NF the
  // navigation error (RTK wander, compass bias) adds to it.
  EXPECT_LT(r.obstacles[0].relative_error_mean_m, 0.05);
  EXPECT_GT(r.obstacles[0].relative_samples, 100);
  EXPECT_LT(r.obstacles[0].centre_error_m, 0.15);
  EXPECT_LT(std::abs(r.obstacles[0].radius_error_m), 0.03);
  EXPECT_GT(r.min_clearance_m, 0.1);
  EXPECT_LT(r.bus_load_peak, 0.5);
  for (const auto& [name, value] : r.counters) {
    if (name == "master.scans_dropped" || name == "uart.bytes_lost" || name == "master.can_rx_overflows" ||
        name == "gps_lrf.nmea_rejected" || name == "gps_lrf.scip_errors") {
      EXPECT_EQ(value, 0u) << name;
    }
  }
}

TEST(Simulation, TheOtherThesisMissionsSucceed) {
  for (const char* name : {"thesis-waypoints", "thesis-obstacle-2", "thesis-prefed-1"}) {
    const sim::SimResult r = sim::run(load(name));
    std::printf("%s", sim::human_summary(r).c_str());
    EXPECT_TRUE(r.success) << name << ": " << r.outcome;
    expect_truly_reached(r, name);
  }
}

TEST(Simulation, AMasterFooledByAGpsBiasReachesItsWaypointsButNotTheTruths) {
  scenario::Scenario s = load("thesis-waypoints");
  steady_gps_bias(s, 4.0);
  const sim::SimResult r = sim::run(s);
  std::printf("%s", sim::human_summary(r).c_str());
  // The master follows its fixes to every waypoint and stops: it believes the mission done.
  EXPECT_TRUE(r.believed_success);
  EXPECT_EQ(static_cast<int>(r.waypoints_reached.size()), r.waypoint_count);
  EXPECT_FALSE(r.collision);
  // The true vehicle was metres from them: the truth says the mission failed.
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.outcome, "waypoint missed");
  ASSERT_EQ(static_cast<int>(r.true_waypoints.size()), r.waypoint_count);
  const sim::TrueWaypoint& first = r.true_waypoints[0];
  EXPECT_FALSE(first.t_s.has_value());
  ASSERT_TRUE(first.miss_m.has_value());
  // Metres off; and no farther than the bias: when the master was inside the
  // circle, the vehicle was one bias from there.
  EXPECT_GT(*first.miss_m, 1.0);
  EXPECT_LT(*first.miss_m, r.pose_error_max_m);
  const nlohmann::json j = sim::summary_json(r);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_TRUE(j["believed_success"].get<bool>());
  EXPECT_EQ(j["waypoints_reached"].size(), j["true_waypoints"].size());
  EXPECT_TRUE(j["true_waypoints"][0]["t_s"].is_null());
  EXPECT_GT(j["true_waypoints"][0]["miss_m"].get<double>(), 1.0);
  EXPECT_EQ(j["true_waypoints_reached"].get<int>(), 0);
  EXPECT_GT(j["worst_miss_m"].get<double>(), 1.0);
}

TEST(Simulation, TheSameSeedGivesTheSameRunAnotherSeedAnother) {
  const scenario::Scenario s = load("thesis-waypoints");
  sim::SimOptions o;
  o.time_limit_s = 20.0;
  o.slot_clock = sim::SimOptions::SlotClock::Virtual;
  const std::string a = sim::behaviour_digest(sim::run(s, o));
  const std::string b = sim::behaviour_digest(sim::run(s, o));
  EXPECT_EQ(a, b);
  o.seed = s.seed + 1;
  const std::string c = sim::behaviour_digest(sim::run(s, o));
  EXPECT_NE(a, c);
}

TEST(Simulation, WritesTheSummaryTheCanLogTheTickLogsAndThePlots) {
  const scenario::Scenario s = load("thesis-waypoints");
  sim::SimOptions o;
  o.time_limit_s = 10.0;
  const sim::SimResult r = sim::run(s, o);
  const auto dir = std::filesystem::temp_directory_path() / ("ugv_sim_test_" + std::to_string(::getpid()));
  sim::write_outputs(r, s, dir);
  for (const char* f : {"summary.json", "can.log", "master.ticklog", "gps_lrf.ticklog", "compass.ticklog",
                        "trajectory.svg", "heading.svg"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / f)) << f;
  }
  std::ifstream js(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  for (const char* key : {"success", "believed_success", "waypoints_reached", "true_waypoints",
                          "true_waypoints_reached", "worst_miss_m", "proximity_m", "collision", "min_clearance_m",
                          "path_length_m", "mission_time_s", "obstacles", "bus_load", "slots", "sim_speed"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_FALSE(j["success"].get<bool>());  // 10 s is not the whole mission
  EXPECT_EQ(j["slots"]["master"].size(), 7u);
  const auto frames = bus::read_candump_file((dir / "can.log").string());
  EXPECT_EQ(frames.size(), r.bus_frames);
  EXPECT_GT(frames.size(), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(Simulation, AFieldOfHundredsOfMetresStillGetsItsContours) {
  scenario::Scenario s = load("thesis-obstacle-1");
  s.mission.waypoints = {{150.0, 0.0}, {150.0, 120.0}};
  sim::SimOptions o;
  o.time_limit_s = 1.0;
  const sim::SimResult r = sim::run(s, o);  // the contour grid is coarsened, not refused
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.restricted_contours.empty());  // nothing mapped in one second
}
