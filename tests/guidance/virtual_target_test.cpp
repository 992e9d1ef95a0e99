#include "machines/guidance/virtual_target.hpp"

#include "machines/guidance/waypoints.hpp"
#include "tests/guidance/gaussian_field.hpp"
#include "tests/portable/ugv_test.hpp"

using namespace ugv;
using msg::Pose;
using guidance::VirtualTarget;
using guidance::VtState;
using guidance::Waypoints;

namespace {


// The waypoint manager and the VT in nav-slot order, the vehicle put where the
// test wants it. Defaults: 0.3 m/s, so 0.03 m per 0.1 s release; leash 1.5 m.
struct Rig {
  rt::Out<msg::Pose> pose;
  Waypoints wp;
  VirtualTarget vt;
  Eigen::Vector2d vehicle{0.0, 0.0};
  uint32_t tick = 0;
  Rig() {
    wp.pose.bind(pose);
    vt.waypoints.bind(wp.status_out);
    vt.pose.bind(pose);
  }
  void step() {
    msg::Pose p{};
    p.x_m = vehicle.x();
    p.y_m = vehicle.y();
    p.valid = true;
    p.stamp_tick = tick;
    pose.write(tick, p);
    wp.release(rt::Release{tick, 100, 0});
    vt.release(rt::Release{tick, 100, 0});
    tick += 100;
  }
  void steps(int n) {
    for (int i = 0; i < n; ++i) step();
  }
};

}  // namespace

UGV_TEST(GuidanceVirtualTarget, StaysIdleWithoutAPose) {
  rt::Out<msg::Pose> pose;
  Waypoints wp;
  VirtualTarget vt;
  wp.pose.bind(pose);
  vt.waypoints.bind(wp.status_out);
  vt.pose.bind(pose);
  const Eigen::Vector2d one[1] = {{5, 0}};
  wp.load(one, 1);
  for (uint32_t t = 0; t < 1000; t += 100) {
    wp.release(rt::Release{t, 100, 0});
    vt.release(rt::Release{t, 100, 0});
  }
  UGV_EXPECT_TRUE(vt.state() == VtState::Idle);
  UGV_EXPECT_FALSE(vt.status().active);
}

UGV_TEST(GuidanceVirtualTarget, RunsTheLegAtItsSpeedAndWaitsForTheVehicle) {
  Rig r;
  const Eigen::Vector2d legs[2] = {{1.0, 0.0}, {1.0, 1.0}};
  UGV_ASSERT_TRUE(r.wp.load(legs, 2));
  r.step();  // release 0: the mission starts, the VT starts on the vehicle
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Moving);
  UGV_EXPECT_NEAR(r.vt.position().x(), 0.0, 0.0);
  r.steps(10);  // 10 releases × 0.03 m
  UGV_EXPECT_NEAR(r.vt.position().x(), 0.30, 1e-12);
  UGV_EXPECT_NEAR(r.vt.position().y(), 0.0, 1e-12);
  r.steps(23);  // 0.99 m
  UGV_EXPECT_NEAR(r.vt.position().x(), 0.99, 1e-12);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Moving);
  r.step();  // the last 0.01 m: on the waypoint
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Waiting);
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.0, 0.0);
  UGV_EXPECT_TRUE(r.vt.status().waiting);
  // The vehicle stays 1 m away (outside the 0.7 m circle): the VT waits.
  r.steps(200);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Waiting);
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.0, 0.0);
  UGV_EXPECT_NEAR(r.vt.position().y(), 0.0, 0.0);
  // 0.71 m away: still waiting.
  r.vehicle = Eigen::Vector2d(0.29, 0.0);
  r.steps(5);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Waiting);
  // Inside the circle: the waypoint moves on, the VT is released ...
  r.vehicle = Eigen::Vector2d(0.35, 0.0);
  r.step();
  UGV_EXPECT_EQ(r.wp.status().index, 1u);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Moving);
  UGV_EXPECT_NEAR(r.vt.position().y(), 0.0, 0.0);
  // ... and runs the next leg, east.
  r.step();
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.0, 1e-12);
  UGV_EXPECT_NEAR(r.vt.position().y(), 0.03, 1e-12);
}

