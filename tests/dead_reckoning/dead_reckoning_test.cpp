// Dead reckoning by known geometry: straight drives, turns, a quarter circle,
// counter wrap, compass freshness, late samples. Expected values are worked out
// by hand from the kinematics of docs/design.md §4 (θ clockwise from north,
// θ̇ = (v_left − v_right)/b_eff), never taken from the code.
#include <cmath>

#include "machines/dead_reckoning/dead_reckoning.hpp"
#include "runtime/rate_transition.hpp"
#include "tests/portable/ugv_test.hpp"
#include "msg/units.hpp"

using namespace ugv;
using namespace ugv::dead_reckoning;

namespace {

constexpr double kDeg = msg::kPi / 180.0;

// 1000 counts per metre, b_eff = 0.5 m, released every 10 base ticks of 1 ms.
DeadReckoningParams params() { return DeadReckoningParams{}; }

struct Rig {
  explicit Rig(const DeadReckoningParams& p = params(), uint16_t start_count = 0)
      : dr(p), left(start_count), right(start_count) {}
  // One release with the counters moved by (dl, dr) counts.
  void drive(int dl, int dr_counts) {
    left = static_cast<uint16_t>(left + dl);
    right = static_cast<uint16_t>(right + dr_counts);
    release();
  }
  void release() {
    dr.set_encoders(msg::EncoderCounts{left, right});
    dr.release(rt::Release{tick, 10, rt::kNoSlot});
    tick += 10;
  }
  // A compass sample taken `age` ticks before the next release.
  void compass(double heading_rad, uint32_t age = 0) { dr.set_compass(msg::CompassSample{heading_rad, tick - age}); }
  DeadReckoning dr;
  uint16_t left, right;
  uint32_t tick = 5000;
};

// Drives straight for one second at 1 m/s (10 counts per side per release) with
// the compass holding `heading`.
void straight_second(Rig& r, double heading_rad) {
  r.compass(heading_rad);
  r.release();  // first counts: the reference, no motion
  for (int i = 0; i < 100; ++i) {
    r.compass(heading_rad);
    r.drive(10, 10);
  }
}

}  // namespace

UGV_TEST(DeadReckoning, WrapPi) {
  UGV_EXPECT_NEAR(msg::wrap_pi(msg::kPi), msg::kPi, 0.0);
  UGV_EXPECT_NEAR(msg::wrap_pi(-msg::kPi), msg::kPi, 0.0);
  UGV_EXPECT_NEAR(msg::wrap_pi(3 * msg::kPi), msg::kPi, 1e-15);
  UGV_EXPECT_NEAR(msg::wrap_pi(-1.5 * msg::kPi), 0.5 * msg::kPi, 1e-15);
  UGV_EXPECT_NEAR(msg::wrap_pi(7.0), 7.0 - 2 * msg::kPi, 1e-15);
  UGV_EXPECT_NEAR(msg::wrap_pi(-0.25), -0.25, 0.0);
}

UGV_TEST(DeadReckoning, StraightNorth) {
  Rig r;
  straight_second(r, 0.0);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 1.0, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().y_m, 0.0, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().speed_mps, 1.0, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 0.0, 0.0);
  UGV_EXPECT_EQ(r.dr.pose().stamp_tick, r.tick - 10);
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::CompassFresh);
  UGV_EXPECT_EQ(r.dr.pose().flags & (msg::kHeadingAbsolute | msg::kCompassFresh | msg::kEncodersValid),
                msg::kHeadingAbsolute | msg::kCompassFresh | msg::kEncodersValid);
  UGV_EXPECT_NEAR(r.dr.odometer_m(), 1.0, 1e-12);
}

UGV_TEST(DeadReckoning, StraightEast) {
  Rig r;
  straight_second(r, 0.5 * msg::kPi);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.0, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().y_m, 1.0, 1e-12);
}

UGV_TEST(DeadReckoning, StraightAt37Degrees) {
  Rig r;
  straight_second(r, 37.0 * kDeg);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.79863551, 1e-8);  // cos 37°
  UGV_EXPECT_NEAR(r.dr.pose().y_m, 0.60181502, 1e-8);  // sin 37°
  UGV_EXPECT_NEAR(r.dr.pose().speed_mps, 1.0, 1e-12);
}

