// Laser scans over CAN: range companding, packing, ScanSender pacing, and every way
// ScanReceiver drops a scan.
#include "machines/can/can_tx.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/scan_codec.hpp"
#include "machines/can/scan_receiver.hpp"
#include "machines/can/scan_sender.hpp"
#include "machines/can/signal_codec.hpp"
#include "tests/can/scan_fixtures.hpp"
#include "tests/portable/ugv_test.hpp"

using namespace ugv;
using namespace ugv::can;

namespace {

constexpr int kMaxWire = 200;

// The bus as a list: every frame the board was handed, in order.
struct Wire {
  CanFrame frames[kMaxWire];
  int count = 0;
  int free_per_release = 1000;
  int free = 1000;
  static bool try_send(void* self, const CanFrame& f) {
    auto* w = static_cast<Wire*>(self);
    if (w->free == 0 || w->count == kMaxWire) return false;
    --w->free;
    w->frames[w->count++] = f;
    return true;
  }
};

struct Sink {
  LaserScan last;
  int scans = 0;
  static void on(void* self, const LaserScan& s) {
    auto* k = static_cast<Sink*>(self);
    k->last = s;
    ++k->scans;
  }
};

// Sends one scan through ScanSender and CanTx; the frames end up in `wire`. The
// machines are static (the sender holds a 1.2 KiB stream: not for the target's
// stack) and write to whichever wire the current call names.
Wire* g_current = nullptr;
bool to_current(void*, const CanFrame& f) { return Wire::try_send(g_current, f); }

void send_scan(const LaserScan& scan, Wire& wire) {
  static CanFrame storage[32];
  static CanTx tx(storage, CanPort{nullptr, &to_current}, "scan_test.tx");
  static ScanSender sender(&tx, "scan_test.sender");
  static uint32_t tick = 0;
  g_current = &wire;
  UGV_ASSERT_TRUE(sender.submit(scan));
  for (int n = 0; n < 400; ++n, ++tick) {
    wire.free = wire.free_per_release;
    sender.step(tick);
    tx.step(tick);
    if (!sender.busy() && tx.queued() == 0) break;
  }
  ++tick;
}

LaserScan g_scan;  // big: keep off the stack (the target's stack is small)
Wire g_wire;

void feed_all(ScanReceiver& rx, const Wire& w, int skip = -1) {
  for (int i = 0; i < w.count; ++i) {
    if (i != skip) rx.feed(w.frames[i]);
  }
}

}  // namespace

// Codes below 2048 are millimetres, error codes included; above, 2 mm steps.
UGV_TEST(CanScanCodec, Companding) {
  for (uint16_t mm = 0; mm < 2048; ++mm) UGV_ASSERT_EQ(decode_range(encode_range(mm)), mm);
  UGV_EXPECT_EQ(encode_range(19), 19);
  UGV_EXPECT_EQ(encode_range(2048), 2048);
  UGV_EXPECT_EQ(encode_range(2049), 2049);  // halfway: up
  UGV_EXPECT_EQ(decode_range(2049), 2050);
  UGV_EXPECT_EQ(encode_range(2050), 2049);
  UGV_EXPECT_EQ(encode_range(5600), 3824);  // 2048 + 3552/2
  UGV_EXPECT_EQ(decode_range(3824), 5600);
  UGV_EXPECT_EQ(encode_range(6142), 4095);
  UGV_EXPECT_EQ(encode_range(9000), 4095);
  UGV_EXPECT_EQ(decode_range(4095), 6142);
  for (uint16_t mm = 2048; mm <= 6142; ++mm) {
    const int err = decode_range(encode_range(mm)) - mm;
    UGV_ASSERT_TRUE(err >= -1 && err <= 1);
  }
}

