// Tank kinematics (docs/design.md §4 signs), the thesis's PWM lookup, the drift it
// measured, encoders and the motor lag.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hostsim/world/tank.hpp"
#include "msg/units.hpp"

namespace w = ugv::hostsim::world;
namespace msg = ugv::msg;

namespace {
constexpr double kDt = 0.001;
constexpr double kDeg = std::numbers::pi / 180.0;

w::TankParams ideal() {
  w::TankParams p;
  p.drift_deg_per_10m = 0.0;
  p.slip_left = p.slip_right = 0.0;
  return p;
}

w::PwmDuties forward(double left, double right) { return {right, 0.0, left, 0.0}; }

// Drives until the centre has covered distance_m (or the time runs out).
double drive_distance(w::Tank& t, double distance_m, double max_s = 200.0) {
  const w::Vector2d start = t.pose().position_m();
  double time = 0.0;
  while ((t.pose().position_m() - start).norm() < distance_m && time < max_s) {
    t.step(kDt);
    time += kDt;
  }
  return time;
}
}  // namespace

TEST(HostsimTank, PwmLookupMatchesThesisTablesAndStallsBelowThirtyPercent) {
  const double wmax = 12.5;
  // Table 6.1: 0 → 0, 0.3 → ω_max/100, 1 → ω_max; linear in between.
  EXPECT_DOUBLE_EQ(w::forward_channel_omega_radps(0.0, wmax), 0.0);
  EXPECT_DOUBLE_EQ(w::forward_channel_omega_radps(0.3, wmax), wmax / 100.0);
  EXPECT_DOUBLE_EQ(w::forward_channel_omega_radps(1.0, wmax), wmax);
  EXPECT_NEAR(w::forward_channel_omega_radps(0.65, wmax), 0.5 * (wmax / 100.0 + wmax), 1e-12);
  // Below 0.3 the vehicle does not move (thesis §6.3.1).
  EXPECT_DOUBLE_EQ(w::forward_channel_omega_radps(0.29, wmax), 0.0);
  EXPECT_DOUBLE_EQ(w::forward_channel_omega_radps(0.1, wmax), 0.0);
  // Table 6.2 mirrors it with negative ω.
  EXPECT_DOUBLE_EQ(w::reverse_channel_omega_radps(1.0, wmax), -wmax);
  EXPECT_DOUBLE_EQ(w::reverse_channel_omega_radps(0.3, wmax), -wmax / 100.0);
  EXPECT_DOUBLE_EQ(w::reverse_channel_omega_radps(0.2, wmax), 0.0);
  // One side sums both channels.
  EXPECT_DOUBLE_EQ(w::side_omega_radps(1.0, 1.0, wmax), 0.0);
  EXPECT_DOUBLE_EQ(w::side_omega_radps(1.0, 0.3, wmax), wmax - wmax / 100.0);
  EXPECT_DOUBLE_EQ(w::side_omega_radps(0.0, 1.0, wmax), -wmax);
}

TEST(HostsimTank, DutiesOutsideTheirRangeAreRejectedByName) {
  w::Tank t(ideal());
  try {
    t.set_duties({0.5, 0.0, 1.2, 0.0});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("left_forward"), std::string::npos) << e.what();
  }
  EXPECT_THROW(t.set_duties({std::nan(""), 0, 0, 0}), std::invalid_argument);
}