UGV_TEST(DeadReckoning, BackwardsSouthWestWithoutCompassFromASetPose) {
  Rig r;
  r.dr.set_pose(5.0, -3.0, 45.0 * kDeg);  // facing north-east
  r.release();
  for (int i = 0; i < 100; ++i) r.drive(-10, -10);  // 1 m backwards
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 5.0 - 0.70710678, 1e-8);
  UGV_EXPECT_NEAR(r.dr.pose().y_m, -3.0 - 0.70710678, 1e-8);
  UGV_EXPECT_NEAR(r.dr.pose().speed_mps, -1.0, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 45.0 * kDeg, 1e-15);
  UGV_EXPECT_EQ(r.dr.pose().flags & msg::kHeadingAbsolute, 0);
}

// Left forward, right back: the vehicle turns right, clockwise seen from above,
// so the heading increases; the centre does not move.
UGV_TEST(DeadReckoning, TurnInPlaceLeftForwardIsClockwise) {
  Rig r;
  r.release();
  for (int i = 0; i < 5; ++i) r.drive(25, -25);  // 0.025 m each side: (0.025 + 0.025)/0.5 = 0.1 rad
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 0.5, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().yaw_rate_radps, 10.0, 1e-9);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.0, 0.0);
  UGV_EXPECT_NEAR(r.dr.pose().y_m, 0.0, 0.0);
  UGV_EXPECT_NEAR(r.dr.pose().speed_mps, 0.0, 0.0);
  for (int i = 0; i < 10; ++i) r.drive(-25, 25);  // and back the other way, past north
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, -0.5, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().yaw_rate_radps, -10.0, 1e-9);
}

// Left 12, right 8 counts per release: d = 0.010 m and the turn 0.004 m / b per
// release. With b = 1.6/π m, 200 releases turn exactly π/2 on a circle of
// radius R = d/(0.004/b) = 2.5·b to the right: from heading north at the origin
// to heading east at (R, R), the circle's centre being (0, R).
UGV_TEST(DeadReckoning, QuarterCircleToTheRight) {
  DeadReckoningParams p = params();
  p.track_width_m = 1.6 / msg::kPi;
  Rig r(p);
  r.release();
  for (int i = 0; i < 200; ++i) r.drive(12, 8);
  const double radius = 2.5 * p.track_width_m;
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 0.5 * msg::kPi, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, radius, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().y_m, radius, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().speed_mps, 1.0, 1e-12);
  // Three more quarters close the circle with a heading of a full turn: wrapped.
  for (int i = 0; i < 600; ++i) r.drive(12, 8);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.0, 1e-10);
  UGV_EXPECT_NEAR(r.dr.pose().y_m, 0.0, 1e-10);
  UGV_EXPECT_NEAR(msg::wrap_pi(r.dr.pose().heading_rad - 0.0), 0.0, 1e-10);
  UGV_EXPECT_TRUE(r.dr.pose().heading_rad > -msg::kPi && r.dr.pose().heading_rad <= msg::kPi);
}

UGV_TEST(DeadReckoning, CounterWrapForwardThrough65535) {
  Rig r(params(), 65000);
  r.release();
  for (int i = 0; i < 50; ++i) r.drive(20, 20);  // 65000 -> 464 through 65535 -> 0
  UGV_EXPECT_EQ(r.left, 464);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 1.0, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().speed_mps, 2.0, 1e-12);
  UGV_EXPECT_EQ(r.dr.encoder_faults(), 0u);
}

UGV_TEST(DeadReckoning, CounterWrapBackwardThroughZero) {
  Rig r(params(), 500);
  r.release();
  for (int i = 0; i < 50; ++i) r.drive(-20, -20);  // 500 -> 65036 through 0 -> 65535
  UGV_EXPECT_EQ(r.left, 65036);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, -1.0, 1e-12);
  // One count across the border, each way.
  Rig s(params(), 65535);
  s.release();
  s.drive(1, 1);
  UGV_EXPECT_NEAR(s.dr.pose().x_m, 0.001, 1e-15);
  s.drive(-1, -1);
  UGV_EXPECT_NEAR(s.dr.pose().x_m, 0.0, 1e-15);
}

