#include "machines/controller/tank_controller.hpp"

#include <cmath>
#include <limits>

#include "tests/portable/ugv_test.hpp"
#include "msg/units.hpp"

using namespace ugv;
using msg::SensorStamps;
using controller::TankController;
using controller::TankControllerState;
using msg::GuidanceCommand;
using msg::Pose;

namespace {
constexpr double kDeg = msg::kPi / 180.0;

// The controller with its three inputs; stamps are set by the test. Defaults:
// r = 0.04 m, b = 0.45 m, ω_max = 12.5 rad/s, k_θ = 2 /s (≤ 1.5 rad/s), k_v = 0.5.
struct Rig {
  rt::Out<GuidanceCommand> cmd;
  rt::Out<Pose> pose;
  rt::Out<msg::SensorStamps> sensors;
  TankController c;
  uint32_t tick = 0;
  GuidanceCommand command{};
  Pose vehicle{};
  msg::SensorStamps scan{};
  bool refresh_cmd = true, refresh_pose = true, refresh_scan = true;

  Rig() {
    c.command.bind(cmd);
    c.pose.bind(pose);
    c.sensors.bind(sensors);
    command.valid = true;
    vehicle.valid = true;
    scan.scan_seen = true;
  }
  // One control release at `tick`; the inputs whose refresh flag is set are
  // stamped now, the others keep their last stamp.
  void step() {
    if (refresh_cmd) command.stamp_tick = tick;
    if (refresh_pose) vehicle.stamp_tick = tick;
    if (refresh_scan) scan.scan_tick = tick;
    cmd.write(tick, command);
    pose.write(tick, vehicle);
    sensors.write(tick, scan);
    c.release(rt::Release{tick, 20, 0});
    tick += 20;
  }
  double left() const { return c.wheels().left_radps; }
  double right() const { return c.wheels().right_radps; }
  bool stopped() const { return left() == 0.0 && right() == 0.0 && !c.wheels().enable; }
};

}  // namespace

UGV_TEST(ControllerWrap, WrapsIntoMinusPiExclusivePiInclusive) {
  using msg::wrap_pi;
  UGV_EXPECT_NEAR(msg::wrap_pi(msg::kPi), msg::kPi, 1e-15);
  UGV_EXPECT_NEAR(msg::wrap_pi(-msg::kPi), msg::kPi, 1e-15);
  UGV_EXPECT_NEAR(msg::wrap_pi(3.0 * msg::kPi), msg::kPi, 1e-12);
  UGV_EXPECT_NEAR(msg::wrap_pi(-1.5 * msg::kPi), 0.5 * msg::kPi, 1e-12);
  UGV_EXPECT_NEAR(msg::wrap_pi(2.0 * msg::kPi + 0.1), 0.1, 1e-12);
  UGV_EXPECT_NEAR(msg::wrap_pi(-358.0 * kDeg), 2.0 * kDeg, 1e-12);
  for (int i = -4000; i <= 4000; ++i) {
    const double a = msg::wrap_pi(i * 0.01);
    UGV_EXPECT_TRUE(a > -msg::kPi && a <= msg::kPi);
    UGV_EXPECT_NEAR(std::cos(a), std::cos(i * 0.01), 1e-12);
    UGV_EXPECT_NEAR(std::sin(a), std::sin(i * 0.01), 1e-12);
  }
}

UGV_TEST(ControllerTank, AHeadingToTheRightMakesTheLeftTrackFaster) {
  // e = +0.3 rad: turn 0.6 rad/s, v_left − v_right = b·θ̇ = 0.27 m/s; speed
  // 0.2·cos 0.3 = 0.19107 m/s (measured equal: no correction).
  TankController c;
  double l = 0, r = 0;
  const double v = 0.2 * std::cos(0.3);
  c.compute(0.3, 0.2, 0.0, v, l, r);
  UGV_EXPECT_NEAR(l, (v + 0.135) / 0.04, 1e-9);
  UGV_EXPECT_NEAR(r, (v - 0.135) / 0.04, 1e-9);
  UGV_EXPECT_TRUE(l > r);
  // θ̇ = r(ω_l − ω_r)/b with the sign of docs/design.md §4: clockwise, towards the command.
  UGV_EXPECT_NEAR(0.04 * (l - r) / 0.45, 0.6, 1e-9);
  c.compute(-0.3, 0.2, 0.0, v, l, r);
  UGV_EXPECT_NEAR(l, (v - 0.135) / 0.04, 1e-9);
  UGV_EXPECT_NEAR(r, (v + 0.135) / 0.04, 1e-9);
  // Same from a heading of 100°: only the difference matters.
  c.compute(100.0 * kDeg + 0.3, 0.2, 100.0 * kDeg, v, l, r);
  UGV_EXPECT_NEAR(l, (v + 0.135) / 0.04, 1e-9);
}

