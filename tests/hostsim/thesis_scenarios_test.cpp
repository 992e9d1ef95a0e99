// The thesis scenarios load, and their geometry is the thesis's: Table 7.1's
// waypoints with X north, Table 7.2's obstacles read as [Y, X], lying 0.54 m
// and 0.13 m from the mission's legs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>

#include "hostsim/scenario/scenario.hpp"
#include "hostsim/scenario/scenario_world.hpp"

namespace sc = ugv::hostsim::scenario;
namespace w = ugv::hostsim::world;

namespace {

sc::Scenario load(const char* name) {
  return sc::load_scenario(std::filesystem::path(UGV_SOURCE_DIR) / "scenarios" / (std::string(name) + ".json"));
}

// The legs of a mission: from the start through every waypoint.
std::vector<w::Segment> legs(const sc::Scenario& s) {
  std::vector<w::Segment> out;
  w::Vector2d from = s.start.position_m();
  for (const auto& wp : s.mission.waypoints) {
    const w::Vector2d to{wp.x_m, wp.y_m};
    out.push_back({from, to});
    from = to;
  }
  return out;
}

struct Nearest {
  size_t leg;
  double distance_m;
};
Nearest nearest_leg(const sc::Scenario& s, const w::Vector2d& p) {
  Nearest best{0, std::numeric_limits<double>::infinity()};
  const auto l = legs(s);
  for (size_t i = 0; i < l.size(); ++i) {
    const double d = w::point_segment_distance_m(p, l[i]);
    if (d < best.distance_m) best = {i, d};
  }
  return best;
}

}  // namespace

