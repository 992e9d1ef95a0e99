// The master's side of the drive frames: counts from plant_encoders, freshness
// by age, sequence gaps and repeats, duties out as plant_pwm with back-pressure.
#include "boards/host/plant_link.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

using ugv::boards::host::PlantLink;
namespace can = ugv::can;
namespace msg = ugv::msg;

namespace {

can::CanFrame encoders(uint16_t left, uint16_t right, uint8_t seq) {
  can::CanFrame f = can::make_frame(can::message(can::id::plant_encoders));
  can::pack_raw(f, can::plant_encoders::left_count, left);
  can::pack_raw(f, can::plant_encoders::right_count, right);
  can::pack_raw(f, can::plant_encoders::seq, seq);
  return f;
}

struct Port {
  std::vector<can::CanFrame> sent;
  bool accept = true;
  static bool send(void* self, const can::CanFrame& f) {
    auto* p = static_cast<Port*>(self);
    if (!p->accept) return false;
    p->sent.push_back(f);
    return true;
  }
  can::CanPort port() { return can::CanPort{this, &Port::send}; }
};

}  // namespace

TEST(PlantLink, CountsAreFreshForFiftyTicksAfterTheirFrame) {
  Port port;
  PlantLink link(port.port());
  msg::EncoderCounts c;
  link.set_tick(100);
  EXPECT_FALSE(link.read_encoders(c)) << "no frame yet";
  EXPECT_TRUE(link.take(encoders(0xFFF0, 12, 3)));
  ASSERT_TRUE(link.read_encoders(c));
  EXPECT_EQ(c.left, 0xFFF0);
  EXPECT_EQ(c.right, 12);
  link.set_tick(150);
  EXPECT_TRUE(link.read_encoders(c));
  link.set_tick(151);
  EXPECT_FALSE(link.read_encoders(c)) << "51 ticks old";
  EXPECT_EQ(link.counters().stale_reads, 2u);
  // The clock wraps: age by unsigned difference.
  link.set_tick(0xFFFFFFF0u);
  EXPECT_TRUE(link.take(encoders(1, 2, 4)));
  link.set_tick(0x10);
  EXPECT_TRUE(link.read_encoders(c));
  EXPECT_EQ(c.left, 1);
}

TEST(PlantLink, SequenceGapsAndRepeatsAreCounted) {
  Port port;
  PlantLink link(port.port());
  link.set_tick(1);
  ASSERT_TRUE(link.take(encoders(10, 10, 254)));
  ASSERT_TRUE(link.take(encoders(20, 20, 255)));
  ASSERT_TRUE(link.take(encoders(50, 50, 2)));  // 0 and 1 lost, across the wrap
  ASSERT_TRUE(link.take(encoders(99, 99, 2)));  // a repeat: not used
  msg::EncoderCounts c;
  ASSERT_TRUE(link.read_encoders(c));
  EXPECT_EQ(c.left, 50);
  EXPECT_EQ(link.counters().encoder_frames, 3u);
  EXPECT_EQ(link.counters().encoder_lost, 2u);
  EXPECT_EQ(link.counters().encoder_repeats, 1u);
  can::CanFrame short_frame = encoders(1, 1, 3);
  short_frame.dlc = 4;
  EXPECT_TRUE(link.take(short_frame));
  EXPECT_EQ(link.counters().encoder_malformed, 1u);
  EXPECT_FALSE(link.take(can::make_frame(can::message(can::id::compass_heading))));
}

TEST(PlantLink, DutiesGoOutAsPlantPwmAndTheNewestWaitsForThePort) {
  Port port;
  PlantLink link(port.port());
  msg::PwmDuty d;
  d.duty[msg::kRightForward] = 0.25;
  d.duty[msg::kLeftBack] = 1.5;  // clipped
  link.write_pwm(d);
  ASSERT_EQ(port.sent.size(), 1u);
  const can::CanFrame& f = port.sent[0];
  EXPECT_EQ(f.id, can::id::plant_pwm);
  EXPECT_DOUBLE_EQ(can::unpack(f, can::plant_pwm::right_forward), 0.25);
  EXPECT_DOUBLE_EQ(can::unpack(f, can::plant_pwm::right_back), 0.0);
  EXPECT_DOUBLE_EQ(can::unpack(f, can::plant_pwm::left_forward), 0.0);
  EXPECT_DOUBLE_EQ(can::unpack(f, can::plant_pwm::left_back), 1.0);
  EXPECT_EQ(can::unpack_raw(f, can::plant_pwm::seq), 0u);

  port.accept = false;
  d.duty[msg::kRightForward] = 0.5;
  link.write_pwm(d);
  d.duty[msg::kRightForward] = 0.75;
  link.write_pwm(d);
  EXPECT_EQ(port.sent.size(), 1u);
  port.accept = true;
  link.flush();
  ASSERT_EQ(port.sent.size(), 2u);
  EXPECT_DOUBLE_EQ(can::unpack(port.sent[1], can::plant_pwm::right_forward), 0.75);
  EXPECT_EQ(can::unpack_raw(port.sent[1], can::plant_pwm::seq), 2u) << "the plant sees the gap";
  EXPECT_EQ(link.counters().pwm_sent, 2u);
  EXPECT_EQ(link.counters().pwm_superseded, 1u);
  link.flush();  // nothing waits
  EXPECT_EQ(port.sent.size(), 2u);
}
