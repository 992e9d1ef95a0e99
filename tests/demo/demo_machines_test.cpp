#include "machines/demo/averager.hpp"
#include "machines/demo/heartbeat.hpp"
#include "machines/demo/line_parser.hpp"
#include "machines/demo/sampler.hpp"
#include "tests/portable/ugv_test.hpp"

using namespace ugv;

namespace {
void feed(demo::LineParser& p, const char* s) {
  while (*s != '\0') p.feed(static_cast<uint8_t>(*s++));
}
}  // namespace

UGV_TEST(DemoLineParser, AcceptsRejectsOverflowsRestarts) {
  demo::LineParser p;
  feed(p, "noise$SET,42\n");
  UGV_EXPECT_EQ(p.setpoint(), 42);
  UGV_EXPECT_EQ(p.lines(), 1u);
  feed(p, "$SET,x\n");  // does not parse
  UGV_EXPECT_EQ(p.rejected(), 1u);
  UGV_EXPECT_EQ(p.setpoint(), 42);
  feed(p, "$SET,12345678901234567\n");  // longer than 16 characters
  UGV_EXPECT_EQ(p.rejected(), 2u);
  UGV_EXPECT_TRUE(p.state() == demo::LineState::Idle);
  feed(p, "$SE$SET,7\n");  // '$' restarts the line
  UGV_EXPECT_EQ(p.setpoint(), 7);
  UGV_EXPECT_EQ(p.lines(), 2u);
}

UGV_TEST(DemoSampler, RampsSaturatesRecovers) {
  rt::Out<int32_t> setpoint;
  setpoint.write(0, 100);
  demo::Sampler s;
  s.setpoint.bind(setpoint);  // the heartbeat left unbound: off
  for (uint32_t t = 0; t < 4; ++t) s.step(t);
  UGV_EXPECT_TRUE(s.state() == demo::SamplerState::Warmup);
  s.step(4);
  UGV_EXPECT_TRUE(s.state() == demo::SamplerState::Tracking);
  for (uint32_t t = 5; t < 60; ++t) s.step(t);
  UGV_EXPECT_TRUE(s.state() == demo::SamplerState::Saturated);
  UGV_EXPECT_EQ(s.value(), 100);
  setpoint.write(60, 10);
  for (uint32_t t = 60; t < 100; ++t) s.step(t);
  UGV_EXPECT_TRUE(s.state() == demo::SamplerState::Tracking);
  UGV_EXPECT_EQ(s.value(), 20);
}

UGV_TEST(DemoAverager, WaitsThenTracksTheMean) {
  rt::Out<int32_t> samples;
  demo::Averager a;
  a.samples.bind(samples);
  a.step(0);
  UGV_EXPECT_TRUE(a.state() == demo::AveragerState::Waiting);
  for (uint32_t t = 1; t < 6; ++t) {
    samples.write(t, 90);
    a.step(t);
  }
  UGV_EXPECT_TRUE(a.state() == demo::AveragerState::High);
  for (uint32_t t = 6; t < 12; ++t) {
    samples.write(t, 10);
    a.step(t);
  }
  UGV_EXPECT_EQ(a.mean(), 10);
  UGV_EXPECT_TRUE(a.state() == demo::AveragerState::Normal);
}

UGV_TEST(DemoHeartbeat, TogglesAndPublishes) {
  demo::Heartbeat h;
  h.step(0);
  UGV_EXPECT_TRUE(h.led_on());
  UGV_EXPECT_TRUE(h.led.read(0).value);
  h.step(1);
  UGV_EXPECT_FALSE(h.led.read(1).value);
  UGV_EXPECT_EQ(h.beats(), 1u);
}