TEST(ScenarioThesis, EveryScenarioFileLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(UGV_SOURCE_DIR) / "scenarios")) {
    if (e.path().extension() != ".json") continue;
    EXPECT_NO_THROW((void)sc::load_scenario(e.path())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(ScenarioThesis, WaypointsAreTable71WithXNorth) {
  const sc::Scenario s = load("thesis-waypoints");
  const std::vector<std::pair<double, double>> table = {{2, 2}, {4, 8}, {2, 10}, {0, 5}, {2, 2}};
  ASSERT_EQ(s.mission.waypoints.size(), table.size());
  for (size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(s.mission.waypoints[i].x_m, table[i].first);
    EXPECT_EQ(s.mission.waypoints[i].y_m, table[i].second);
  }
  EXPECT_EQ(s.start.x_m, 0.0);
  EXPECT_EQ(s.start.y_m, 0.0);
  EXPECT_EQ(s.mission.proximity_m, 0.7);
  EXPECT_EQ(s.mission.vt_proximity_m, 0.4);
  EXPECT_TRUE(s.obstacles.cylinders.empty());
  EXPECT_EQ(s.gps.minute_decimals, 7);
}

TEST(ScenarioThesis, ObstaclesLieAt054And013MetresFromTheLegs) {
  const sc::Scenario one = load("thesis-obstacle-1");
  const sc::Scenario two = load("thesis-obstacle-2");
  ASSERT_EQ(one.obstacles.cylinders.size(), 1u);
  ASSERT_EQ(two.obstacles.cylinders.size(), 1u);
  const w::Circle& c1 = one.obstacles.cylinders[0];
  const w::Circle& c2 = two.obstacles.cylinders[0];
  EXPECT_EQ(c1.centre_m, w::Vector2d(2.74, 5.94));
  EXPECT_EQ(c2.centre_m, w::Vector2d(0.60, 6.15));
  EXPECT_EQ(c1.radius_m, 0.127);
  EXPECT_EQ(c2.radius_m, 0.127);

  const Nearest n1 = nearest_leg(one, c1.centre_m);
  const Nearest n2 = nearest_leg(two, c2.centre_m);
  EXPECT_NEAR(n1.distance_m, 0.54, 0.005);
  EXPECT_NEAR(n2.distance_m, 0.13, 0.005);
  EXPECT_EQ(n1.leg, 1u);  // (2, 2) -> (4, 8)
  EXPECT_EQ(n2.leg, 3u);  // (2, 10) -> (0, 5)
  EXPECT_LT(n1.leg, n2.leg);  // obstacle 1 is met first, as the thesis reports

  // Read the other way round ([X, Y] as printed) they would be nowhere near the mission.
  EXPECT_GT(nearest_leg(one, {5.94, 2.74}).distance_m, 3.0);
  EXPECT_GT(nearest_leg(two, {6.15, 0.60}).distance_m, 3.0);

  // Same mission as thesis-waypoints.
  const sc::Scenario base = load("thesis-waypoints");
  for (const sc::Scenario* s : {&one, &two}) {
    ASSERT_EQ(s->mission.waypoints.size(), base.mission.waypoints.size());
    for (size_t i = 0; i < base.mission.waypoints.size(); ++i) {
      EXPECT_EQ(s->mission.waypoints[i].x_m, base.mission.waypoints[i].x_m);
      EXPECT_EQ(s->mission.waypoints[i].y_m, base.mission.waypoints[i].y_m);
    }
  }
}

TEST(ScenarioThesis, PrefedScenarioGivesObstacleOneToThePtem) {
  const sc::Scenario s = load("thesis-prefed-1");
  EXPECT_EQ(s.ptem.source, sc::Ptem::Source::Prefed);
  EXPECT_EQ(s.vehicle.master[static_cast<size_t>(ugv::nodes::master::VehicleParam::mapper_restricted_level)], 0.01);
  ASSERT_EQ(s.ptem.prefed.size(), 1u);
  EXPECT_EQ(s.ptem.prefed[0].x_m, 2.74);
  EXPECT_EQ(s.ptem.prefed[0].y_m, 5.94);
  EXPECT_EQ(s.ptem.prefed[0].radius_m, 0.127);
  ASSERT_TRUE(s.ptem.prefed[0].sigma_m);
  EXPECT_EQ(*s.ptem.prefed[0].sigma_m, 0.1033);
  ASSERT_EQ(s.obstacles.cylinders.size(), 1u);  // the real cylinder is still there to be hit
  EXPECT_EQ(s.obstacles.cylinders[0].centre_m, w::Vector2d(2.74, 5.94));
}

// ---------------------------------------------------------------------------
// A drive through thesis-obstacle-1 with every sensor streaming: the same
// scenario and seed give the same bytes; another seed other bytes.

namespace {

struct Streams {
  std::string lrf, compass, gps;
  bool rtk_dropped = false;
};

Streams drive(uint64_t seed) {
  sc::Scenario s = load("thesis-obstacle-1");
  s.seed = seed;
  sc::ScenarioWorld sw(s);
  Streams out;
  std::vector<uint8_t> buf;
  const auto take = [&](ugv::hostsim::sensors::SerialDevice& d, std::string& into, int64_t t) {
    buf.clear();
    d.poll(t, buf);
    into.append(buf.begin(), buf.end());
  };
  sw.lrf.receive("SCIP2.0\nMD0044072500000\n", 0);
  for (int ms = 1; ms <= 12000; ++ms) {
    // Straight for 5 s, a right turn for 2 s, straight again.
    if (ms == 1) sw.world.set_duties({0.8, 0.0, 0.8, 0.0});
    if (ms == 5000) sw.world.set_duties({0.4, 0.0, 1.0, 0.0});
    if (ms == 7000) sw.world.set_duties({0.8, 0.0, 0.8, 0.0});
    sw.world.step();
    const int64_t t = sw.world.time_ns();
    take(sw.lrf, out.lrf, t);
    take(sw.compass, out.compass, t);
    take(sw.gps, out.gps, t);
    if (sw.gps.solution() != ugv::hostsim::sensors::GpsSolution::RtkFixed) out.rtk_dropped = true;
  }
  return out;
}

}  // namespace

TEST(ScenarioThesis, SameScenarioAndSeedGiveTheSameByteStreams) {
  const Streams a = drive(1), b = drive(1), c = drive(2);
  EXPECT_EQ(a.lrf, b.lrf);
  EXPECT_EQ(a.compass, b.compass);
  EXPECT_EQ(a.gps, b.gps);
  EXPECT_NE(a.lrf, c.lrf);
  EXPECT_NE(a.compass, c.compass);
  EXPECT_NE(a.gps, c.gps);
  // Every stream was alive: 12 s of compass at 20 Hz, GPS at 10 Hz, scans every other revolution.
  EXPECT_EQ(std::count(a.compass.begin(), a.compass.end(), '$'), 240);
  EXPECT_EQ(std::count(a.gps.begin(), a.gps.end(), '$'), 2 * 120);
  EXPECT_GE(a.lrf.size(), 55u * 2137u);
  EXPECT_TRUE(a.rtk_dropped);  // the 44°/s turn
}