// 682 ranges × 12 bits = 8184 bits = 1023 bytes = 146 × 7 + 1: 147 frames, the last
// with DLC 2. 769 ranges: 9228 bits = 1153.5 → 1154 bytes = 164 × 7 + 6: 165 frames.
UGV_TEST(CanScanCodec, FrameCounts) {
  UGV_EXPECT_EQ(range_count(44, 725, 1), 682);
  UGV_EXPECT_EQ(range_count(44, 725, 3), 228);  // 682 / 3 = 227.3
  UGV_EXPECT_EQ(range_count(0, 768, 1), 769);
  UGV_EXPECT_EQ(range_count(5, 4, 1), 0);
  UGV_EXPECT_EQ(range_count(0, 10, 0), 0);
  UGV_EXPECT_EQ(stream_bytes(682), 1023);
  UGV_EXPECT_EQ(data_frame_count(682), 147);
  UGV_EXPECT_EQ(data_frame_dlc(682, 0), 8);
  UGV_EXPECT_EQ(data_frame_dlc(682, 146), 2);
  UGV_EXPECT_EQ(stream_bytes(769), 1154);
  UGV_EXPECT_EQ(data_frame_count(769), 165);
  UGV_EXPECT_EQ(data_frame_dlc(769, 164), 7);
  UGV_EXPECT_EQ(stream_bytes(1), 2);
  UGV_EXPECT_EQ(data_frame_dlc(1, 0), 3);
  UGV_EXPECT_EQ(data_header(0x2B, 0x13), 0x3B);
  UGV_EXPECT_FALSE(well_formed(44, 725, 1, 681));
  UGV_EXPECT_FALSE(well_formed(44, 769, 1, 726));
  UGV_EXPECT_FALSE(well_formed(44, 725, 16, 43));
  UGV_EXPECT_TRUE(well_formed(44, 725, 15, 46));
}