UGV_TEST(DeadReckoning, CountersThatCountDownWhenDrivingForward) {
  DeadReckoningParams p = params();
  p.left_counts_per_m = -1000.0;  // a mirrored encoder
  Rig r(p);
  r.release();
  for (int i = 0; i < 10; ++i) r.drive(-10, 10);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.1, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 0.0, 0.0);
}

UGV_TEST(DeadReckoning, ImpossibleCounterStepIsAFaultNotAJump) {
  Rig r;
  r.release();
  r.drive(10, 10);
  r.drive(20000, 10);  // 20 m in 10 ms
  UGV_EXPECT_EQ(r.dr.encoder_faults(), 1u);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.01, 1e-12);
  r.drive(10, 10);  // counting goes on from the new reading
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.02, 1e-12);
}

// The compass decides the heading while fresh, whatever the encoders say.
UGV_TEST(DeadReckoning, FreshCompassOverridesTheEncoders) {
  Rig r;
  r.release();
  for (int i = 0; i < 3; ++i) r.drive(25, -25);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 0.3, 1e-12);
  r.compass(1.0);
  r.drive(0, 0);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 1.0, 1e-15);
  // Then stale: the encoders carry on from the compass value.
  for (int i = 0; i < 20; ++i) r.drive(0, 0);  // 200 ticks without a sample
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::CompassStale);
  r.drive(25, -25);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 1.1, 1e-12);
  UGV_EXPECT_EQ(r.dr.pose().flags & msg::kCompassFresh, 0);
  UGV_EXPECT_EQ(r.dr.pose().flags & msg::kHeadingAbsolute, msg::kHeadingAbsolute);
  // The compass reading wraps like the heading: −π is reported as +π.
  r.compass(-msg::kPi);
  r.drive(0, 0);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, msg::kPi, 0.0);
  r.compass(3.1);
  r.drive(0, 0);
  r.drive(25, -25);  // +0.1 rad: 3.2 − 2π
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 3.2 - 2 * msg::kPi, 1e-12);
}

// A compass sample taken 50 ticks (5 releases) ago, while turning at 0.1 rad per
// release: the heading now is the sample plus the 0.5 rad turned since; 55 ticks
// ago falls between two releases: 0.55 rad.
UGV_TEST(DeadReckoning, LateCompassSampleIsAlignedToItsTime) {
  Rig r;
  r.release();
  for (int i = 0; i < 10; ++i) r.drive(25, -25);
  r.compass(2.0, 50);  // measured at the release 5 before the next one
  r.drive(25, -25);
  // Turned since the sample: the releases 4, 3, 2, 1 before this one and this one.
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 2.0 + 0.5, 1e-12);
  r.compass(-1.0, 55);
  r.drive(25, -25);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, -1.0 + 0.55, 1e-12);
  UGV_EXPECT_EQ(r.dr.compass_used(), 2u);
  // Too late, from the future, not a number: refused, the encoders carry on.
  r.compass(0.0, 160);
  r.drive(25, -25);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, -0.35, 1e-12);
  r.dr.set_compass(msg::CompassSample{0.0, r.tick + 20});
  r.drive(0, 0);
  r.compass(NAN);
  r.drive(0, 0);
  UGV_EXPECT_EQ(r.dr.compass_rejected(), 3u);
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, -0.35, 1e-12);
}

UGV_TEST(DeadReckoning, CompassFreshStaleLostFound) {
  Rig r;
  r.release();
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::WaitingForCompass);
  r.compass(0.2);
  r.release();
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::CompassFresh);  // first_compass
  const uint32_t sampled = r.tick - 10;
  // 150 ticks old is still fresh, 160 is stale.
  while (r.tick < sampled + 150) r.release();
  r.release();  // at sampled + 150
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::CompassFresh);
  UGV_EXPECT_EQ(r.dr.pose().flags & msg::kCompassFresh, msg::kCompassFresh);
  r.release();  // at sampled + 160
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::CompassStale);  // compass_stale
  UGV_EXPECT_EQ(r.dr.pose().flags & msg::kCompassFresh, 0);
  r.compass(0.3);
  r.release();
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::CompassFresh);  // compass_back
  // A long silence: stale, then lost after 2000 ticks.
  const uint32_t last = r.tick - 10;
  while (r.tick <= last + 2000) r.release();
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::CompassStale);
  r.release();  // last + 2010
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::EncodersOnly);  // compass_lost
  r.compass(0.4);
  r.release();
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::CompassFresh);  // compass_found
  UGV_EXPECT_NEAR(r.dr.pose().heading_rad, 0.4, 1e-15);
}