UGV_TEST(GuidanceVirtualTarget, NeverRunsMoreThanTheLeashAhead) {
  Rig r;
  const Eigen::Vector2d far[1] = {{5.0, 0.0}};
  UGV_ASSERT_TRUE(r.wp.load(far, 1));
  r.steps(100);  // the vehicle does not move
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Leashed);
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.5, 1e-9);
  // Vehicle to 0.25 m: 1.25 m ≤ 1.5 − 0.2, slack; the VT runs on to 0.25 + 1.5.
  r.vehicle = Eigen::Vector2d(0.25, 0.0);
  r.step();
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Moving);
  r.step();
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.53, 1e-9);
  r.steps(20);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Leashed);
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.75, 1e-9);
  // 1.4 m behind is inside the leash but not by the hysteresis: held.
  r.vehicle = Eigen::Vector2d(0.35, 0.0);
  r.steps(5);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Leashed);
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.75, 1e-9);
  // A vehicle off to the side: the leash is a distance, not a progress along the leg.
  r.vehicle = Eigen::Vector2d(1.0, 1.0);  // 1.25 m from the VT
  r.steps(40);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Leashed);
  const double dx = r.vt.position().x() - 1.0;
  UGV_EXPECT_NEAR(dx * dx + 1.0, 1.5 * 1.5, 1e-9);  // on the leash circle, on the leg
  UGV_EXPECT_NEAR(r.vt.position().y(), 0.0, 1e-12);
}

UGV_TEST(GuidanceVirtualTarget, IsNotHeldByTheLeashWhereTheVehicleCannotSeeIt) {
  // An obstacle across the leg at x = 2: its restricted area spans 2 ± 0.5434 m
  // (ρ of σ = 0.15 at f_r = 0.01). The vehicle stands still at the origin. The VT
  // runs 0.03 m per release; at 1.47 m (release 49) it is inside the area, and
  // from there on behind it, so the leash (1.5 m) no longer holds it: it runs on
  // to the waypoint at 5 m (release 167) and waits there.
  Rig r;
  guidance::test::GaussianField field{guidance::test::kFr};
  field.add(Eigen::Vector2d(2.0, 0.0), guidance::test::kSigma);
  r.vt.field.bind(field);
  const Eigen::Vector2d far[1] = {{5.0, 0.0}};
  UGV_ASSERT_TRUE(r.wp.load(far, 1));
  r.steps(46);  // the first release starts it at the vehicle: 45 moves
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Moving);
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.35, 1e-9);
  r.steps(6);  // where the leash would hold it at 1.5 m, it is inside the area
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Moving);
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.53, 1e-9);
  r.steps(120);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Waiting);
  UGV_EXPECT_NEAR(r.vt.position().x(), 5.0, 1e-12);

  // The same leg seen from beside the area: the leash holds the target.
  Rig beside;
  beside.vt.field.bind(field);
  beside.vehicle = Eigen::Vector2d(2.0, 1.0);
  UGV_ASSERT_TRUE(beside.wp.load(far, 1));
  beside.steps(100);
  UGV_EXPECT_TRUE(beside.vt.state() == VtState::Leashed);
  UGV_EXPECT_NEAR((beside.vt.position() - beside.vehicle).norm(), 1.5, 1e-9);
}

UGV_TEST(GuidanceVirtualTarget, DoneOnTheLastWaypointAndRestartsOnANewList) {
  Rig r;
  const Eigen::Vector2d one[1] = {{1.0, 0.0}};
  UGV_ASSERT_TRUE(r.wp.load(one, 1));
  r.steps(40);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Waiting);
  r.vehicle = Eigen::Vector2d(0.5, 0.0);
  r.step();
  UGV_EXPECT_TRUE(r.wp.status().stop);
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Done);  // finished
  UGV_EXPECT_FALSE(r.vt.status().active);
  // A new mission: the VT starts again from the vehicle.
  const Eigen::Vector2d next[1] = {{0.5, 3.0}};
  UGV_ASSERT_TRUE(r.wp.load(next, 1));
  r.step();
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Moving);
  UGV_EXPECT_NEAR(r.vt.position().x(), 0.5, 0.0);
  UGV_EXPECT_NEAR(r.vt.position().y(), 0.0, 0.0);
  r.step();
  UGV_EXPECT_NEAR(r.vt.position().y(), 0.03, 1e-12);
}

UGV_TEST(GuidanceVirtualTarget, OvertakenWhenTheVehicleGetsThereFirst) {
  Rig r;
  const Eigen::Vector2d one[1] = {{1.0, 0.0}};
  UGV_ASSERT_TRUE(r.wp.load(one, 1));
  r.steps(6);  // VT at 0.15 m
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Moving);
  r.vehicle = Eigen::Vector2d(0.5, 0.0);  // inside the last circle before the VT arrives
  r.step();
  UGV_EXPECT_TRUE(r.vt.state() == VtState::Done);
  UGV_EXPECT_NEAR(r.vt.position().x(), 1.0, 0.0);  // parked on the last waypoint
}
