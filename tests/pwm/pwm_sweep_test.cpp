// Forward and back of one side are never both non-zero, for every input: a dense
// sweep of both wheel speeds (beyond ±ω_max, through zero, NaN and ±inf), fed in
// an order that reverses each side as often as possible.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "machines/pwm/pwm_out.hpp"

using namespace ugv;

namespace {

std::vector<double> sweep_values(double omega_max) {
  std::vector<double> v;
  for (int i = -2000; i <= 2000; ++i) v.push_back(i * (2.0 * omega_max / 2000.0));  // ±2 ω_max
  for (int i = -50; i <= 50; ++i) v.push_back(i * omega_max / 100.0 / 25.0);         // around the knee
  const double inf = std::numeric_limits<double>::infinity();
  const double tiny = std::numeric_limits<double>::denorm_min();
  for (double s : {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(), inf,
                   -inf, tiny, -tiny, 0.0, -0.0, std::numeric_limits<double>::max(),
                   -std::numeric_limits<double>::max(), omega_max, -omega_max}) {
    v.push_back(s);
  }
  return v;
}

}  // namespace

TEST(PwmSweep, ForwardAndBackOfOneSideAreNeverBothOn) {
  const double omega_max = controller::kDefaultOmegaMaxRadps;
  const std::vector<double> values = sweep_values(omega_max);
  msg::WheelCommand w{};
  w.enable = true;
  pwm::PwmOut out;
  rt::Out<msg::WheelCommand> wheels;
  out.wheels.bind(wheels);
  uint32_t tick = 0;
  size_t releases = 0;
  msg::PwmDuty previous{};
  // Every (left, right) pair, each left alternated with its mirror image.
  for (size_t i = 0; i < values.size(); ++i) {
    for (size_t j = 0; j < values.size(); j += 7) {
      for (int mirror = 0; mirror < 2; ++mirror) {
        w.left_radps = mirror ? -values[i] : values[i];
        w.right_radps = mirror ? values[j] : -values[j];
        wheels.write(tick, w);
        out.release(rt::Release{tick, 20, 0});
        tick += 20;
        ++releases;
        const msg::PwmDuty& d = out.duty();
        for (double x : d.duty) {
          ASSERT_TRUE(std::isfinite(x));
          ASSERT_GE(x, 0.0);
          ASSERT_LE(x, 1.0);
        }
        ASSERT_FALSE(d.duty[msg::kLeftForward] > 0.0 && d.duty[msg::kLeftBack] > 0.0)
            << "left " << w.left_radps;
        ASSERT_FALSE(d.duty[msg::kRightForward] > 0.0 && d.duty[msg::kRightBack] > 0.0)
            << "right " << w.right_radps;
        // Break before make: a channel comes on only after a release in which
        // the other channel of its side was off.
        ASSERT_FALSE(previous.duty[msg::kLeftBack] > 0.0 && d.duty[msg::kLeftForward] > 0.0);
        ASSERT_FALSE(previous.duty[msg::kLeftForward] > 0.0 && d.duty[msg::kLeftBack] > 0.0);
        ASSERT_FALSE(previous.duty[msg::kRightBack] > 0.0 && d.duty[msg::kRightForward] > 0.0);
        ASSERT_FALSE(previous.duty[msg::kRightForward] > 0.0 && d.duty[msg::kRightBack] > 0.0);
        if (!std::isfinite(w.left_radps)) {
          ASSERT_EQ(d.duty[msg::kLeftForward], 0.0);
          ASSERT_EQ(d.duty[msg::kLeftBack], 0.0);
        }
        if (!std::isfinite(w.right_radps)) {
          ASSERT_EQ(d.duty[msg::kRightForward], 0.0);
          ASSERT_EQ(d.duty[msg::kRightBack], 0.0);
        }
        if (std::fabs(w.left_radps) >= omega_max && std::isfinite(w.left_radps)) {
          ASSERT_LE(d.duty[msg::kLeftForward] + d.duty[msg::kLeftBack], 1.0);
        }
        previous = d;
      }
    }
  }
  EXPECT_GT(releases, 1000000u);
  EXPECT_GT(out.reversals(), 100000u);
}

TEST(PwmSweep, EachDirectionReachesItsChannelWhenHeld) {
  // Held for two releases (one of dead time at most), a finite non-zero speed
  // lands on exactly the channel of its sign with the table's duty.
  const double omega_max = controller::kDefaultOmegaMaxRadps;
  msg::WheelCommand w{};
  w.enable = true;
  pwm::PwmOut out;
  rt::Out<msg::WheelCommand> wheels;
  out.wheels.bind(wheels);
  uint32_t tick = 0;
  for (double v : sweep_values(omega_max)) {
    w.left_radps = v;
    w.right_radps = -v;
    for (int k = 0; k < 2; ++k) {
      wheels.write(tick, w);
      out.release(rt::Release{tick, 20, 0});
      tick += 20;
    }
    const msg::PwmDuty& d = out.duty();
    const double expect = std::isfinite(v) ? pwm::duty_from_omega(std::fabs(v), omega_max) : 0.0;
    const bool on = std::isfinite(v) && expect > 0.0;
    EXPECT_EQ(d.duty[msg::kLeftForward], on && v > 0 ? expect : 0.0) << v;
    EXPECT_EQ(d.duty[msg::kLeftBack], on && v < 0 ? expect : 0.0) << v;
    EXPECT_EQ(d.duty[msg::kRightBack], on && v > 0 ? expect : 0.0) << v;
    EXPECT_EQ(d.duty[msg::kRightForward], on && v < 0 ? expect : 0.0) << v;
  }
}