UGV_TEST(DeadReckoning, NoCompassAtAllMeansEncodersOnly) {
  Rig r;
  const uint32_t start = r.tick;
  while (r.tick < start + 2000) r.drive(10, 10);
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::WaitingForCompass);
  r.drive(10, 10);  // start + 2000
  UGV_EXPECT_TRUE(r.dr.state() == DeadReckoningState::EncodersOnly);  // no_compass
  UGV_EXPECT_EQ(r.dr.pose().flags & msg::kHeadingAbsolute, 0);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 2.0, 1e-12);  // 200 releases of 1 cm after the reference one
}

UGV_TEST(DeadReckoning, PositionHistory) {
  Rig r;
  r.compass(0.0);
  r.release();
  for (int i = 0; i < 50; ++i) r.drive(10, 10);  // 1 m/s north
  const uint32_t now = r.tick - 10;
  double x = 0, y = 0;
  UGV_ASSERT_TRUE(r.dr.position_at(now, x, y));
  UGV_EXPECT_NEAR(x, 0.5, 1e-12);
  UGV_ASSERT_TRUE(r.dr.position_at(now - 25, x, y));
  UGV_EXPECT_NEAR(x, 0.475, 1e-12);
  UGV_ASSERT_TRUE(r.dr.position_at(now - 310, x, y));  // the oldest of 32 entries
  UGV_EXPECT_NEAR(x, 0.19, 1e-12);
  UGV_EXPECT_FALSE(r.dr.position_at(now - 311, x, y));
  UGV_EXPECT_FALSE(r.dr.position_at(now + 1, x, y));
  DeadReckoning fresh;
  UGV_EXPECT_FALSE(fresh.position_at(0, x, y));
}

UGV_TEST(DeadReckoning, SpeedOverTheWindow) {
  Rig r;
  r.release();
  for (int i = 0; i < 20; ++i) r.drive(10, 10);  // 1 m/s
  for (int i = 0; i < 5; ++i) r.drive(30, 30);   // 3 m/s for half the window
  UGV_EXPECT_NEAR(r.dr.pose().speed_mps, 2.0, 1e-12);
  Rig s;
  s.release();
  s.drive(7, 7);  // one release of history only: its own step
  UGV_EXPECT_NEAR(s.dr.pose().speed_mps, 0.7, 1e-12);
}

// Wired through ports as in a node: encoders written in the same slot before
// the machine, compass by the 1 kHz CAN slot, the pose read by a 10 Hz slot.
UGV_TEST(DeadReckoning, Ports) {
  rt::Out<msg::EncoderCounts> encoders;
  rt::Out<msg::CompassSample> compass;
  DeadReckoning dr;
  dr.encoders.bind(encoders);
  dr.compass.bind(compass);
  rt::In<msg::Pose> pose;  // what a 10 Hz reader sees (a slower reader: held)
  pose.bind(dr.pose_out);
  uint16_t counts = 0;
  for (uint32_t t = 0; t <= 1000; t += 10) {
    compass.write(t, msg::CompassSample{0.5 * msg::kPi, t});
    encoders.write(t, msg::EncoderCounts{counts, counts});
    dr.release(rt::Release{t, 10, 1});
    counts = static_cast<uint16_t>(counts + 10);
  }
  const rt::Sample<msg::Pose>& out = pose.read(1000);
  UGV_EXPECT_EQ(out.value.stamp_tick, 1000u);
  UGV_EXPECT_TRUE(out.value.valid);  // fresh counts in that release
  UGV_EXPECT_NEAR(out.value.y_m, 1.0, 1e-12);
  UGV_EXPECT_NEAR(out.value.x_m, 0.0, 1e-12);
  UGV_EXPECT_TRUE(dr.state() == DeadReckoningState::CompassFresh);
  // A held (not re-written) encoder value is not a new step.
  dr.release(rt::Release{1010, 10, 1});
  UGV_EXPECT_NEAR(dr.pose().y_m, 1.0, 1e-12);
}
