#include "msg/messages.hpp"
#include "msg/units.hpp"

#include <cmath>

#include "tests/portable/ugv_test.hpp"

using namespace ugv::msg;

UGV_TEST(MsgUnits, WrapPiKeepsTheHalfOpenRange) {
  UGV_EXPECT_EQ(wrap_pi(kPi), kPi);            // π stays: the range is (−π, π]
  UGV_EXPECT_EQ(wrap_pi(-kPi), kPi);           // −π is outside it
  UGV_EXPECT_EQ(wrap_pi(0.25), 0.25);
  UGV_EXPECT_NEAR(wrap_pi(kPi + 0.5), -kPi + 0.5, 1e-15);
  UGV_EXPECT_NEAR(wrap_pi(-kPi - 0.5), kPi - 0.5, 1e-15);
}

UGV_TEST(MsgUnits, WrapPiBeyondOneTurn) {
  UGV_EXPECT_NEAR(wrap_pi(3.5 * kPi), -0.5 * kPi, 1e-12);
  UGV_EXPECT_NEAR(wrap_pi(-7.25 * kPi), 0.75 * kPi, 1e-12);
  UGV_EXPECT_NEAR(wrap_pi(1000.0), std::remainder(1000.0, kTwoPi), 1e-12);
  UGV_EXPECT_TRUE(wrap_pi(3.0 * kPi) <= kPi);
  UGV_EXPECT_TRUE(wrap_pi(-3.0 * kPi) > -kPi);
}

UGV_TEST(MsgUnits, WrapPiPassesNaN) { UGV_EXPECT_TRUE(std::isnan(wrap_pi(std::nan("")))); }

UGV_TEST(MsgUnits, DegreesAndTicks) {
  UGV_EXPECT_NEAR(90.0 * kDegToRad, kPi / 2, 1e-15);
  UGV_EXPECT_NEAR(kPi * kRadToDeg, 180.0, 1e-12);
  UGV_EXPECT_EQ(kTickUs, 1000u);
}

UGV_TEST(MsgPose, PositionAndDefaults) {
  Pose p;
  UGV_EXPECT_FALSE(p.valid);
  p.x_m = 2.0;
  p.y_m = -3.0;
  UGV_EXPECT_EQ(p.position_m().x(), 2.0);
  UGV_EXPECT_EQ(p.position_m().y(), -3.0);
  // The world's poses are written {x, y, heading}: those come first.
  const Pose q{1.0, 2.0, 0.5};
  UGV_EXPECT_EQ(q.heading_rad, 0.5);
  UGV_EXPECT_EQ(q.stamp_tick, 0u);
}