UGV_TEST(ControllerTank, FromPlus179ToMinus179TurnsTheShortWay) {
  TankController c;
  double l = 0, r = 0;
  // −179° is 2° clockwise of +179°: a right turn of 2°, k_θ·e = 0.0698 rad/s.
  c.compute(-179.0 * kDeg, 0.0, 179.0 * kDeg, 0.0, l, r);
  UGV_EXPECT_TRUE(l > r);
  UGV_EXPECT_NEAR(0.04 * (l - r) / 0.45, 2.0 * 2.0 * kDeg, 1e-9);
  c.compute(179.0 * kDeg, 0.0, -179.0 * kDeg, 0.0, l, r);
  UGV_EXPECT_TRUE(r > l);
  UGV_EXPECT_NEAR(0.04 * (r - l) / 0.45, 2.0 * 2.0 * kDeg, 1e-9);
  // Exactly opposite (e = π, the wrap's closed end): full turn rate, clockwise.
  c.compute(msg::kPi, 0.0, 0.0, 0.0, l, r);
  UGV_EXPECT_NEAR(0.04 * (l - r) / 0.45, 1.5, 1e-9);
}

UGV_TEST(ControllerTank, SaturationGivesUpSpeedAndKeepsTheTurn) {
  double l = 20.0, r = 10.0;  // common 15, turn ±5: room 7.5
  controller::saturate_preserving_turn(l, r, 12.5);
  UGV_EXPECT_NEAR(l, 12.5, 1e-12);
  UGV_EXPECT_NEAR(r, 2.5, 1e-12);
  l = -20.0, r = -10.0;
  controller::saturate_preserving_turn(l, r, 12.5);
  UGV_EXPECT_NEAR(l, -12.5, 1e-12);
  UGV_EXPECT_NEAR(r, -2.5, 1e-12);
  l = 5.0, r = 3.0;  // within limits: untouched
  controller::saturate_preserving_turn(l, r, 12.5);
  UGV_EXPECT_NEAR(l, 5.0, 0.0);
  UGV_EXPECT_NEAR(r, 3.0, 0.0);
  l = 20.0, r = -14.0;  // the turn alone (±17) is more than a track can do
  controller::saturate_preserving_turn(l, r, 12.5);
  UGV_EXPECT_NEAR(l, 12.5, 0.0);
  UGV_EXPECT_NEAR(r, -12.5, 0.0);
  // Through the loops: e = 1 rad, 0.5 m/s commanded, standing still.
  //   turn 1.5 rad/s → ±0.3375 m/s → ±8.4375 rad/s; v_ref = 0.5 cos 1 = 0.27015,
  //   v = 1.5 · v_ref = 0.40523 m/s → 10.131 rad/s common, but only 12.5 − 8.4375
  //   = 4.0625 of room: left 12.5, right −4.375.
  TankController c;
  c.compute(1.0, 0.5, 0.0, 0.0, l, r);
  UGV_EXPECT_NEAR(l, 12.5, 1e-9);
  UGV_EXPECT_NEAR(r, 4.0625 - 8.4375, 1e-9);
  UGV_EXPECT_NEAR(l - r, 2.0 * 8.4375, 1e-9);
}

UGV_TEST(ControllerTank, SpeedLoopCorrectsTowardsTheCommand) {
  TankController c;
  double l = 0, r = 0;
  c.compute(0.0, 0.3, 0.0, 0.2, l, r);  // 0.3 + 0.5 · (0.3 − 0.2) = 0.35 m/s
  UGV_EXPECT_NEAR(l, 0.35 / 0.04, 1e-9);
  UGV_EXPECT_NEAR(r, 0.35 / 0.04, 1e-9);
  c.compute(0.0, 0.3, 0.0, 0.3, l, r);  // on the set point: the feed-forward alone
  UGV_EXPECT_NEAR(l, 0.3 / 0.04, 1e-9);
  c.compute(msg::kPi / 2.0, 0.3, 0.0, 0.0, l, r);  // 90° off: turn on the spot first
  UGV_EXPECT_NEAR(l + r, 0.0, 1e-9);
}

