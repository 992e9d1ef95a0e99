// The host board's SocketCAN port. Where the kernel has CAN support and a vcan0
// is up (the VM of tests/vm), frames go round through the real stack: filters,
// timestamps, error counters. Elsewhere the tests that need the bus are
// skipped, saying why, and what is checked is the error a user gets.
#include "boards/host/socketcan.hpp"

#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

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

// A node's kernel filters are the message map's receivers: one exact id each.
TEST(SocketCan, NodeFiltersComeFromTheMessageMap) {
  const auto compass = ugv::boards::host::message_map_filters(can::Node::compass);
  ASSERT_EQ(compass.size(), 1u);
  EXPECT_EQ(compass[0].id, can::id::master_heartbeat);
  EXPECT_EQ(compass[0].mask, can::CanRx::kExactId);
  const auto plant = ugv::boards::host::message_map_filters(can::Node::plant);
  ASSERT_EQ(plant.size(), 1u);
  EXPECT_EQ(plant[0].id, can::id::plant_pwm);
  const auto master = ugv::boards::host::message_map_filters(can::Node::master);
  size_t for_master = 0;
  for (const can::Message& m : can::kMessages) for_master += (m.receivers & can::kToMaster) != 0 ? 1 : 0;
  EXPECT_EQ(master.size(), for_master);
}

TEST(SocketCan, TheKernelPassesANodeOnlyItsFrames) {
  const std::string why = SocketCan::unavailable_reason(kBus);
  if (!why.empty()) {
    if (std::getenv("UGV_REQUIRE_VCAN") != nullptr) FAIL() << kBus << ": " << why;
    GTEST_SKIP() << "needs " << kBus << ": " << why << " (runs in the VM test)";
  }
  SocketCan master(kBus, ugv::boards::host::message_map_filters(can::Node::master));
  SocketCan sender(kBus);
  const uint16_t ids[] = {can::id::telemetry_pose, can::id::compass_heading, can::id::master_heartbeat,
                          can::id::plant_encoders, can::id::plant_pwm, can::id::scan_data};
  for (uint16_t id : ids) ASSERT_TRUE(sender.try_send(can::make_frame(can::message(id))));
  std::vector<uint16_t> got;
  can::CanFrame f;
  int64_t t_ns = 0;
  while (receive_within(master, f, t_ns, 200)) got.push_back(f.id);
  const std::vector<uint16_t> expected = {can::id::compass_heading, can::id::plant_encoders, can::id::scan_data};
  EXPECT_EQ(got, expected);
}

// Read many at a time (recvmmsg), frames keep their order and their stamps rise.
TEST(SocketCan, ABurstArrivesInOrderWithRisingStamps) {
  const std::string why = SocketCan::unavailable_reason(kBus);
  if (!why.empty()) {
    if (std::getenv("UGV_REQUIRE_VCAN") != nullptr) FAIL() << kBus << ": " << why;
    GTEST_SKIP() << "needs " << kBus << ": " << why << " (runs in the VM test)";
  }
  SocketCan rx(kBus);
  SocketCan tx(kBus);
  constexpr int kFrames = 200;  // several batches of the receiver
  for (int i = 0; i < kFrames; ++i) {
    can::CanFrame f = can::make_frame(can::message(can::id::scan_data));
    f.data[0] = static_cast<uint8_t>(i);
    f.data[1] = static_cast<uint8_t>(i >> 8);
    ASSERT_TRUE(tx.try_send(f));
  }
  int n = 0;
  int64_t last_ns = 0;
  can::CanFrame f;
  int64_t t_ns = 0;
  while (n < kFrames && receive_within(rx, f, t_ns, 500)) {
    EXPECT_EQ(f.data[0] | (f.data[1] << 8), n);
    EXPECT_GE(t_ns, last_ns);
    last_ns = t_ns;
    ++n;
  }
  EXPECT_EQ(n, kFrames);
  EXPECT_EQ(rx.counters().rx_dropped, 0u);
}

// What a CAN controller reports, injected as error frames: a raw socket may send
// a frame with CAN_ERR_FLAG, and the kernel hands it to the sockets whose error
// filter takes its class, as it does a controller's own report. Each class is
// counted, none is handed on as data, and the data frame after them arrives.
TEST(SocketCan, ErrorFramesAreCountedByClassNotHandedOn) {
  const std::string why = SocketCan::unavailable_reason(kBus);
  if (!why.empty()) {
    if (std::getenv("UGV_REQUIRE_VCAN") != nullptr) FAIL() << kBus << ": " << why;
    GTEST_SKIP() << "needs " << kBus << ": " << why << " (runs in the VM test)";
  }
  SocketCan rx(kBus);
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(fd, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(kBus));
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  auto inject = [fd](canid_t id, uint8_t data1) {
    can_frame k{};
    k.can_id = id;
    k.can_dlc = CAN_ERR_DLC;
    k.data[1] = data1;
    return write(fd, &k, sizeof k) == static_cast<ssize_t>(sizeof k);
  };
  ASSERT_TRUE(inject(CAN_ERR_FLAG | CAN_ERR_BUSOFF, 0));
  ASSERT_TRUE(inject(CAN_ERR_FLAG | CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW));
  ASSERT_TRUE(inject(CAN_ERR_FLAG | CAN_ERR_ACK, 0));
  ASSERT_TRUE(inject(CAN_ERR_FLAG | CAN_ERR_PROT | CAN_ERR_BUSERROR, 0));
  SocketCan tx(kBus);
  const can::CanFrame sent = can::make_frame(can::message(can::id::telemetry_slot));
  ASSERT_TRUE(tx.try_send(sent));
  can::CanFrame got;
  int64_t t_ns = 0;
  ASSERT_TRUE(receive_within(rx, got, t_ns));
  EXPECT_EQ(got.id, sent.id);  // the first data frame, after the four reports
  EXPECT_EQ(rx.counters().error_frames, 4u);
  EXPECT_EQ(rx.counters().bus_off, 1u);
  EXPECT_EQ(rx.counters().controller_errors, 1u);
  EXPECT_EQ(rx.counters().no_ack, 1u);
  EXPECT_EQ(rx.counters().bus_errors, 1u);
  EXPECT_EQ(rx.counters().received, 1u);
  close(fd);
}

