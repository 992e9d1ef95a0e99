// The simulated CAN bus: frame timing from the real bit length, arbitration, the
// per-node FIFO of the CanTx board contract, mailbox limits, bus load and latency.
// Expected times are worked from can::bus_bits(), never from the bus's own arithmetic.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "hostsim/bus/can_bus.hpp"
#include "machines/can/bit_length.hpp"
#include "machines/can/can_tx.hpp"
#include "machines/can/message_map.hpp"

namespace b = ugv::hostsim::bus;
namespace can = ugv::can;

namespace {

constexpr int64_t kBitNs = 2000;  // 500 kbit/s
constexpr int64_t kMs = 1'000'000;

can::CanFrame frame(uint16_t id, std::vector<uint8_t> bytes) {
  can::CanFrame f;
  f.id = id;
  f.dlc = static_cast<uint8_t>(bytes.size());
  for (size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

can::CanFrame eight(uint16_t id, uint8_t fill = 0x55) {
  return frame(id, {fill, fill, fill, fill, fill, fill, fill, fill});
}

int64_t on_wire_ns(const can::CanFrame& f) { return can::bus_bits(f) * kBitNs; }

struct Received {
  uint16_t id;
  int64_t t_ns;
};

// A node that records what it receives.
struct Listener {
  std::vector<Received> got;
  b::CanBus::Receiver receiver() {
    return [this](const can::CanFrame& f, int64_t t_ns) { got.push_back({f.id, t_ns}); };
  }
};

// Records every frame on the wire.
struct Tap {
  std::vector<b::Delivered> seen;
  explicit Tap(b::CanBus& bus) {
    bus.set_observer([this](const b::Delivered& d) { seen.push_back(d); });
  }
};

}  // namespace

TEST(CanBus, AFrameEndsAfterItsBusBitsAndIsDeliveredThen) {
  b::CanBus bus;
  Listener a, rx;
  const int sender = bus.attach("sender", a.receiver());
  bus.attach("rx", rx.receiver());
  Tap tap(bus);

  const can::CanFrame f = frame(0x123, {0x11, 0x22, 0x33, 0x44});
  const int64_t bits = can::bus_bits(f);
  ASSERT_GE(bits, 44 + 32 + 3);  // unstuffed length plus intermission at least
  ASSERT_TRUE(bus.try_send(sender, f));
  bus.advance_to(0);
  EXPECT_TRUE(bus.idle());  // arbitration at t waits for frames loaded during tick t
  bus.advance_to(bits * kBitNs - 1);
  EXPECT_FALSE(bus.idle());
  EXPECT_TRUE(rx.got.empty());
  bus.advance_to(bits * kBitNs);
  ASSERT_EQ(rx.got.size(), 1u);
  EXPECT_EQ(rx.got[0].id, 0x123);
  EXPECT_EQ(rx.got[0].t_ns, bits * kBitNs);
  ASSERT_EQ(tap.seen.size(), 1u);
  EXPECT_EQ(tap.seen[0].start_ns, 0);
  EXPECT_EQ(tap.seen[0].end_ns, bits * kBitNs);
  EXPECT_EQ(tap.seen[0].loaded_ns, 0);
  EXPECT_EQ(tap.seen[0].sender, sender);
  EXPECT_TRUE(bus.idle());
}

TEST(CanBus, AFrameLoadedLaterStartsWhenLoaded) {
  b::CanBus bus;
  Listener rx;
  const int tx = bus.attach("tx", nullptr);
  bus.attach("rx", rx.receiver());
  Tap tap(bus);
  const can::CanFrame empty = frame(0x7FF, {});
  bus.advance_to(3 * kMs);
  ASSERT_TRUE(bus.try_send(tx, empty));
  bus.advance_to(4 * kMs);
  ASSERT_EQ(tap.seen.size(), 1u);
  EXPECT_EQ(tap.seen[0].start_ns, 3 * kMs);
  EXPECT_EQ(tap.seen[0].end_ns, 3 * kMs + on_wire_ns(empty));
  ASSERT_EQ(rx.got.size(), 1u);
  EXPECT_EQ(rx.got[0].t_ns, 3 * kMs + on_wire_ns(empty));
}

TEST(CanBus, BitTimeFollowsTheBitRateRoundedUpPerFrame) {
  const can::CanFrame f = eight(0x200, 0xA5);
  const uint64_t bits = can::bus_bits(f);
  for (uint32_t bitrate : {125000u, 250000u, 1000000u, 300000u}) {
    b::BusParams p;
    p.bitrate = bitrate;
    b::CanBus bus(p);
    Tap tap(bus);
    const int tx = bus.attach("tx", nullptr);
    bus.attach("rx", nullptr);
    ASSERT_TRUE(bus.try_send(tx, f));
    bus.advance_to(10 * kMs);
    ASSERT_EQ(tap.seen.size(), 1u);
    const auto expected = static_cast<int64_t>((bits * 1'000'000'000ull + bitrate - 1) / bitrate);
    EXPECT_EQ(tap.seen[0].end_ns, expected) << bitrate;
  }
  EXPECT_THROW(b::CanBus(b::BusParams{0, "can0"}), std::invalid_argument);
}

TEST(CanBus, LowestIdWinsArbitrationThenTheNext) {
  b::CanBus bus;
  Listener listener;
  const int n300 = bus.attach("a", nullptr);
  const int n100 = bus.attach("b", nullptr);
  const int n200 = bus.attach("c", nullptr);
  bus.attach("listener", listener.receiver());
  Tap tap(bus);
  const can::CanFrame f300 = eight(0x300), f100 = eight(0x100), f200 = eight(0x200);
  ASSERT_TRUE(bus.try_send(n300, f300));
  ASSERT_TRUE(bus.try_send(n100, f100));
  ASSERT_TRUE(bus.try_send(n200, f200));
  bus.advance_to(10 * kMs);

  const int64_t e1 = on_wire_ns(f100), e2 = e1 + on_wire_ns(f200), e3 = e2 + on_wire_ns(f300);
  ASSERT_EQ(tap.seen.size(), 3u);
  EXPECT_EQ(tap.seen[0].frame.id, 0x100);
  EXPECT_EQ(tap.seen[0].sender, n100);
  EXPECT_EQ(tap.seen[0].start_ns, 0);
  EXPECT_EQ(tap.seen[0].end_ns, e1);
  EXPECT_EQ(tap.seen[1].frame.id, 0x200);
  EXPECT_EQ(tap.seen[1].start_ns, e1);
  EXPECT_EQ(tap.seen[1].end_ns, e2);
  EXPECT_EQ(tap.seen[2].frame.id, 0x300);
  EXPECT_EQ(tap.seen[2].start_ns, e2);
  EXPECT_EQ(tap.seen[2].end_ns, e3);
  ASSERT_EQ(listener.got.size(), 3u);
  EXPECT_EQ(listener.got[0].t_ns, e1);
  EXPECT_EQ(listener.got[1].t_ns, e2);
  EXPECT_EQ(listener.got[2].t_ns, e3);
}

TEST(CanBus, EqualIdsGoToTheLowerNodeIndex) {
  b::CanBus bus;
  const int first = bus.attach("first", nullptr);
  const int second = bus.attach("second", nullptr);
  Tap tap(bus);
  ASSERT_TRUE(bus.try_send(second, eight(0x100, 0x01)));
  ASSERT_TRUE(bus.try_send(first, eight(0x100, 0x02)));
  bus.advance_to(kMs);
  ASSERT_EQ(tap.seen.size(), 2u);
  EXPECT_EQ(tap.seen[0].sender, first);
  EXPECT_EQ(tap.seen[1].sender, second);
  EXPECT_TRUE(bus.id_stats().at(0x100).several_senders);
  EXPECT_NE(bus.format_stats().find("more than one node"), std::string::npos);
}

TEST(CanBus, OneNodesMailboxesLeaveInLoadOrderEvenBehindAHigherId) {
  b::CanBus bus;
  const int a = bus.attach("a", nullptr);
  const int c = bus.attach("c", nullptr);
  bus.attach("listener", nullptr);
  Tap tap(bus);
  ASSERT_TRUE(bus.try_send(a, eight(0x300)));
  ASSERT_TRUE(bus.try_send(a, eight(0x100)));  // lower id, but behind 0x300 in a's FIFO
  ASSERT_TRUE(bus.try_send(c, eight(0x200)));
  bus.advance_to(10 * kMs);
  ASSERT_EQ(tap.seen.size(), 3u);
  // c's 0x200 beats a's head 0x300; a's 0x100 cannot overtake its own head.
  EXPECT_EQ(tap.seen[0].frame.id, 0x200);
  EXPECT_EQ(tap.seen[1].frame.id, 0x300);
  EXPECT_EQ(tap.seen[2].frame.id, 0x100);
}

TEST(CanBus, FullMailboxesRefuseUntilAFrameHasEnded) {
  b::CanBus bus;
  const int tx = bus.attach("tx", nullptr);
  bus.attach("rx", nullptr);
  const can::CanFrame f = eight(0x100);
  EXPECT_EQ(bus.free_mailboxes(tx), 3u);
  ASSERT_TRUE(bus.try_send(tx, f));
  ASSERT_TRUE(bus.try_send(tx, f));
  ASSERT_TRUE(bus.try_send(tx, f));
  EXPECT_FALSE(bus.try_send(tx, f));
  bus.advance_to(1);  // the first frame is on the wire and still holds its mailbox
  EXPECT_FALSE(bus.idle());
  EXPECT_EQ(bus.pending(tx), 3u);
  EXPECT_FALSE(bus.try_send(tx, f));
  bus.advance_to(on_wire_ns(f));
  EXPECT_EQ(bus.pending(tx), 2u);
  EXPECT_TRUE(bus.try_send(tx, f));
  EXPECT_FALSE(bus.try_send(tx, f));
  EXPECT_EQ(bus.node_stats(tx).refused_full, 3u);
}

TEST(CanBus, MailboxCountIsPerNode) {
  b::CanBus bus;
  const int one = bus.attach("one", nullptr, 1);
  const int five = bus.attach("five", nullptr, 5);
  EXPECT_TRUE(bus.try_send(one, eight(0x100)));
  EXPECT_FALSE(bus.try_send(one, eight(0x100)));
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(bus.try_send(five, eight(0x200)));
  EXPECT_FALSE(bus.try_send(five, eight(0x200)));
  EXPECT_THROW(bus.attach("none", nullptr, 0), std::invalid_argument);
}

TEST(CanBus, InvalidFramesAreRefusedAndCounted) {
  b::CanBus bus;
  const int tx = bus.attach("tx", nullptr);
  can::CanFrame high_id = eight(0x100);
  high_id.id = 0x800;
  can::CanFrame long_dlc = eight(0x100);
  long_dlc.dlc = 9;
  EXPECT_FALSE(bus.try_send(tx, high_id));
  EXPECT_FALSE(bus.try_send(tx, long_dlc));
  EXPECT_EQ(bus.pending(tx), 0u);
  EXPECT_EQ(bus.node_stats(tx).refused_invalid, 2u);
  EXPECT_FALSE(bus.try_send(7, eight(0x100)));  // no such node
}

TEST(CanBus, CanTxFeedsThePortAndItsQueueDecidesPriority) {
  b::CanBus bus;
  Listener rx;
  const int node = bus.attach("node", nullptr);
  bus.attach("rx", rx.receiver());
  can::CanFrame storage[8];
  can::CanTx tx(storage, bus.port(node));
  for (uint16_t id : {0x500, 0x300, 0x100, 0x200, 0x400}) tx.send(eight(id));
  tx.step();  // three mailboxes: 0x100, 0x200, 0x300 in that order
  EXPECT_EQ(tx.queued(), 2u);
  EXPECT_EQ(bus.pending(node), 3u);
  for (int64_t t = kMs; t <= 10 * kMs; t += kMs) {
    bus.advance_to(t);
    tx.step();
  }
  ASSERT_EQ(rx.got.size(), 5u);
  const uint16_t expected[] = {0x100, 0x200, 0x300, 0x400, 0x500};
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(rx.got[i].id, expected[i]);
  EXPECT_THROW(bus.port(5), std::out_of_range);
}

TEST(CanBus, TheSenderDoesNotReceiveItsOwnFrame) {
  b::CanBus bus;
  Listener a, b_node, c;
  const int na = bus.attach("a", a.receiver());
  bus.attach("b", b_node.receiver());
  bus.attach("c", c.receiver());
  ASSERT_TRUE(bus.try_send(na, eight(0x100)));
  bus.advance_to(kMs);
  EXPECT_TRUE(a.got.empty());
  EXPECT_EQ(b_node.got.size(), 1u);
  EXPECT_EQ(c.got.size(), 1u);
  EXPECT_EQ(bus.node_stats(na).frames_received, 0u);
  EXPECT_EQ(bus.node_stats(na).frames_sent, 1u);
}

TEST(CanBus, APayloadIsPassedThroughAndTimeUsLeftAsTheSenderSetIt) {
  b::CanBus bus;
  can::CanFrame got;
  const int tx = bus.attach("tx", nullptr);
  bus.attach("rx", [&](const can::CanFrame& f, int64_t) { got = f; });
  can::CanFrame f = frame(0x1AB, {1, 2, 3});
  f.time_us = 123456;
  f.data[5] = 0xEE;  // past dlc: never on the wire
  ASSERT_TRUE(bus.try_send(tx, f));
  bus.advance_to(kMs);
  EXPECT_EQ(got.id, 0x1AB);
  EXPECT_EQ(got.dlc, 3);
  EXPECT_EQ(got.data[2], 3);
  EXPECT_EQ(got.data[5], 0);
  EXPECT_EQ(got.time_us, 123456u);
}

TEST(CanBus, AFrameLoadedDuringATransmissionWaitsAndThenArbitrates) {
  b::CanBus bus;
  const int a = bus.attach("a", nullptr);
  const int b_node = bus.attach("b", nullptr);
  const int c = bus.attach("c", nullptr);
  Tap tap(bus);
  const can::CanFrame fa = eight(0x100), fb = eight(0x200), fc = eight(0x050);
  ASSERT_TRUE(bus.try_send(a, fa));
  ASSERT_TRUE(bus.try_send(b_node, fb));
  const int64_t late_ns = 100'000;  // fa is on the wire until on_wire_ns(fa) > 100 us
  ASSERT_GT(on_wire_ns(fa), late_ns);
  bus.advance_to(late_ns);
  ASSERT_TRUE(bus.try_send(c, fc));
  bus.advance_to(10 * kMs);

  const int64_t ea = on_wire_ns(fa), ec = ea + on_wire_ns(fc), eb = ec + on_wire_ns(fb);
  ASSERT_EQ(tap.seen.size(), 3u);
  EXPECT_EQ(tap.seen[0].frame.id, 0x100);  // no preemption
  EXPECT_EQ(tap.seen[1].frame.id, 0x050);
  EXPECT_EQ(tap.seen[1].start_ns, ea);
  EXPECT_EQ(tap.seen[1].loaded_ns, late_ns);
  EXPECT_EQ(tap.seen[2].frame.id, 0x200);
  EXPECT_EQ(tap.seen[2].end_ns, eb);

  const auto& ids = bus.id_stats();
  EXPECT_EQ(ids.at(0x100).latency_max_ns, ea);
  EXPECT_EQ(ids.at(0x050).latency_min_ns, ec - late_ns);
  EXPECT_EQ(ids.at(0x200).latency_min_ns, eb);  // waited behind two frames
}

TEST(CanBus, LatencyMinMeanMaxPerId) {
  b::CanBus bus;
  const int a = bus.attach("a", nullptr);
  const int blocker = bus.attach("blocker", nullptr);
  bus.attach("rx", nullptr);
  const can::CanFrame f = eight(0x200), block = eight(0x100);
  // At 0 the 0x200 frame has the bus alone; at 1 ms it waits behind a 0x100 frame.
  ASSERT_TRUE(bus.try_send(a, f));
  bus.advance_to(kMs);
  ASSERT_TRUE(bus.try_send(a, f));
  ASSERT_TRUE(bus.try_send(blocker, block));
  bus.advance_to(2 * kMs);
  const b::IdStats& s = bus.id_stats().at(0x200);
  EXPECT_EQ(s.frames, 2u);
  EXPECT_EQ(s.latency_min_ns, on_wire_ns(f));
  EXPECT_EQ(s.latency_max_ns, on_wire_ns(block) + on_wire_ns(f));
  EXPECT_DOUBLE_EQ(s.latency_mean_ns(), (2.0 * static_cast<double>(on_wire_ns(f)) +
                                         static_cast<double>(on_wire_ns(block))) / 2.0);
  EXPECT_EQ(s.bits, 2u * can::bus_bits(f));
  EXPECT_EQ(s.sender, a);
  EXPECT_FALSE(s.several_senders);
}

TEST(CanBus, AReceiverThatAnswersLoadsAtTheDeliveryInstant) {
  b::CanBus bus;
  int answerer = -1;
  const can::CanFrame ping = eight(0x100), pong = eight(0x101);
  const int pinger = bus.attach("pinger", nullptr);
  answerer = bus.attach("answerer", [&](const can::CanFrame& f, int64_t) {
    if (f.id == 0x100) {
      EXPECT_TRUE(bus.try_send(answerer, pong));
    }
  });
  Tap tap(bus);
  ASSERT_TRUE(bus.try_send(pinger, ping));
  bus.advance_to(kMs);
  ASSERT_EQ(tap.seen.size(), 2u);
  EXPECT_EQ(tap.seen[1].frame.id, 0x101);
  EXPECT_EQ(tap.seen[1].loaded_ns, on_wire_ns(ping));
  EXPECT_EQ(tap.seen[1].start_ns, on_wire_ns(ping));
  EXPECT_EQ(tap.seen[1].end_ns, on_wire_ns(ping) + on_wire_ns(pong));
}

TEST(CanBus, TimeMustNotGoBackwardsAndCallbacksCannotReenter) {
  b::CanBus bus;
  const int tx = bus.attach("tx", nullptr);
  bus.attach("rx", [&](const can::CanFrame&, int64_t) { bus.advance_to(5 * kMs); });
  bus.advance_to(2 * kMs);
  EXPECT_THROW(bus.advance_to(kMs), std::invalid_argument);
  ASSERT_TRUE(bus.try_send(tx, eight(0x100)));
  EXPECT_THROW(bus.advance_to(3 * kMs), std::logic_error);
  bus.advance_to(3 * kMs);  // the frame was delivered before the throw; the bus goes on
  EXPECT_TRUE(bus.idle());
  EXPECT_EQ(bus.frames(), 1u);
}

TEST(CanBusStatistics, PeriodicTrafficHasTheExactLoad) {
  b::CanBus bus;
  const int tx = bus.attach("tx", nullptr);
  bus.attach("rx", nullptr);
  const can::CanFrame f = eight(0x123, 0x3C);
  const int64_t bits = can::bus_bits(f);
  for (int ms = 0; ms < 1000; ++ms) {
    bus.advance_to(ms * kMs);
    ASSERT_TRUE(bus.try_send(tx, f));
  }
  bus.advance_to(1000 * kMs);
  const double expected = static_cast<double>(bits * kBitNs) / static_cast<double>(kMs);
  EXPECT_NEAR(bus.load(), expected, 1e-9);
  EXPECT_EQ(bus.busy_ns(), 1000 * bits * kBitNs);
  EXPECT_EQ(bus.elapsed_ns(), 1000 * kMs);
  const std::vector<double> windows = bus.window_loads();
  ASSERT_EQ(windows.size(), 10u);
  for (double w : windows) EXPECT_NEAR(w, expected, 1e-9);
  EXPECT_NEAR(bus.peak_window_load(), expected, 1e-9);
  EXPECT_EQ(bus.node_stats(tx).frames_sent, 1000u);
  EXPECT_EQ(bus.node_stats(tx).bits_sent, 1000u * static_cast<uint64_t>(bits));
  EXPECT_EQ(bus.id_stats().at(0x123).bits, 1000u * static_cast<uint64_t>(bits));
}

TEST(CanBusStatistics, ABurstShowsAsThePeakWindow) {
  b::BusParams p;
  p.load_window_ns = 100 * kMs;
  b::CanBus bus(p);
  const int periodic = bus.attach("periodic", nullptr);
  const int bursty = bus.attach("bursty", nullptr, 32);
  bus.attach("rx", nullptr);
  const can::CanFrame f = eight(0x123, 0x3C);
  const can::CanFrame burst = frame(0x600, {0xFF, 0x00, 0xFF, 0x00});
  const int64_t bits = can::bus_bits(f), burst_bits = can::bus_bits(burst);
  for (int ms = 0; ms < 1000; ++ms) {
    bus.advance_to(ms * kMs);
    ASSERT_TRUE(bus.try_send(periodic, f));
    if (ms == 350) {
      for (int i = 0; i < 20; ++i) ASSERT_TRUE(bus.try_send(bursty, burst));
    }
  }
  bus.advance_to(1000 * kMs);
  const double window = static_cast<double>(100 * kMs);
  const double quiet = static_cast<double>(100 * bits * kBitNs) / window;
  const double peak = static_cast<double>((100 * bits + 20 * burst_bits) * kBitNs) / window;
  const std::vector<double> windows = bus.window_loads();
  ASSERT_EQ(windows.size(), 10u);
  for (size_t k = 0; k < windows.size(); ++k) EXPECT_NEAR(windows[k], k == 3 ? peak : quiet, 1e-9) << k;
  EXPECT_NEAR(bus.peak_window_load(), peak, 1e-9);
  EXPECT_EQ(bus.peak_window_start_ns(), 300 * kMs);
  EXPECT_NEAR(bus.load(), static_cast<double>((1000 * bits + 20 * burst_bits) * kBitNs) / 1e9, 1e-9);
}

TEST(CanBusStatistics, AFrameOnTheWireCountsOnlyItsElapsedPart) {
  b::CanBus bus;
  const int tx = bus.attach("tx", nullptr);
  bus.attach("rx", nullptr);
  ASSERT_TRUE(bus.try_send(tx, eight(0x100)));
  bus.advance_to(100'000);
  EXPECT_EQ(bus.busy_ns(), 100'000);
  EXPECT_DOUBLE_EQ(bus.load(), 1.0);
  EXPECT_TRUE(bus.window_loads().empty());
  EXPECT_EQ(bus.peak_window_load(), 0.0);
}

TEST(CanBusStatistics, AFrameAcrossAWindowEdgeIsSplitBetweenThem) {
  b::BusParams p;
  p.load_window_ns = kMs;
  b::CanBus bus(p);
  const int tx = bus.attach("tx", nullptr);
  bus.attach("rx", nullptr);
  const can::CanFrame f = eight(0x100);
  const int64_t before_edge = 100'000;
  bus.advance_to(kMs - before_edge);
  ASSERT_TRUE(bus.try_send(tx, f));
  bus.advance_to(2 * kMs);
  const std::vector<double> w = bus.window_loads();
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(w[0], static_cast<double>(before_edge) / static_cast<double>(kMs), 1e-12);
  EXPECT_NEAR(w[1], static_cast<double>(on_wire_ns(f) - before_edge) / static_cast<double>(kMs), 1e-12);
}

TEST(CanBusStatistics, FormatStatsNamesIdsMessagesAndNodes) {
  b::CanBus bus;
  const int master = bus.attach("master", nullptr);
  bus.attach("compass", nullptr);
  ASSERT_TRUE(bus.try_send(master, eight(can::id::master_heartbeat)));
  bus.advance_to(200 * kMs);
  const std::string table = bus.format_stats();
  EXPECT_NE(table.find("can0"), std::string::npos);
  EXPECT_NE(table.find("0x010"), std::string::npos);
  EXPECT_NE(table.find("master_heartbeat"), std::string::npos);
  EXPECT_NE(table.find("compass"), std::string::npos);
  EXPECT_NE(table.find("peak"), std::string::npos);
}

namespace {

// Several nodes loading pseudo-random frames on a 1 ms tick; a fixed LCG so both
// runs see the same traffic.
std::vector<b::Delivered> run_mixed_traffic(std::string* stats) {
  b::CanBus bus;
  std::vector<b::Delivered> seen;
  bus.set_observer([&](const b::Delivered& d) { seen.push_back(d); });
  int nodes[4];
  for (int i = 0; i < 4; ++i) nodes[i] = bus.attach("n" + std::to_string(i), nullptr, 3);
  uint32_t state = 12345;
  const auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  for (int ms = 0; ms < 500; ++ms) {
    bus.advance_to(ms * kMs);
    for (int i = 0; i < 4; ++i) {
      const uint32_t r = next();
      if (r % 3 != 0) continue;
      can::CanFrame f;
      f.id = static_cast<uint16_t>(0x100 * (i + 1) + (r >> 4) % 16);
      f.dlc = static_cast<uint8_t>((r >> 8) % 9);
      for (uint8_t k = 0; k < f.dlc; ++k) f.data[k] = static_cast<uint8_t>(next());
      bus.try_send(nodes[i], f);
    }
  }
  bus.advance_to(500 * kMs);
  *stats = bus.format_stats();
  return seen;
}

bool same(const b::Delivered& x, const b::Delivered& y) {
  if (x.frame.id != y.frame.id || x.frame.dlc != y.frame.dlc || x.sender != y.sender ||
      x.start_ns != y.start_ns || x.end_ns != y.end_ns || x.loaded_ns != y.loaded_ns) {
    return false;
  }
  for (int k = 0; k < 8; ++k) {
    if (x.frame.data[k] != y.frame.data[k]) return false;
  }
  return true;
}

}  // namespace

TEST(CanBus, TwoIdenticalRunsSeeTheSameFramesAtTheSameInstants) {
  std::string stats1, stats2;
  const std::vector<b::Delivered> first = run_mixed_traffic(&stats1);
  const std::vector<b::Delivered> second = run_mixed_traffic(&stats2);
  ASSERT_GT(first.size(), 300u);
  ASSERT_EQ(first.size(), second.size());
  for (size_t i = 0; i < first.size(); ++i) EXPECT_TRUE(same(first[i], second[i])) << "frame " << i;
  EXPECT_EQ(stats1, stats2);
  // The wire is never shared: each frame starts at or after the previous one's end.
  for (size_t i = 1; i < first.size(); ++i) EXPECT_GE(first[i].start_ns, first[i - 1].end_ns);
}