UGV_TEST(CanScanCodec, Crc32CheckValue) {
  const uint8_t text[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  UGV_EXPECT_EQ(crc32(text, 9), 0xCBF43926u);
  UGV_EXPECT_EQ(crc32(text, 0), 0u);
}

// Three ranges 291 mm (0x123), 1110 mm (0x456), 5600 mm (code 3824 = 0xEF0):
//   stream = 23 | 61 | 45 | F0 | 0E   (code 0 low byte, code 1 low nibble | code 0 high
//   nibble, code 1 high byte, code 2 low byte, code 2 high nibble + 4 pad bits)
UGV_TEST(CanScanSender, FramesOfAShortScan) {
  LaserScan& s = g_scan;
  s = LaserScan{};
  s.first_step = 100;
  s.last_step = 102;
  s.cluster = 1;
  s.count = 3;
  s.start_time_us = 0xCAFE0001u;
  s.range_mm[0] = 291;
  s.range_mm[1] = 1110;
  s.range_mm[2] = 5600;
  Wire& w = g_wire;
  w = Wire{};
  send_scan(s, w);
  UGV_ASSERT_EQ(w.count, 3);
  const CanFrame& b = w.frames[0];
  UGV_EXPECT_EQ(b.id, id::scan_begin);
  UGV_EXPECT_EQ(b.dlc, 8);
  const uint8_t id0 = b.data[0];
  // start time 0xCAFE0001 in bits 8–39 (bytes 1–4, low byte first); first step 100 in
  // bits 40–49, last step 102 in bits 50–59, cluster 1 in bits 60–63:
  //   byte 5 = 100 & 0xFF, byte 6 = (100 >> 8) | (102 & 0x3F) << 2, byte 7 = (102 >> 6) | 1 << 4
  UGV_EXPECT_EQ(b.data[1], 0x01);
  UGV_EXPECT_EQ(b.data[2], 0x00);
  UGV_EXPECT_EQ(b.data[3], 0xFE);
  UGV_EXPECT_EQ(b.data[4], 0xCA);
  UGV_EXPECT_EQ(b.data[5], 0x64);        // 100 & 0xFF
  UGV_EXPECT_EQ(b.data[6], 0x98);        // 100 >> 8 = 0 | (102 & 0x3F) << 2 = 0x98
  UGV_EXPECT_EQ(b.data[7], 0x11);        // 102 >> 6 = 1 | 1 << 4
  const CanFrame& d = w.frames[1];
  UGV_EXPECT_EQ(d.id, id::scan_data);
  UGV_EXPECT_EQ(d.dlc, 6);
  UGV_EXPECT_EQ(d.data[0], data_header(id0, 0));
  const uint8_t stream[5] = {0x23, 0x61, 0x45, 0xF0, 0x0E};
  for (int i = 0; i < 5; ++i) UGV_EXPECT_EQ(d.data[1 + i], stream[i]);
  const CanFrame& e = w.frames[2];
  UGV_EXPECT_EQ(e.id, id::scan_end);
  UGV_EXPECT_EQ(e.dlc, 7);
  UGV_EXPECT_EQ(unpack_raw(e, scan_end::count), 3);
  UGV_EXPECT_EQ(static_cast<uint32_t>(unpack_raw(e, scan_end::crc32)), crc32(stream, 5));
}

// A full scan: 1 + 147 + 1 frames, in order, indices 0…146 mod 16, delivered equal
// to the ranges sent (exact below 2048 mm, ±1 mm above).
UGV_TEST(CanScanReceiver, FullScanRoundTrip) {
  LaserScan& s = g_scan;
  s = LaserScan{};
  test::room_scan(s);
  Wire& w = g_wire;
  w = Wire{};
  w.free_per_release = 3;  // bxCAN: three mailboxes, freed each millisecond
  send_scan(s, w);
  UGV_ASSERT_EQ(w.count, 149);
  UGV_EXPECT_EQ(w.frames[0].id, id::scan_begin);
  for (int k = 0; k < 147; ++k) {
    UGV_ASSERT_EQ(w.frames[1 + k].id, id::scan_data);
    UGV_ASSERT_EQ(w.frames[1 + k].data[0] >> 4, k & 0xF);
  }
  UGV_EXPECT_EQ(w.frames[148].id, id::scan_end);
  UGV_EXPECT_EQ(w.frames[147].dlc, 2);

  static ScanReceiver rx("scan_test.rx");
  static Sink sink;
  rx.set_sink(&Sink::on, &sink);
  const int before = sink.scans;
  w.frames[0].time_us = 5000;    // as the receiving board stamps them
  w.frames[148].time_us = 39000;
  feed_all(rx, w);
  UGV_ASSERT_EQ(sink.scans, before + 1);
  UGV_EXPECT_TRUE(rx.state() == ScanRxState::Idle);
  const LaserScan& got = sink.last;
  UGV_EXPECT_EQ(got.count, 682);
  UGV_EXPECT_EQ(got.first_step, 44);
  UGV_EXPECT_EQ(got.last_step, 725);
  UGV_EXPECT_EQ(got.cluster, 1);
  UGV_EXPECT_EQ(got.start_time_us, 1000000u);
  UGV_EXPECT_EQ(got.begin_rx_us, 5000u);
  UGV_EXPECT_EQ(got.end_rx_us, 39000u);
  int errors_seen = 0;
  for (int i = 0; i < 682; ++i) {
    const int sent = s.range_mm[i], back = got.range_mm[i];
    if (sent < 2048) {
      UGV_ASSERT_EQ(back, sent);
    } else {
      UGV_ASSERT_TRUE(back - sent >= -1 && back - sent <= 1);
    }
    if (sent < 20) ++errors_seen;
  }
  UGV_EXPECT_TRUE(errors_seen > 0);  // the error codes made it through
}

// Pacing: never more than `window` scan frames queued, and the reserve left free.
UGV_TEST(CanScanSender, WindowAndReserve) {
  LaserScan& s = g_scan;
  s = LaserScan{};
  test::room_scan(s);
  static Wire w;
  w.free = 0;
  static CanFrame storage[16];
  static CanTx tx(storage, CanPort{&w, &Wire::try_send}, "window.tx");
  static ScanSender sender(&tx, "window.sender");
  ScanSender::Config c;
  c.window = 6;
  c.reserve = 4;
  sender.configure(c);
  UGV_ASSERT_TRUE(sender.submit(s));
  UGV_EXPECT_FALSE(sender.submit(s));  // busy
  UGV_EXPECT_EQ(sender.scans_refused_busy(), 1u);
  uint16_t most = 0;
  for (uint32_t t = 0; t < 50; ++t) {
    w.free = t % 2 == 0 ? 1 : 0;
    sender.step(t);
    const uint16_t q = tx.queued_between(id::scan_begin, id::scan_end);
    if (q > most) most = q;
    UGV_ASSERT_TRUE(tx.free_slots() >= 4);
    tx.step(t);
  }
  UGV_EXPECT_EQ(most, 6);
  UGV_EXPECT_TRUE(sender.state() == ScanSenderState::Sending);
}

// The next begin waits until the previous scan's frames have left the queue: a
// begin (lower id) queued earlier would overtake them.
UGV_TEST(CanScanSender, NextScanWaitsForThePrevious) {
  LaserScan& s = g_scan;
  s = LaserScan{};
  s.first_step = 0;
  s.last_step = 13;
  s.count = 14;  // 21 bytes: 3 data frames
  static Wire w;
  w.free = 0;
  static CanFrame storage[16];
  static CanTx tx(storage, CanPort{&w, &Wire::try_send}, "next.tx");
  static ScanSender sender(&tx, "next.sender");
  UGV_ASSERT_TRUE(sender.submit(s));
  for (uint32_t t = 0; t < 3; ++t) {
    sender.step(t);
    tx.step(t);
  }
  UGV_EXPECT_TRUE(sender.state() == ScanSenderState::Idle);  // all 5 frames queued
  UGV_EXPECT_EQ(tx.queued(), 5);
  UGV_ASSERT_TRUE(sender.submit(s));
  sender.step(3);
  UGV_EXPECT_TRUE(sender.state() == ScanSenderState::Idle);  // waits: frames still queued
  w.free = 100;
  tx.step(3);
  sender.step(4);
  UGV_EXPECT_TRUE(sender.state() == ScanSenderState::Sending);
  UGV_EXPECT_EQ(sender.scans_sent(), 1u);
  UGV_EXPECT_EQ(sender.next_scan_id(), 2);
  static ScanSender fresh(&tx, "next.fresh");
  s.count = 13;  // does not match steps 0…13
  UGV_EXPECT_FALSE(fresh.submit(s));
  UGV_EXPECT_EQ(fresh.scans_refused_invalid(), 1u);
  UGV_EXPECT_EQ(fresh.scans_refused_busy(), 0u);
}

// A queue that never empties: the scan is abandoned after stall_ticks.
UGV_TEST(CanScanSender, AbortsWhenStuck) {
  LaserScan& s = g_scan;
  s = LaserScan{};
  test::room_scan(s);
  static Wire w;
  w.free = 0;
  static CanFrame storage[16];
  static CanTx tx(storage, CanPort{&w, &Wire::try_send}, "stuck.tx");
  static ScanSender sender(&tx, "stuck.sender");
  ScanSender::Config c;
  c.stall_ticks = 20;
  sender.configure(c);
  UGV_ASSERT_TRUE(sender.submit(s));
  uint32_t t = 0;
  for (; t < 100 && sender.scans_aborted() == 0; ++t) {
    sender.step(t);
    tx.step(t);
  }
  UGV_EXPECT_EQ(sender.scans_aborted(), 1u);
  UGV_EXPECT_TRUE(t >= 20 && t <= 23);
  UGV_EXPECT_EQ(tx.queued(), 0);  // begin and 7 data frames discarded
  UGV_EXPECT_EQ(tx.frames_dropped(), 8u);
  UGV_EXPECT_TRUE(sender.state() == ScanSenderState::Idle);
  UGV_EXPECT_FALSE(sender.busy());
}

namespace {
// The lender's side of a lease: its array holds the lent scan while `intact`.
struct Lender {
  bool intact = true;
  static bool check(void* self) { return static_cast<Lender*>(self)->intact; }
};

// Sends the scan in g_scan through `sender` into `w` (three mailboxes a tick),
// lent (its ranges packed as their frames are queued) or submitted (packed at
// once); `overwrite_after`: the lender reuses its array after that many ticks.
void send_with(ScanSender& sender, CanTx& tx, Wire& w, bool lend, Lender& lender, int overwrite_after = -1) {
  g_current = &w;
  if (lend) {
    UGV_ASSERT_TRUE(sender.lend(g_scan, ScanSender::Lease{&lender, &Lender::check}));
  } else {
    UGV_ASSERT_TRUE(sender.submit(g_scan));
  }
  for (int t = 0; t < 400; ++t) {
    if (t == overwrite_after) lender.intact = false;
    w.free = 3;
    sender.step(static_cast<uint32_t>(t));
    tx.step(static_cast<uint32_t>(t));
    if (!sender.busy() && tx.queued() == 0) break;
  }
}
}  // namespace

// A lent scan goes out in exactly the frames of the same scan submitted, and
// arrives whole, although its ranges are packed only as they are sent: the
// lender may change its array once the last data frame is queued.
UGV_TEST(CanScanSender, LentScanGivesTheFramesOfASubmittedOne) {
  static CanFrame storage[12];
  static CanTx tx(storage, CanPort{nullptr, &to_current}, "lend.tx");
  static ScanSender submitted(&tx, "lend.submitted");
  static ScanSender lent(&tx, "lend.lent");
  static Wire a, b;
  a = Wire{};
  b = Wire{};
  Lender lender;
  const uint16_t counts[] = {682, 14, 15, 1};
  for (uint16_t count : counts) {
    LaserScan& s = g_scan;
    s = LaserScan{};
    test::room_scan(s);
    s.last_step = static_cast<uint16_t>(s.first_step + count - 1);
    s.count = count;
    a.count = b.count = 0;
    send_with(submitted, tx, a, false, lender);
    send_with(lent, tx, b, true, lender);
    UGV_ASSERT_EQ(a.count, 2 + data_frame_count(count));
    UGV_ASSERT_EQ(b.count, a.count);
    for (int i = 0; i < a.count; ++i) {
      UGV_ASSERT_EQ(b.frames[i].id, a.frames[i].id);
      UGV_ASSERT_EQ(b.frames[i].dlc, a.frames[i].dlc);
      for (int k = 1; k < 8; ++k) UGV_ASSERT_EQ(b.frames[i].data[k], a.frames[i].data[k]);
    }
    static ScanReceiver rx("lend.rx");
    static Sink sink;
    rx.set_sink(&Sink::on, &sink);
    const int before = sink.scans;
    feed_all(rx, b);
    UGV_ASSERT_EQ(sink.scans, before + 1);
    for (uint16_t i = 0; i < count; ++i) UGV_ASSERT_EQ(sink.last.range_mm[i], decode_range(encode_range(s.range_mm[i])));
  }
  UGV_EXPECT_EQ(lent.scans_sent(), 4u);
  UGV_EXPECT_EQ(lent.scans_aborted(), 0u);
}

// Once the lender begins to overwrite its array, what is left of the lent scan
// is not sent: the scan is aborted, its queued frames discarded, and the
// receiver, which never gets its end frame, drops it whole; the next scan goes.
UGV_TEST(CanScanSender, LentScanOverwrittenIsAborted) {
  static CanFrame storage[12];
  static CanTx tx(storage, CanPort{nullptr, &to_current}, "overwrite.tx");
  static ScanSender sender(&tx, "overwrite.sender");
  static Wire w;
  w = Wire{};
  LaserScan& s = g_scan;
  s = LaserScan{};
  test::room_scan(s);
  Lender lender;
  send_with(sender, tx, w, true, lender, 10);
  UGV_EXPECT_EQ(sender.scans_aborted(), 1u);
  UGV_EXPECT_EQ(sender.scans_overwritten(), 1u);
  UGV_EXPECT_EQ(sender.scans_sent(), 0u);
  UGV_EXPECT_TRUE(sender.state() == ScanSenderState::Idle);
  UGV_EXPECT_TRUE(w.count > 1 && w.count < 149);  // begin and the first data frames left
  for (int i = 0; i < w.count; ++i) UGV_ASSERT_TRUE(w.frames[i].id != id::scan_end);
  static ScanReceiver rx("overwrite.rx");
  static Sink sink;
  rx.set_sink(&Sink::on, &sink);
  feed_all(rx, w);
  UGV_EXPECT_EQ(sink.scans, 0);
  // The next scan, lent while the array holds it, goes out whole.
  lender.intact = true;
  w = Wire{};
  send_with(sender, tx, w, true, lender);
  UGV_EXPECT_EQ(sender.scans_sent(), 1u);
  UGV_EXPECT_EQ(w.count, 149);
  feed_all(rx, w);
  UGV_EXPECT_EQ(sink.scans, 1);
  // A lease without its check is no lease.
  UGV_EXPECT_FALSE(sender.lend(s, ScanSender::Lease{}));
}

namespace {
// A 14-range scan: begin, 3 data frames (8, 8, 7 bytes), end — 5 frames.
void short_scan_frames(Wire& w) {
  LaserScan& s = g_scan;
  s = LaserScan{};
  s.first_step = 0;
  s.last_step = 13;
  s.count = 14;
  for (int i = 0; i < 14; ++i) s.range_mm[i] = static_cast<uint16_t>(100 * i + 7);
  w = Wire{};
  send_scan(s, w);
}
}  // namespace

UGV_TEST(CanScanReceiver, DropsForEachReason) {
  Wire& w = g_wire;
  short_scan_frames(w);
  UGV_ASSERT_EQ(w.count, 5);
  static ScanReceiver rx("drops.rx");
  static Sink sink;
  rx.set_sink(&Sink::on, &sink);

  feed_all(rx, w, 2);  // second data frame lost
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::missing_index), 1u);
  UGV_EXPECT_TRUE(rx.state() == ScanRxState::Idle);
  UGV_EXPECT_EQ(rx.orphan_frames(), 1u);  // the end, after the scan was dropped

  feed_all(rx, w, 3);  // last data frame lost: the end comes early
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::missing_index), 2u);

  CanFrame bad = w.frames[2];
  bad.data[3] ^= 0x10;  // one range bit: only the CRC can tell
  rx.feed(w.frames[0]);
  rx.feed(w.frames[1]);
  rx.feed(bad);
  rx.feed(w.frames[3]);
  rx.feed(w.frames[4]);
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::bad_crc), 1u);

  CanFrame end = w.frames[4];
  pack_raw(end, scan_end::count, 15);
  for (int i = 0; i < 4; ++i) rx.feed(w.frames[i]);
  rx.feed(end);
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::wrong_count), 1u);

  for (int i = 0; i < 4; ++i) rx.feed(w.frames[i]);
  rx.feed(w.frames[3]);  // one data frame more than the begin announced
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::wrong_count), 2u);

  CanFrame foreign = w.frames[2];
  foreign.data[0] = static_cast<uint8_t>(foreign.data[0] ^ 0x01);  // scan id nibble
  rx.feed(w.frames[0]);
  rx.feed(w.frames[1]);
  rx.feed(foreign);
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::other_scan), 1u);

  end = w.frames[4];
  pack_raw(end, scan_end::scan_id, unpack_raw(end, scan_end::scan_id) ^ 0x10);  // same low nibble
  for (int i = 0; i < 4; ++i) rx.feed(w.frames[i]);
  rx.feed(end);
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::other_scan), 2u);

  CanFrame shorter = w.frames[1];
  shorter.dlc = 7;
  rx.feed(w.frames[0]);
  rx.feed(shorter);
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::malformed), 1u);
  end = w.frames[4];
  end.dlc = 8;
  for (int i = 0; i < 4; ++i) rx.feed(w.frames[i]);
  rx.feed(end);
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::malformed), 2u);

  UGV_EXPECT_EQ(sink.scans, 0);
  feed_all(rx, w);
  UGV_EXPECT_EQ(sink.scans, 1);
  UGV_EXPECT_EQ(sink.last.range_mm[13], 1307);
  UGV_EXPECT_EQ(rx.scans_delivered(), 1u);
  UGV_EXPECT_EQ(rx.scans_dropped(), 9u);
}

