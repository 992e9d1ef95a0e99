// Random fields and campaigns: the generator keeps its promises (passages,
// reachable waypoint circles), a seed is one field, and forked workers give the
// same results as one process.
#include "hostsim/sim/campaign.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "hostsim/sim/outputs.hpp"
#include "hostsim/sim/simulation.hpp"

using namespace ugv::hostsim;

namespace {
scenario::Scenario base() {
  return scenario::load_scenario(std::filesystem::path(UGV_SOURCE_DIR) / "scenarios" / "thesis-obstacle-1.json");
}
}  // namespace

TEST(Campaign, RandomFieldsKeepAPassageAndReachableWaypoints) {
  const scenario::Scenario b = base();
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const scenario::Scenario s = sim::random_scenario(b, seed);
    ASSERT_GE(s.mission.waypoints.size(), 3u);
    ASSERT_LE(s.mission.waypoints.size(), 5u);
    const auto& cyl = s.obstacles.cylinders;
    EXPECT_GE(cyl.size(), 3u) << seed;
    EXPECT_LE(cyl.size(), 8u) << seed;
    for (size_t i = 0; i < cyl.size(); ++i) {
      EXPECT_GE(cyl[i].radius_m, 0.1);
      EXPECT_LE(cyl[i].radius_m, 0.3);
      for (size_t j = 0; j < i; ++j) {
        const double gap = (cyl[i].centre_m - cyl[j].centre_m).norm() - cyl[i].radius_m - cyl[j].radius_m;
        EXPECT_GE(gap, b.tank.width_m + 0.2) << "seed " << seed;
      }
      for (const auto& w : s.mission.waypoints) {
        EXPECT_GT(std::hypot(cyl[i].centre_m.x() - w.x_m, cyl[i].centre_m.y() - w.y_m),
                  cyl[i].radius_m + s.mission.proximity_m)
            << "seed " << seed;
      }
    }
  }
  // A seed is one field.
  const scenario::Scenario a = sim::random_scenario(b, 42), c = sim::random_scenario(b, 42);
  ASSERT_EQ(a.obstacles.cylinders.size(), c.obstacles.cylinders.size());
  EXPECT_EQ(a.obstacles.cylinders[0].centre_m, c.obstacles.cylinders[0].centre_m);
  EXPECT_EQ(a.mission.waypoints.back().x_m, c.mission.waypoints.back().x_m);
}

TEST(Campaign, WorkerProcessesGiveTheSameRunsAsOne) {
  const scenario::Scenario b = base();
  sim::CampaignOptions o;
  o.runs = 2;
  o.seed = 100;
  const sim::CampaignResult one = sim::run_campaign(b, o);
  o.jobs = 2;
  const sim::CampaignResult two = sim::run_campaign(b, o);
  ASSERT_EQ(one.runs.size(), 2u);
  ASSERT_EQ(two.runs.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(one.runs[i].seed, 100 + i);
    EXPECT_EQ(two.runs[i].seed, one.runs[i].seed);
    EXPECT_EQ(two.runs[i].success, one.runs[i].success);
    EXPECT_EQ(two.runs[i].waypoints_reached, one.runs[i].waypoints_reached);
    EXPECT_EQ(two.runs[i].believed_success, one.runs[i].believed_success);
    EXPECT_EQ(two.runs[i].true_waypoints_reached, one.runs[i].true_waypoints_reached);
    EXPECT_DOUBLE_EQ(two.runs[i].worst_miss_m, one.runs[i].worst_miss_m);
    EXPECT_EQ(two.runs[i].outcome, one.runs[i].outcome);
    EXPECT_DOUBLE_EQ(two.runs[i].path_ratio, one.runs[i].path_ratio);
  }
  EXPECT_EQ(one.collisions, 0);
  EXPECT_EQ(one.collisions_in_successful, 0);
}

TEST(Campaign, FieldsWhereTheFollowerCircledAreCompleted) {
  // random:16: after waypoint 1 the leg runs through one obstacle's restricted
  // area while a second area lies beside the vehicle, nearer than the first and
  // dominating ∇f there. Skirting along the iso-contour through the vehicle went
  // round the second area, back and forth with pursuit, until the follower
  // reported a trap (1 of 5 waypoints, time limit); the sweep goes round the
  // area that blocks the course.
  // random:12: four merged areas with the leg through a pocket among them; the
  // leash held the virtual target in the pocket and the vehicle circled the
  // cluster until the time limit (1 of 3 waypoints). A target the vehicle cannot
  // see is no longer held.
  for (const uint64_t seed : {16u, 12u}) {
    const scenario::Scenario s = sim::random_scenario(base(), seed);
    sim::SimOptions o;
    o.keep_can_log = false;
    o.keep_laser_hits = false;
    o.keep_contours = false;
    const sim::SimResult r = sim::run(s, o);
    std::printf("%s", sim::human_summary(r).c_str());
    EXPECT_TRUE(r.success) << s.name << ": " << r.outcome << ", follower " << r.final_guidance;
    EXPECT_FALSE(r.collision) << s.name;
    for (const auto& [name, value] : r.counters) {
      if (name == "follower.traps") {
        EXPECT_EQ(value, 0u) << s.name;
      }
    }
  }
}

TEST(Campaign, CountsTheTruthsSuccessesBesideTheMastersBelief) {
  // Every field with a GPS off by a few metres all run long: the master finds
  // its way to every waypoint it believes in, the true vehicle misses them.
  scenario::Scenario b = base();
  for (sensors::GpsErrorModel* m : {&b.gps.single, &b.gps.differential, &b.gps.rtk_float, &b.gps.fixed_static,
                                    &b.gps.fixed_moving}) {
    *m = {4.0, 1e6};
  }
  sim::CampaignOptions o;
  o.runs = 2;
  o.seed = 100;
  o.jobs = 2;  // the runs come back through the workers' pipes
  const sim::CampaignResult r = sim::run_campaign(b, o);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.successes, 0);
  EXPECT_EQ(r.believed_successes, 2);
  EXPECT_EQ(r.failed_seeds.size(), 2u);
  for (const sim::CampaignRun& c : r.runs) {
    EXPECT_FALSE(c.success) << c.seed;
    EXPECT_TRUE(c.believed_success) << c.seed;
    EXPECT_EQ(c.outcome, "waypoint missed") << c.seed;
    EXPECT_EQ(c.waypoints_reached, c.waypoint_count) << c.seed;
    EXPECT_LT(c.true_waypoints_reached, c.waypoint_count) << c.seed;
    EXPECT_GT(c.worst_miss_m, 1.0) << c.seed;
  }
}