UGV_TEST(ControllerSafety, StalePoseStopsWithinOneControlPeriod) {
  Rig r;
  r.command.heading_rad = 0.2;
  r.command.speed_mps = 0.3;
  r.step();  // tick 0
  UGV_EXPECT_TRUE(r.c.state() == TankControllerState::Driving);  // start
  UGV_EXPECT_TRUE(r.c.wheels().enable);
  UGV_EXPECT_TRUE(r.left() > r.right() && r.right() > 0.0);
  r.refresh_pose = false;  // the last pose is stamped 0; limit 0.1 s
  while (r.tick <= 100) r.step();  // 20 … 100: age ≤ 100 ticks, still driving
  UGV_EXPECT_TRUE(r.c.wheels().enable);
  UGV_EXPECT_TRUE(r.left() > 0.0);
  r.step();  // tick 120, the first release past the limit (exceeded at tick 101)
  UGV_EXPECT_TRUE(r.stopped());
  UGV_EXPECT_TRUE(r.c.state() == TankControllerState::Safe);
  UGV_EXPECT_EQ(r.c.causes(), TankController::kPoseStale);
  r.refresh_pose = true;
  r.step();
  UGV_EXPECT_TRUE(r.c.state() == TankControllerState::Driving);  // recover
  UGV_EXPECT_TRUE(r.left() > 0.0);
  UGV_EXPECT_EQ(r.c.safe_entries(), 1u);
}

UGV_TEST(ControllerSafety, StaleLaserDataStopsWithinOneControlPeriod) {
  Rig r;
  r.command.speed_mps = 0.3;
  r.step();
  r.refresh_scan = false;  // limit 0.5 s
  while (r.tick <= 500) r.step();
  UGV_EXPECT_TRUE(r.c.wheels().enable);
  r.step();  // tick 520
  UGV_EXPECT_TRUE(r.stopped());
  UGV_EXPECT_EQ(r.c.causes(), TankController::kScanStale);
  // Never seen at all is stale too.
  Rig n;
  n.scan.scan_seen = false;
  n.command.speed_mps = 0.3;
  n.step();
  UGV_EXPECT_TRUE(n.c.state() == TankControllerState::Idle);
  UGV_EXPECT_TRUE(n.stopped());
}

UGV_TEST(ControllerSafety, StaleOrBrokenCommandStops) {
  Rig r;
  r.command.speed_mps = 0.3;
  r.step();
  r.refresh_cmd = false;  // a nav slot that stopped publishing; limit 0.35 s
  while (r.tick <= 340) r.step();
  UGV_EXPECT_TRUE(r.c.wheels().enable);
  r.step();  // tick 360
  UGV_EXPECT_TRUE(r.stopped());
  UGV_EXPECT_EQ(r.c.causes(), TankController::kCommandStale);
  r.refresh_cmd = true;
  r.step();
  UGV_EXPECT_TRUE(r.c.wheels().enable);
  r.command.speed_mps = std::numeric_limits<double>::quiet_NaN();
  r.step();
  UGV_EXPECT_TRUE(r.stopped());
  r.command.speed_mps = 0.3;
  r.vehicle.heading_rad = std::numeric_limits<double>::infinity();
  r.step();
  UGV_EXPECT_TRUE(r.stopped());
  UGV_EXPECT_EQ(r.c.causes(), TankController::kPoseStale);
}

UGV_TEST(ControllerSafety, StopFlagStopsInTheReleaseThatSeesIt) {
  Rig r;
  r.command.speed_mps = 0.3;
  r.command.heading_rad = 0.5;
  r.step();
  UGV_EXPECT_TRUE(r.left() > 0.0);
  r.command.stop = true;  // speed and heading still asking for motion
  r.step();
  UGV_EXPECT_TRUE(r.stopped());
  UGV_EXPECT_TRUE(r.c.state() == TankControllerState::Stopped);
  for (int i = 0; i < 10; ++i) r.step();
  UGV_EXPECT_TRUE(r.stopped());
  r.command.stop = false;  // a new mission
  r.step();
  UGV_EXPECT_TRUE(r.c.state() == TankControllerState::Driving);  // resume
  UGV_EXPECT_TRUE(r.left() > 0.0);
}

UGV_TEST(ControllerSafety, StaleThenFreshWithStopGoesToStopped) {
  Rig r;
  r.command.speed_mps = 0.3;
  r.step();
  r.refresh_pose = false;
  for (int i = 0; i < 10; ++i) r.step();
  UGV_EXPECT_TRUE(r.c.state() == TankControllerState::Safe);
  r.refresh_pose = true;
  r.command.stop = true;
  r.step();
  UGV_EXPECT_TRUE(r.c.state() == TankControllerState::Stopped);  // stop_when_fresh
  UGV_EXPECT_TRUE(r.stopped());
}