// A begin while a scan is open drops that scan and opens the new one.
UGV_TEST(CanScanReceiver, BeginWhileOpenRestarts) {
  Wire& w = g_wire;
  short_scan_frames(w);
  static ScanReceiver rx("restart.rx");
  static Sink sink;
  rx.set_sink(&Sink::on, &sink);
  rx.feed(w.frames[0]);
  rx.feed(w.frames[1]);
  feed_all(rx, w);  // begin again: restart, then the whole scan
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::begin_while_open), 1u);
  UGV_EXPECT_EQ(sink.scans, 1);
  // A begin that describes no valid scan, while one is open: both are dropped.
  CanFrame bad = w.frames[0];
  pack_raw(bad, scan_begin::last_step, 10);
  pack_raw(bad, scan_begin::first_step, 11);
  rx.feed(w.frames[0]);
  rx.feed(bad);
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::begin_while_open), 2u);
  UGV_EXPECT_EQ(rx.malformed_begins(), 1u);
  UGV_EXPECT_TRUE(rx.state() == ScanRxState::Idle);
  rx.feed(bad);  // and while idle: counted, nothing opened
  UGV_EXPECT_EQ(rx.malformed_begins(), 2u);
  UGV_EXPECT_TRUE(rx.state() == ScanRxState::Idle);
  CanFrame other;
  other.id = id::gps_position;
  rx.feed(other);  // not a scan frame: ignored
  UGV_EXPECT_EQ(rx.orphan_frames(), 0u);
}

