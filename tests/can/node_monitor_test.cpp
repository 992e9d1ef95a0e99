// NodeMonitor: liveness (heard, lost, back, rebooted) and the clock offset of a
// remote node from its heartbeats (minimum-delay estimate, jumps, the 2^32 wrap).
#include "machines/can/message_map.hpp"
#include "machines/can/node_monitor.hpp"
#include "machines/can/signal_codec.hpp"
#include "tests/portable/ugv_test.hpp"

using namespace ugv;
using namespace ugv::can;

namespace {

// A heartbeat queued at node_us on the sender's clock and received at rx_us on ours.
CanFrame beat(uint32_t node_us, uint32_t rx_us, uint8_t seq, uint8_t mode = 1, uint16_t uptime_s = 10) {
  CanFrame f = make_frame(message(id::compass_heartbeat));
  pack_raw(f, heartbeat::node_time_us, node_us);
  pack_raw(f, heartbeat::uptime_s, uptime_s);
  pack_raw(f, heartbeat::seq, seq);
  pack_raw(f, heartbeat::mode, mode);
  f.time_us = rx_us;
  return f;
}

}  // namespace

UGV_TEST(NodeMonitor, OffsetIsTheSmallestDelaySampleOfTheWindow) {
  NodeMonitor m("test_monitor");
  // The node's clock is ours + 5000 us: offset (ours − node's) = −5000 mod 2^32.
  const uint32_t true_offset = static_cast<uint32_t>(-5000);
  const uint32_t delays_us[] = {900, 250, 600, 1200, 300, 700, 400, 800};
  for (uint8_t k = 0; k < 8; ++k) {
    const uint32_t node_us = 100000u * k + 5000u;
    m.on_heartbeat(beat(node_us, node_us + true_offset + delays_us[k], k));
    m.step(100u * k);
  }
  UGV_EXPECT_TRUE(m.clock_known());
  UGV_EXPECT_EQ(m.offset_us(), true_offset + 250u);
  UGV_EXPECT_EQ(m.to_local_us(1005000u), 1000000u + 250u);
  // The 250 us sample leaves the window after eight more heartbeats.
  for (uint8_t k = 8; k < 16; ++k) {
    const uint32_t node_us = 100000u * k + 5000u;
    m.on_heartbeat(beat(node_us, node_us + true_offset + 500u, k));
    m.step(100u * k);
  }
  UGV_EXPECT_EQ(m.offset_us(), true_offset + 500u);
  UGV_EXPECT_EQ(m.seq_gaps(), 0u);
}

UGV_TEST(NodeMonitor, OffsetAcrossTheClockWrap) {
  NodeMonitor m("test_monitor");
  // Our clock near 2^32 while the node's is small: the samples straddle the wrap.
  const uint32_t base_rx = 0xFFFFFF00u;
  m.on_heartbeat(beat(1000u, base_rx + 1000u + 300u, 0));
  m.step(1);
  m.on_heartbeat(beat(101000u, base_rx + 101000u + 200u, 1));
  m.step(101);
  UGV_EXPECT_EQ(m.offset_us(), base_rx + 200u);
  UGV_EXPECT_EQ(m.to_local_us(201000u), base_rx + 201000u + 200u);  // wraps past 0
}

UGV_TEST(NodeMonitor, HeardLostBackAndRebooted) {
  NodeMonitor m("test_monitor", 350);
  UGV_EXPECT_TRUE(m.state() == NodeMonitorState::Unknown);
  m.step(0);
  UGV_EXPECT_TRUE(m.state() == NodeMonitorState::Unknown);  // nothing heard yet, nothing lost
  m.on_heartbeat(beat(0, 1000, 0, 0, 0));  // the first, in mode "starting": not a reboot
  m.step(1);
  UGV_EXPECT_TRUE(m.alive());
  UGV_EXPECT_EQ(m.reboots(), 0u);
  m.step(351);
  UGV_EXPECT_TRUE(m.alive());  // 350 ticks of silence are allowed
  m.step(352);
  UGV_EXPECT_TRUE(m.state() == NodeMonitorState::Lost);
  m.on_heartbeat(beat(400000, 401000, 4, 1, 4));
  m.step(401);
  UGV_EXPECT_TRUE(m.alive());
  UGV_EXPECT_EQ(m.seq_gaps(), 3u);  // seq 1, 2, 3 never came
  // A restart: mode "starting" again, its clock back near zero.
  m.on_heartbeat(beat(0, 501000, 0, 0, 0));
  m.step(501);
  UGV_EXPECT_TRUE(m.alive());
  UGV_EXPECT_EQ(m.reboots(), 1u);
  UGV_EXPECT_EQ(m.offset_us(), 501000u);  // the window started afresh
  UGV_EXPECT_EQ(m.last_edge(), 1u);       // "rebooted"
}

UGV_TEST(NodeMonitor, ClockJumpRestartsTheEstimate) {
  NodeMonitor m("test_monitor", 350, 100000);
  m.on_heartbeat(beat(10000, 11000, 0));
  m.step(11);
  m.on_heartbeat(beat(110000, 111000, 1));
  m.step(111);
  UGV_EXPECT_EQ(m.offset_us(), 1000u);
  // The node's clock was set 2 s ahead without a reboot (no "starting").
  m.on_heartbeat(beat(2210000, 211000, 2, 1, 12));
  m.step(211);
  UGV_EXPECT_EQ(m.clock_jumps(), 1u);
  UGV_EXPECT_EQ(m.offset_us(), static_cast<uint32_t>(211000 - 2210000));
}

UGV_TEST(NodeMonitor, MalformedHeartbeatIsCountedAndIgnored) {
  NodeMonitor m("test_monitor");
  CanFrame f = beat(1000, 2000, 0);
  f.dlc = 4;
  m.on_heartbeat(f);
  m.step(2);
  UGV_EXPECT_EQ(m.malformed(), 1u);
  UGV_EXPECT_FALSE(m.clock_known());
  UGV_EXPECT_TRUE(m.state() == NodeMonitorState::Unknown);
}
