// The truth's judgement of a mission's waypoints (hostsim/sim/truth.hpp), on
// scripted true paths: in order, miss distances while a waypoint is due, and a
// master whose belief runs ahead of the truth.
#include "hostsim/sim/truth.hpp"

#include <gtest/gtest.h>

#include <cmath>

using ugv::hostsim::sim::WaypointJudge;

namespace {

// Drives the judge along a straight line from (x0, y0) to (x1, y1) at 1 m/s in
// 1 ms steps, from t0_s; returns the time at the end.
double drive(WaypointJudge& j, double t0_s, double x0, double y0, double x1, double y1, int believed) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = static_cast<int>(std::ceil(len * 1000.0));
  for (int i = 1; i <= steps; ++i) {
    const double f = static_cast<double>(i) / steps;
    j.observe(t0_s + i * 1e-3, x0 + f * (x1 - x0), y0 + f * (y1 - y0), believed);
  }
  return t0_s + steps * 1e-3;
}

}  // namespace

TEST(WaypointJudge, ReachedWhenTheTrueVehicleIsInsideTheCircleInOrder) {
  // Out to (10, 0) and back to the start: the start's circle does not count on the way out.
  WaypointJudge j({{10.0, 0.0}, {0.0, 0.0}}, 0.5);
  double t = drive(j, 0.0, 0.0, 0.0, 10.0, 0.0, 0);
  ASSERT_TRUE(j.waypoints()[0].t_s.has_value());
  EXPECT_NEAR(*j.waypoints()[0].t_s, 9.5, 2e-3);  // entering the 0.5 m circle
  EXPECT_FALSE(j.waypoints()[1].t_s.has_value());
  EXPECT_EQ(j.reached(), 1);
  t = drive(j, t, 10.0, 0.0, 0.0, 0.0, 1);
  ASSERT_TRUE(j.waypoints()[1].t_s.has_value());
  EXPECT_NEAR(*j.waypoints()[1].t_s, 19.5, 2e-3);
  EXPECT_TRUE(j.all_reached());
  EXPECT_EQ(*j.waypoints()[0].miss_m, 0.0);
  EXPECT_EQ(*j.waypoints()[1].miss_m, 0.0);
  EXPECT_EQ(j.worst_miss_m(), 0.0);
}

TEST(WaypointJudge, APassBesideTheCircleIsAMissByTheClosestApproach) {
  // The master believes it reached (10, 0) while the true vehicle passes 2 m to the side.
  WaypointJudge j({{10.0, 0.0}, {20.0, 0.0}}, 0.7);
  double t = drive(j, 0.0, 0.0, 2.0, 10.0, 2.0, 0);
  t = drive(j, t, 10.0, 2.0, 20.0, 2.0, 1);
  EXPECT_FALSE(j.waypoints()[0].t_s.has_value());
  ASSERT_TRUE(j.waypoints()[0].miss_m.has_value());
  EXPECT_NEAR(*j.waypoints()[0].miss_m, 1.3, 1e-9);
  // The second is not reached either: the first never was, so it is out of order
  // even had the vehicle gone through it; its miss is taken while the master ran to it.
  EXPECT_FALSE(j.waypoints()[1].t_s.has_value());
  EXPECT_NEAR(*j.waypoints()[1].miss_m, 1.3, 1e-9);
  EXPECT_EQ(j.reached(), 0);
  EXPECT_FALSE(j.all_reached());
  EXPECT_NEAR(j.worst_miss_m(), 1.3, 1e-9);
}

TEST(WaypointJudge, AWaypointEnteredBeforeTheOneBeforeItIsNotReached) {
  WaypointJudge j({{10.0, 0.0}, {5.0, 0.0}}, 0.5);
  // Through (5, 0) on the way to (10, 0): the second circle, while the master already
  // ran to it (its belief ahead of the truth), but the first is not reached.
  drive(j, 0.0, 0.0, 0.0, 9.0, 0.0, 1);
  EXPECT_FALSE(j.waypoints()[1].t_s.has_value());
  EXPECT_EQ(*j.waypoints()[1].miss_m, 0.0);
  EXPECT_NEAR(*j.waypoints()[0].miss_m, 0.5, 1e-9);
  EXPECT_EQ(j.reached(), 0);
}

TEST(WaypointJudge, AWaypointNeverDueHasNoMissDistance) {
  WaypointJudge j({{10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}}, 0.7);
  drive(j, 0.0, 0.0, 0.0, 10.0, 0.0, 0);
  drive(j, 10.0, 10.0, 0.0, 10.0, 3.0, 1);  // the run ends on the way to the second
  EXPECT_TRUE(j.waypoints()[0].t_s.has_value());
  EXPECT_NEAR(*j.waypoints()[1].miss_m, 6.3, 1e-9);
  EXPECT_FALSE(j.waypoints()[2].miss_m.has_value());
  EXPECT_NEAR(j.worst_miss_m(), 6.3, 1e-9);
}

TEST(WaypointJudge, OverlappingCirclesAreReachedTogether) {
  WaypointJudge j({{5.0, 0.0}, {5.2, 0.0}}, 0.5);
  drive(j, 0.0, 0.0, 0.0, 4.6, 0.0, 0);
  EXPECT_EQ(j.reached(), 1);
  drive(j, 4.6, 4.6, 0.0, 4.8, 0.0, 1);
  EXPECT_TRUE(j.all_reached());
}