// An open scan that stops arriving is dropped after timeout_ticks of its slot.
UGV_TEST(CanScanReceiver, TimesOut) {
  Wire& w = g_wire;
  short_scan_frames(w);
  static ScanReceiver rx("timeout.rx");
  rx.set_timeout(50);
  rx.release(rt::Release{1000, 1, 0});
  rx.feed(w.frames[0]);
  rx.feed(w.frames[1]);
  rx.release(rt::Release{1049, 1, 0});
  UGV_EXPECT_TRUE(rx.state() == ScanRxState::Receiving);
  rx.release(rt::Release{1050, 1, 0});
  UGV_EXPECT_TRUE(rx.state() == ScanRxState::Idle);
  UGV_EXPECT_EQ(rx.dropped(ScanDrop::timeout), 1u);
}

// Frames reach the receiver through CanRx (attach) or its own inbox.
UGV_TEST(CanScanReceiver, ThroughCanRx) {
  Wire& w = g_wire;
  short_scan_frames(w);
  static CanRx can_rx("attach.can_rx");
  static ScanReceiver rx("attach.rx");
  static Sink sink;
  rx.set_sink(&Sink::on, &sink);
  UGV_ASSERT_TRUE(rx.attach(can_rx));
  for (int i = 0; i < w.count; ++i) can_rx.feed(w.frames[i]);
  UGV_EXPECT_EQ(sink.scans, 1);
  UGV_EXPECT_EQ(can_rx.frames_unhandled(), 0u);
}

