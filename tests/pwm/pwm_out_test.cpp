#include "machines/pwm/pwm_out.hpp"

#include <cmath>
#include <limits>

#include "tests/portable/ugv_test.hpp"

using namespace ugv;
using pwm::PwmOut;
using pwm::PwmOutState;

namespace {

constexpr double kWmax = 12.5;  // the default ω_max; the knee is at 0.125 rad/s

struct Recorder final : pwm::PwmSink {
  void set_duty(const msg::PwmDuty& d) override {
    last = d;
    ++calls;
  }
  msg::PwmDuty last{};
  int calls = 0;
};

struct Rig {
  msg::WheelCommand w{};
  rt::Out<msg::WheelCommand> wheels;
  Recorder sink;
  PwmOut out;
  uint32_t tick = 0;
  Rig() {
    out.wheels.bind(wheels);
    out.set_sink(&sink);
    w.enable = true;
  }
  void step(double left, double right) {
    w.left_radps = left;
    w.right_radps = right;
    wheels.write(tick, w);
    out.release(rt::Release{tick, 20, 0});
    tick += 20;
  }
  double d(msg::PwmChannel c) const { return out.duty().duty[c]; }
};

}  // namespace

UGV_TEST(PwmLookup, ThePointsOfTables61And62) {
  // Table 6.1: duty 0 → 0, 0.3 → ω_max/100, 1 → ω_max.
  UGV_EXPECT_NEAR(pwm::table_omega_from_duty(0.0, kWmax), 0.0, 0.0);
  UGV_EXPECT_NEAR(pwm::table_omega_from_duty(0.3, kWmax), 0.125, 1e-12);
  UGV_EXPECT_NEAR(pwm::table_omega_from_duty(1.0, kWmax), 12.5, 1e-12);
  // Inverted: the same points, and linear in between.
  UGV_EXPECT_NEAR(pwm::duty_from_omega(0.0, kWmax), 0.0, 0.0);
  UGV_EXPECT_NEAR(pwm::duty_from_omega(0.125, kWmax), 0.3, 1e-12);
  UGV_EXPECT_NEAR(pwm::duty_from_omega(12.5, kWmax), 1.0, 1e-12);
  UGV_EXPECT_NEAR(pwm::duty_from_omega(0.0625, kWmax), 0.15, 1e-12);  // half the first segment
  UGV_EXPECT_NEAR(pwm::duty_from_omega((0.125 + 12.5) / 2.0, kWmax), 0.65, 1e-12);
  UGV_EXPECT_NEAR(pwm::duty_from_omega(6.25, kWmax), 0.3 + 0.7 * (6.25 - 0.125) / 12.375, 1e-12);
  UGV_EXPECT_NEAR(pwm::duty_from_omega(40.0, kWmax), 1.0, 0.0);  // beyond ω_max
  UGV_EXPECT_NEAR(pwm::duty_from_omega(std::numeric_limits<double>::quiet_NaN(), kWmax), 0.0, 0.0);
  // The inverse undoes the table everywhere on it.
  for (int i = 0; i <= 1000; ++i) {
    const double duty = i / 1000.0;
    UGV_EXPECT_NEAR(pwm::duty_from_omega(pwm::table_omega_from_duty(duty, kWmax), kWmax), duty, 1e-12);
  }
}

UGV_TEST(PwmOut, ForwardAndBackChannelsPerSide) {
  Rig r;
  r.step(6.25, -12.5);
  UGV_EXPECT_TRUE(r.out.state() == PwmOutState::Driving);  // arm
  UGV_EXPECT_NEAR(r.d(msg::kLeftForward), 0.3 + 0.7 * (6.25 - 0.125) / 12.375, 1e-12);
  UGV_EXPECT_NEAR(r.d(msg::kLeftBack), 0.0, 0.0);
  UGV_EXPECT_NEAR(r.d(msg::kRightForward), 0.0, 0.0);
  UGV_EXPECT_NEAR(r.d(msg::kRightBack), 1.0, 1e-12);
  UGV_EXPECT_EQ(r.sink.calls, 1);
  UGV_EXPECT_NEAR(r.sink.last.duty[msg::kRightBack], 1.0, 1e-12);
  r.step(0.0, 0.0);
  for (int c = 0; c < msg::kPwmChannels; ++c) UGV_EXPECT_NEAR(r.out.duty().duty[c], 0.0, 0.0);
}

UGV_TEST(PwmOut, AReversalPassesThroughOneReleaseWithBothChannelsOff) {
  Rig r;
  r.step(5.0, 5.0);
  UGV_EXPECT_TRUE(r.d(msg::kLeftForward) > 0.0);
  r.step(-5.0, 5.0);  // left reverses: dead time on the left only
  UGV_EXPECT_NEAR(r.d(msg::kLeftForward), 0.0, 0.0);
  UGV_EXPECT_NEAR(r.d(msg::kLeftBack), 0.0, 0.0);
  UGV_EXPECT_TRUE(r.d(msg::kRightForward) > 0.0);
  r.step(-5.0, 5.0);
  UGV_EXPECT_NEAR(r.d(msg::kLeftBack), pwm::duty_from_omega(5.0, kWmax), 1e-12);
  UGV_EXPECT_EQ(r.out.reversals(), 1u);
  r.step(-5.0, std::numeric_limits<double>::infinity());
  UGV_EXPECT_NEAR(r.d(msg::kRightForward), 0.0, 0.0);
  UGV_EXPECT_NEAR(r.d(msg::kRightBack), 0.0, 0.0);
  UGV_EXPECT_EQ(r.out.invalid_inputs(), 1u);
}

UGV_TEST(PwmOut, DisabledCommandSwitchesEverythingOff) {
  Rig r;
  r.step(5.0, -5.0);
  r.w.enable = false;
  r.step(5.0, -5.0);
  UGV_EXPECT_TRUE(r.out.state() == PwmOutState::Off);  // disarm
  for (int c = 0; c < msg::kPwmChannels; ++c) UGV_EXPECT_NEAR(r.out.duty().duty[c], 0.0, 0.0);
  // Off forgets the directions: the next command needs no dead time.
  r.w.enable = true;
  r.step(-5.0, 5.0);
  UGV_EXPECT_TRUE(r.d(msg::kLeftBack) > 0.0);
  UGV_EXPECT_TRUE(r.d(msg::kRightForward) > 0.0);
  PwmOut lone;  // no command connected at all
  lone.step();
  UGV_EXPECT_TRUE(lone.state() == PwmOutState::Off);
}
