// The host board's SocketCAN port. Where the kernel has CAN support and a vcan0
// is up (the VM of tests/vm), frames go round through the real stack: filters,
// timestamps, error counters. Elsewhere the tests that need the bus are
// skipped, saying why, and what is checked is the error a user gets.
#include "boards/host/socketcan.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <string>
#include <thread>

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

using ugv::boards::host::SocketCan;
namespace can = ugv::can;

namespace {

constexpr const char* kBus = "vcan0";

bool receive_within(SocketCan& s, can::CanFrame& f, int64_t& t_ns, int ms = 500) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < until) {
    if (s.receive(f, t_ns)) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

}  // namespace

TEST(SocketCan, AMissingInterfaceOrKernelSupportIsNamedInTheError) {
  const std::string iface = "ugvcan-missing";
  const std::string why = SocketCan::unavailable_reason(iface);
  ASSERT_FALSE(why.empty());
  EXPECT_TRUE(why.find("no CAN support") != std::string::npos || why.find("no such interface") != std::string::npos)
      << why;
  try {
    SocketCan s(iface);
    FAIL() << "opened " << iface;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(iface), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
}

TEST(SocketCan, FramesGoRoundWithKernelTimestampsAndFilters) {
  const std::string why = SocketCan::unavailable_reason(kBus);
  if (!why.empty()) {
    // Inside the VM the bus must be there: a missing vcan0 is a failure.
    if (std::getenv("UGV_REQUIRE_VCAN") != nullptr) FAIL() << kBus << ": " << why;
    GTEST_SKIP() << "needs " << kBus << ": " << why << " (runs in the VM test)";
  }
  SocketCan master(kBus, {{can::id::compass_heading, can::CanRx::kExactId}});
  SocketCan sensor(kBus);
  can::CanFrame heading = can::make_frame(can::message(can::id::compass_heading));
  heading.data[0] = 0x12;
  can::CanFrame other = can::make_frame(can::message(can::id::gps_status));
  timespec before{};
  clock_gettime(CLOCK_REALTIME, &before);
  ASSERT_TRUE(sensor.try_send(other));
  ASSERT_TRUE(sensor.try_send(heading));
  can::CanFrame got;
  int64_t t_ns = 0;
  ASSERT_TRUE(receive_within(master, got, t_ns));
  EXPECT_EQ(got.id, can::id::compass_heading);  // gps_status did not pass the filter
  EXPECT_EQ(got.dlc, heading.dlc);
  EXPECT_EQ(got.data[0], 0x12);
  const int64_t before_ns = int64_t{before.tv_sec} * 1000000000 + before.tv_nsec;
  EXPECT_GE(t_ns, before_ns - 1000000);
  EXPECT_LT(t_ns, before_ns + 1000000000);
  EXPECT_FALSE(master.receive(got, t_ns));
  EXPECT_EQ(master.counters().received, 1u);
  EXPECT_EQ(sensor.counters().sent, 2u);
}

TEST(SocketCan, FramesTheKernelDroppedForASlowReaderAreCounted) {
  const std::string why = SocketCan::unavailable_reason(kBus);
  if (!why.empty()) {
    if (std::getenv("UGV_REQUIRE_VCAN") != nullptr) FAIL() << kBus << ": " << why;
    GTEST_SKIP() << "needs " << kBus << ": " << why << " (runs in the VM test)";
  }
  SocketCan slow(kBus);  // opened first, read only at the end: its buffer overflows
  SocketCan tx(kBus);
  can::CanFrame f = can::make_frame(can::message(can::id::telemetry_slot));
  constexpr int kFrames = 20000;
  int sent = 0;
  for (int i = 0; i < kFrames; ++i) sent += tx.try_send(f) ? 1 : 0;
  ASSERT_EQ(static_cast<uint64_t>(sent), tx.counters().sent);
  can::CanFrame got;
  int64_t t_ns = 0;
  while (slow.receive(got, t_ns)) {
  }
  // The kernel stamps its drop count on the frames it queues after dropping:
  // the next frame tells.
  ASSERT_TRUE(tx.try_send(f));
  ASSERT_TRUE(receive_within(slow, got, t_ns));
  // Every frame was either read or counted as dropped by the kernel.
  EXPECT_GT(slow.counters().rx_dropped, 0u);
  EXPECT_EQ(slow.counters().received + slow.counters().rx_dropped, static_cast<uint64_t>(sent) + 1);
  RecordProperty("received", static_cast<int>(slow.counters().received));
}