// Scans of every length from 1 to 30 ranges and a few long ones, odd and even:
// the triplets of the stream split across frames at every phase, and an odd
// count's last code shares its two bytes with the pad bits.
UGV_TEST(CanScanReceiver, RoundTripOfEveryShortLength) {
  static ScanReceiver rx("scan_test.lengths");
  static Sink sink;
  rx.set_sink(&Sink::on, &sink);
  const uint16_t long_counts[] = {341, 681, 682, 683};
  for (int c = 1; c <= 34; ++c) {
    const uint16_t count = c <= 30 ? static_cast<uint16_t>(c) : long_counts[c - 31];
    LaserScan& s = g_scan;
    s = LaserScan{};
    s.first_step = 0;
    s.last_step = static_cast<uint16_t>(count - 1);
    s.cluster = 1;
    s.count = count;
    s.start_time_us = 1000u * static_cast<uint32_t>(c);
    // Exact codes (below the knee) that differ in every nibble position.
    for (uint16_t i = 0; i < count; ++i) s.range_mm[i] = static_cast<uint16_t>((i * 1237u + 20u * c) % 2048u);
    Wire& w = g_wire;
    w = Wire{};
    send_scan(s, w);
    UGV_ASSERT_EQ(w.count, 2 + data_frame_count(count));
    const int before = sink.scans;
    feed_all(rx, w);
    UGV_ASSERT_EQ(sink.scans, before + 1);
    UGV_ASSERT_EQ(sink.last.count, count);
    for (uint16_t i = 0; i < count; ++i) UGV_ASSERT_EQ(sink.last.range_mm[i], s.range_mm[i]);
  }
}
