// The world's state history (sensors sample the vehicle at their own instants)
// and its collision record.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "hostsim/world/world.hpp"
#include "tests/hostsim/hostsim_test_support.hpp"
#include "msg/units.hpp"

namespace w = ugv::hostsim::world;
namespace msg = ugv::msg;

namespace {
w::TankParams straight() {
  w::TankParams p;
  p.drift_deg_per_10m = 0.0;
  p.slip_left = p.slip_right = 0.0;
  p.motor_lag_s = 0.0;
  return p;
}
}  // namespace

TEST(HostsimWorld, StateBetweenTicksIsInterpolated) {
  w::World world(straight(), {}, {});
  world.set_duties({1, 0, 1, 0});
  for (int i = 0; i < 10; ++i) world.step();
  EXPECT_EQ(world.time_ns(), 10 * w::kNsPerMs);
  const w::VehicleState mid = world.state_at(5 * w::kNsPerMs + 250'000);
  EXPECT_NEAR(mid.pose.x_m, 0.5 * 0.00525, 1e-12);
  EXPECT_NEAR(mid.speed_mps, 0.5, 1e-12);
  EXPECT_NEAR(world.state_at(0).pose.x_m, 0.0, 1e-15);
  EXPECT_THROW(world.state_at(11 * w::kNsPerMs), std::out_of_range);
}

TEST(HostsimWorld, HeadingInterpolatesAcrossNorth) {
  w::TankParams p = straight();
  w::World world(p, {0, 0, 2 * std::numbers::pi - 0.0005}, {});
  world.set_duties({0, 1, 1, 0});  // spin clockwise ~1.8 rad/s: 1.8 mrad per tick
  world.step();
  const double h0 = world.state_at(0).pose.heading_rad, h1 = world.state_at(w::kNsPerMs).pose.heading_rad;
  EXPECT_GT(h0, 6.0);
  EXPECT_LT(h1, 0.01);
  const double half = world.state_at(w::kNsPerMs / 2).pose.heading_rad;
  EXPECT_NEAR(msg::wrap_pi(half - h0), 0.5 * msg::wrap_pi(h1 - h0), 1e-12);
}

TEST(HostsimWorld, HistoryKeepsItsWindowAndRejectsOlderTimes) {
  w::World world(straight(), {}, {}, w::kNsPerMs, 0.5);
  for (int i = 0; i < 2000; ++i) world.step();
  EXPECT_NO_THROW(world.state_at(world.time_ns() - 499 * w::kNsPerMs));
  EXPECT_THROW(world.state_at(world.time_ns() - 600 * w::kNsPerMs), std::out_of_range);
}

TEST(HostsimWorld, RecordsMinimumClearanceAndFirstCollision) {
  w::Obstacles o;
  o.cylinders = {{{1.0, 0.0}, 0.127}};
  w::World world(straight(), {}, o);
  EXPECT_NEAR(world.clearance_m(), 1.0 - 0.3 - 0.127, 1e-12);
  world.set_duties({1, 0, 1, 0});
  while (world.time_ns() < 3 * w::kNsPerS) world.step();
  EXPECT_TRUE(world.collided());
  ASSERT_TRUE(world.first_collision_ns());
  // Contact when the front (0.3 m ahead) reaches 1 − 0.127: x = 0.573 m at 0.5 m/s.
  EXPECT_NEAR(static_cast<double>(*world.first_collision_ns()) / w::kNsPerS, 0.573 / 0.5, 0.0011);
}

// The clearance of a tick that cannot be a new minimum is worked out only when
// asked for: it is the same figure, and the minimum is the minimum of them all.
TEST(HostsimWorld, ClearanceAskedForLateIsTheTicksClearance) {
  w::Obstacles o;
  o.cylinders = {{{2.0, 0.6}, 0.2}, {{-1.5, -1.0}, 0.3}, {{0.5, 2.5}, 0.127}};
  w::TankParams p;  // drift and slip: curved paths, the heading changing every tick
  w::World world(p, {0.0, 0.0, 0.3}, o);
  double min_seen = world.clearance_m();
  // Turns of either sense, straight runs and reversing, passing the cylinders.
  const w::PwmDuties phases[4] = {{1, 0, 0.6, 0}, {0.5, 0, 1, 0}, {0.9, 0, 0.9, 0}, {0, 0.8, 0, 0.6}};
  for (int i = 0; i < 20'000; ++i) {
    ugv::hostsim::test::drive_in_phases(world, i, phases);
    world.step();
    double c, s;
    world.tank().heading_trig(c, s);
    const double exact = o.clearance_m(world.tank().pose(), c, s, world.tank().footprint());
    min_seen = std::min(min_seen, exact);
    if (i % 7 == 0 || i % 1000 > 990) {
      ASSERT_EQ(world.clearance_m(), exact) << "tick " << i;
    }
    ASSERT_EQ(world.min_clearance_m(), min_seen) << "tick " << i;
  }
  EXPECT_LT(world.min_clearance_m(), 0.5);  // it came near
}
