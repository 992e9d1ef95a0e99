// The master's board on Linux: a frame reaches the node at the first tick that
// starts at or after its stamp on the node's clock, drive frames go to the
// PlantLink, a full receive ring holds the rest back, a frame read after its
// tick is reported late.
#include "tools/bench/master_feed.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

using ugv::tools::bench::MasterFeed;
namespace can = ugv::can;
namespace master = ugv::nodes::master;

namespace {

struct Sent {
  std::vector<can::CanFrame> frames;
  static bool send(void* self, const can::CanFrame& f) {
    static_cast<Sent*>(self)->frames.push_back(f);
    return true;
  }
  can::CanPort port() { return can::CanPort{this, &Sent::send}; }
};

can::CanFrame encoders(uint16_t left, uint8_t seq) {
  can::CanFrame f = can::make_frame(can::message(can::id::plant_encoders));
  can::pack_raw(f, can::plant_encoders::left_count, left);
  can::pack_raw(f, can::plant_encoders::seq, seq);
  return f;
}

// Tick 1 began at 1 000 000 us of CLOCK_REALTIME; the node's clock runs twice
// as fast as the wall's.
constexpr int64_t kEpochUs = 1'000'000;
const ugv::boards::host::NodeClock kClock{1, kEpochUs, 2.0, 1000};

}  // namespace

TEST(MasterFeed, FramesReachTheNodeAtTheTickOfTheirStamp) {
  Sent bus;
  MasterFeed feed(kClock, bus.port());
  feed.start(bus.port(), master::Config{});
  // Stamped 2 100 us of wall time after tick 1 began: node time 1000 + 4200 us,
  // so it is due at tick 6 (which starts at 6000 us), not at 5.
  EXPECT_FALSE(feed.receive(encoders(100, 0), kEpochUs + 2100, 1));
  feed.run_tick(1, 1);
  for (uint32_t t = 2; t <= 5; ++t) feed.run_tick(t, t);
  EXPECT_FALSE(feed.link().has_counts());
  EXPECT_EQ(feed.waiting(), 1u);
  feed.run_tick(6, 6);
  EXPECT_TRUE(feed.link().has_counts());
  EXPECT_EQ(feed.link().last_counts_tick(), 6u);
  EXPECT_EQ(feed.waiting(), 0u);
  // Read at tick 9 though due at tick 7: late, and handed over at once.
  EXPECT_TRUE(feed.receive(encoders(101, 1), kEpochUs + 2900, 9));
  feed.run_tick(7, 7);
  EXPECT_EQ(feed.link().last_counts_tick(), 7u) << "due: the feed hands it over at the tick it runs";
}

TEST(MasterFeed, AFullReceiveRingHoldsTheRestForTheNextTick) {
  Sent bus;
  MasterFeed feed(kClock, bus.port());
  feed.start(bus.port(), master::Config{});
  // 40 frames due at tick 1: the ring takes 32; the node drains 16 a tick.
  for (int i = 0; i < 40; ++i) {
    can::CanFrame f = can::make_frame(can::message(can::id::scan_data));
    f.data[0] = static_cast<uint8_t>(i);
    feed.receive(f, kEpochUs - 10, 1);
  }
  feed.run_tick(1, 1);
  EXPECT_EQ(feed.waiting(), 40u - master::kCanRxRing);
  EXPECT_EQ(feed.ticks_held(), 1u);
  feed.run_tick(2, 2);
  EXPECT_EQ(feed.waiting(), 0u);
  EXPECT_EQ(master::counters().can_rx_overflows, 0u) << "held back, not lost";
  // The node's duties leave through the drive port at its control releases.
  for (uint32_t t = 3; t <= 30; ++t) feed.run_tick(t, t);
  size_t duties = 0;
  for (const can::CanFrame& f : bus.frames) duties += f.id == can::id::plant_pwm ? 1 : 0;
  EXPECT_GE(duties, 1u);
  EXPECT_GE(feed.link().counters().stale_reads, 1u) << "no encoder frame: no fresh counts";
}