TEST(HostsimTank, EqualDutiesGoStraightNorthAtTopSpeed) {
  w::Tank t(ideal());
  t.set_duties(forward(1.0, 1.0));
  for (int i = 0; i < 10000; ++i) t.step(kDt);  // 10 s
  EXPECT_NEAR(t.pose().heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(t.pose().y_m, 0.0, 1e-12);
  EXPECT_NEAR(t.speed_mps(), 0.5, 1e-9);
  // 10 s at 0.5 m/s less the lag's deficit τ · v.
  EXPECT_NEAR(t.pose().x_m, 0.5 * (10.0 - 0.1), 1e-6);
}

TEST(HostsimTank, LeftFasterTurnsClockwiseAndHeadingIncreases) {
  w::Tank t(ideal());
  t.set_duties(forward(1.0, 0.6));
  for (int i = 0; i < 500; ++i) t.step(kDt);
  EXPECT_GT(t.yaw_rate_radps(), 0.0);
  EXPECT_GT(t.pose().heading_rad, 0.0);
  EXPECT_LT(t.pose().heading_rad, std::numbers::pi);
  EXPECT_GT(t.pose().y_m, 0.0);  // veering east, to the right of north

  w::Tank u(ideal());
  u.set_duties(forward(0.6, 1.0));
  for (int i = 0; i < 500; ++i) u.step(kDt);
  EXPECT_LT(u.yaw_rate_radps(), 0.0);
  EXPECT_GT(u.pose().heading_rad, std::numbers::pi);  // wrapped: just below 2π
  EXPECT_LT(u.pose().y_m, 0.0);
}

TEST(HostsimTank, YawRateIsTrackSpeedDifferenceOverEffectiveTrack) {
  w::Tank t(ideal());
  t.set_duties({0.0, 1.0, 1.0, 0.0});  // left forward, right back: spin clockwise in place
  for (int i = 0; i < 3000; ++i) t.step(kDt);
  EXPECT_NEAR(t.yaw_rate_radps(), (0.5 - (-0.5)) / 0.55, 1e-9);
  EXPECT_NEAR(t.speed_mps(), 0.0, 1e-12);
  EXPECT_NEAR(t.pose().position_m().norm(), 0.0, 1e-9);
}

TEST(HostsimTank, CircleRadiusMatchesTheArcIntegration) {
  // Constant track speeds: the centre runs a circle of radius b (v_l + v_r) / (2 (v_l − v_r)).
  w::TankParams p = ideal();
  p.motor_lag_s = 0.0;
  w::Tank t(p);
  t.set_duties(forward(1.0, 0.65));
  const double wmax = t.omega_max_radps();
  const double vl = 0.04 * w::forward_channel_omega_radps(1.0, wmax);
  const double vr = 0.04 * w::forward_channel_omega_radps(0.65, wmax);
  const double radius = 0.55 * (vl + vr) / (2.0 * (vl - vr));
  const double period = 2.0 * std::numbers::pi * 0.55 / (vl - vr);
  const int steps = static_cast<int>(std::lround(period / 4 / kDt));
  for (int i = 0; i < steps; ++i) t.step(kDt);
  // A quarter turn clockwise from north about the centre (0, radius): at (radius, radius).
  EXPECT_NEAR(t.pose().x_m, radius, 1e-3);
  EXPECT_NEAR(t.pose().y_m, radius, 1e-3);
  EXPECT_NEAR(t.pose().heading_rad, std::numbers::pi / 2, 1e-3);
}

TEST(HostsimTank, DefaultDriftOverTenMetresLiesInTheThesisBand) {
  const w::TankParams p;  // defaults: 10° per 10 m, slip 2 % each side
  w::Tank t(p);
  t.set_duties(forward(0.8, 0.8));
  // 10 m travelled along the arc: 0.8 duty gives ~0.36 m/s, ~28 s.
  double path = 0.0;
  while (path < 10.0) {
    t.step(kDt);
    path += t.speed_mps() * kDt;
  }
  const double drift_deg = msg::wrap_pi(t.pose().heading_rad) / kDeg;
  EXPECT_GE(drift_deg, 8.0);
  EXPECT_LE(drift_deg, 12.0);
  EXPECT_NEAR(drift_deg, p.drift_deg_per_10m, 0.01);  // the derivation is exact per metre
  EXPECT_GT(t.gains().left, t.gains().right);
  EXPECT_NEAR(t.gains().left - 1.0, 10.0 * kDeg * 0.55 / 20.0, 1e-12);  // ε = k with equal slips
}

TEST(HostsimTank, DriftIncludesUnequalSlips) {
  w::TankParams p;
  p.slip_left = 0.05;
  p.slip_right = 0.01;
  p.drift_deg_per_10m = -9.0;
  w::Tank t(p);
  t.set_duties(forward(1.0, 1.0));
  double path = 0.0;
  while (path < 10.0) {
    t.step(kDt);
    path += t.speed_mps() * kDt;
  }
  EXPECT_NEAR(msg::wrap_pi(t.pose().heading_rad) / kDeg, -9.0, 0.01);
}

TEST(HostsimTank, EncodersCountSprocketTravelAndWrapAt16Bits) {
  w::TankParams p = ideal();
  p.slip_left = 0.1;  // slip hides ground travel from the encoder, not sprocket travel
  p.slip_right = 0.1;
  w::Tank t(p);
  t.set_duties(forward(1.0, 1.0));
  drive_distance(t, 0.9);  // 0.9 m of ground = 1.0 m of sprocket travel
  const double sprocket_m = t.pose().x_m / 0.9;
  EXPECT_NEAR(static_cast<double>(t.encoder_left_count()), sprocket_m * 8000.0, 1.0);
  EXPECT_NEAR(static_cast<double>(t.encoder_right_count()), sprocket_m * 8000.0, 1.0);

  // 65536 counts = 8.192 m of sprocket travel: the register wraps, the count does not.
  w::Tank u(ideal());
  u.set_duties(forward(1.0, 1.0));
  while (u.encoder_left_count() < 65536 + 100) u.step(kDt);
  EXPECT_EQ(u.encoder_left(), static_cast<uint16_t>(u.encoder_left_count() - 65536));
  EXPECT_LT(u.encoder_left(), 200);

  // Reverse counts down through zero: 0xFFFF after the first tick back.
  w::Tank v(ideal());
  v.set_duties({0.0, 1.0, 0.0, 1.0});
  while (v.encoder_right_count() >= 0) v.step(kDt);
  EXPECT_EQ(v.encoder_right(), 0xFFFF);
  EXPECT_EQ(v.encoder_right_count(), -1);
}

TEST(HostsimTank, QuadratureLinesFollowTheCount) {
  EXPECT_EQ(w::quadrature_ab(0), std::make_pair(false, false));
  EXPECT_EQ(w::quadrature_ab(1), std::make_pair(true, false));
  EXPECT_EQ(w::quadrature_ab(2), std::make_pair(true, true));
  EXPECT_EQ(w::quadrature_ab(3), std::make_pair(false, true));
  EXPECT_EQ(w::quadrature_ab(-1), std::make_pair(false, true));
  // One Gray step between neighbours.
  for (int64_t c = -5; c < 5; ++c) {
    const auto a = w::quadrature_ab(c), b = w::quadrature_ab(c + 1);
    EXPECT_EQ((a.first != b.first) + (a.second != b.second), 1);
  }
}

TEST(HostsimTank, MotorLagIsFirstOrderWithItsTimeConstant) {
  w::Tank t(ideal());
  t.set_duties(forward(1.0, 1.0));
  for (int i = 0; i < 100; ++i) t.step(kDt);  // one τ = 0.1 s
  EXPECT_NEAR(t.sprocket_left_radps() / t.omega_max_radps(), 1.0 - std::exp(-1.0), 1e-9);
  for (int i = 0; i < 200; ++i) t.step(kDt);
  EXPECT_NEAR(t.sprocket_left_radps() / t.omega_max_radps(), 1.0 - std::exp(-3.0), 1e-9);
}

TEST(HostsimTank, MotorCurrentFollowsDuty) {
  w::Tank t(ideal());
  t.set_duties({0.5, 0.0, 1.0, 0.0});
  EXPECT_DOUBLE_EQ(t.motor_current_a(), 3.0 * 1.5);
}
