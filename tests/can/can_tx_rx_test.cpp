// CanTx (priority queue, drop policy, mailboxes, stall) and CanRx (filters, dispatch,
// counters, silence).
#include "machines/can/can_rx.hpp"
#include "machines/can/can_tx.hpp"
#include "runtime/ring.hpp"
#include "tests/portable/ugv_test.hpp"

using namespace ugv;
using namespace ugv::can;

namespace {

// A board with `free` transmit mailboxes that records what it was given.
struct FakeBoard {
  CanFrame sent[64];
  int count = 0;
  int free = 1000;
  static bool try_send(void* self, const CanFrame& f) {
    auto* b = static_cast<FakeBoard*>(self);
    if (b->free == 0 || b->count == 64) return false;
    --b->free;
    b->sent[b->count++] = f;
    return true;
  }
  CanPort port() { return CanPort{this, &FakeBoard::try_send}; }
};

CanFrame frame(uint16_t id, uint8_t tag) {
  CanFrame f;
  f.id = id;
  f.dlc = 1;
  f.data[0] = tag;
  return f;
}

}  // namespace

UGV_TEST(CanTx, LowestIdFirstAndFifoAmongEquals) {
  FakeBoard board;
  CanFrame storage[8];
  CanTx tx(storage, board.port());
  UGV_EXPECT_TRUE(tx.send(frame(0x300, 1)) == SendResult::queued);
  UGV_EXPECT_TRUE(tx.send(frame(0x100, 2)) == SendResult::queued);
  UGV_EXPECT_TRUE(tx.send(frame(0x200, 3)) == SendResult::queued);
  UGV_EXPECT_TRUE(tx.send(frame(0x100, 4)) == SendResult::queued);
  UGV_EXPECT_TRUE(tx.send(frame(0x300, 5)) == SendResult::queued);
  UGV_EXPECT_EQ(tx.queued(), 5);
  UGV_EXPECT_EQ(tx.head()->data[0], 2);
  UGV_EXPECT_EQ(tx.queued_between(0x200, 0x300), 3);
  tx.step(0);
  UGV_ASSERT_EQ(board.count, 5);
  const uint8_t order[5] = {2, 4, 3, 1, 5};
  for (int i = 0; i < 5; ++i) UGV_EXPECT_EQ(board.sent[i].data[0], order[i]);
  UGV_EXPECT_EQ(tx.frames_sent(), 5u);
  UGV_EXPECT_TRUE(tx.state() == TxState::Idle);
}

// Full queue: the frame of lowest priority goes — highest id, newest among equals —
// and never an incoming frame that is more urgent than it.
UGV_TEST(CanTx, FullQueueDropsTheLeastUrgent) {
  FakeBoard board;
  CanFrame storage[4];
  CanTx tx(storage, board.port());
  tx.send(frame(0x300, 1));
  tx.send(frame(0x300, 2));
  tx.send(frame(0x200, 3));
  tx.send(frame(0x100, 4));
  UGV_EXPECT_EQ(tx.free_slots(), 0);
  UGV_EXPECT_TRUE(tx.send(frame(0x400, 5)) == SendResult::dropped);  // less urgent than all
  UGV_EXPECT_TRUE(tx.send(frame(0x300, 6)) == SendResult::dropped);  // newest among equals
  UGV_EXPECT_TRUE(tx.send(frame(0x150, 7)) == SendResult::queued_displacing);  // evicts tag 2
  UGV_EXPECT_TRUE(tx.send(frame(0x010, 8)) == SendResult::queued_displacing);  // evicts tag 1
  UGV_EXPECT_EQ(tx.frames_dropped(), 4u);
  UGV_EXPECT_EQ(tx.queued(), 4);
  tx.step(0);
  UGV_ASSERT_EQ(board.count, 4);
  const uint8_t order[4] = {8, 4, 7, 3};
  for (int i = 0; i < 4; ++i) UGV_EXPECT_EQ(board.sent[i].data[0], order[i]);
}

UGV_TEST(CanTx, RefusesInvalidFramesAndZeroCapacity) {
  FakeBoard board;
  CanFrame storage[2];
  CanTx tx(storage, board.port());
  CanFrame f = frame(0x800, 1);
  UGV_EXPECT_TRUE(tx.send(f) == SendResult::invalid);
  f = frame(0x100, 1);
  f.dlc = 9;
  UGV_EXPECT_TRUE(tx.send(f) == SendResult::invalid);
  UGV_EXPECT_EQ(tx.frames_invalid(), 2u);
  UGV_EXPECT_EQ(tx.queued(), 0);
  CanTx none(nullptr, 0, board.port(), "none");
  UGV_EXPECT_TRUE(none.send(frame(0x100, 1)) == SendResult::dropped);
  UGV_EXPECT_EQ(none.frames_dropped(), 1u);
}

// Three mailboxes, freed between releases as the frames go out.
UGV_TEST(CanTx, FeedsMailboxesAcrossReleases) {
  FakeBoard board;
  board.free = 3;
  CanFrame storage[8];
  CanTx tx(storage, board.port());
  for (uint8_t i = 0; i < 5; ++i) tx.send(frame(static_cast<uint16_t>(0x100 + i), i));
  tx.step(0);
  UGV_EXPECT_EQ(board.count, 3);
  UGV_EXPECT_EQ(tx.queued(), 2);
  UGV_EXPECT_TRUE(tx.state() == TxState::Sending);  // backlog
  board.free = 3;
  tx.step(1);
  UGV_EXPECT_EQ(board.count, 5);
  UGV_EXPECT_TRUE(tx.state() == TxState::Idle);  // drained
  UGV_EXPECT_EQ(board.sent[4].data[0], 4);
}

// No mailbox frees up (no ACK, bus-off): Stalled after the limit; it resumes when a
// frame leaves, and goes straight back to Idle when everything leaves at once.
UGV_TEST(CanTx, StallsResumesRecovers) {
  FakeBoard board;
  board.free = 0;
  CanFrame storage[8];
  CanTx tx(storage, board.port());
  tx.set_stall_limit(5);
  tx.send(frame(0x100, 1));
  tx.send(frame(0x101, 2));
  tx.send(frame(0x102, 3));
  tx.step(0);  // blocked 1 → backlog
  UGV_EXPECT_TRUE(tx.state() == TxState::Sending);
  for (uint32_t t = 1; t < 4; ++t) tx.step(t);  // blocked 4
  UGV_EXPECT_TRUE(tx.state() == TxState::Sending);
  tx.step(4);  // blocked 5
  UGV_EXPECT_TRUE(tx.state() == TxState::Stalled);
  UGV_EXPECT_EQ(tx.stalls(), 1u);
  board.free = 1;
  tx.step(5);
  UGV_EXPECT_TRUE(tx.state() == TxState::Sending);  // resume
  board.free = 0;
  for (uint32_t t = 6; t < 11; ++t) tx.step(t);
  UGV_EXPECT_TRUE(tx.state() == TxState::Stalled);
  UGV_EXPECT_EQ(tx.stalls(), 2u);
  board.free = 10;
  tx.step(11);
  UGV_EXPECT_TRUE(tx.state() == TxState::Idle);  // recover
  UGV_EXPECT_EQ(board.count, 3);
  UGV_EXPECT_TRUE(tx.head() == nullptr);
}

namespace {
struct Recorder {
  uint16_t ids[32];
  int count = 0;
  static void on(void* self, const CanFrame& f) {
    auto* r = static_cast<Recorder*>(self);
    if (r->count < 32) r->ids[r->count++] = f.id;
  }
};
}  // namespace

UGV_TEST(CanRx, DispatchesByIdAndCounts) {
  CanRx rx;
  Recorder heading, scan, all;
  UGV_EXPECT_TRUE(rx.add_handler(0x100, CanRx::kExactId, &Recorder::on, &heading));
  UGV_EXPECT_TRUE(rx.add_handler(0x300, 0x7FC, &Recorder::on, &scan));  // 0x300…0x303
  UGV_EXPECT_TRUE(rx.add_handler(0, 0, &Recorder::on, &all));
  rx.feed(frame(0x100, 0));
  rx.feed(frame(0x301, 0));
  rx.feed(frame(0x302, 0));
  rx.feed(frame(0x304, 0));
  UGV_EXPECT_EQ(heading.count, 1);
  UGV_EXPECT_EQ(scan.count, 2);
  UGV_EXPECT_EQ(scan.ids[1], 0x302);
  UGV_EXPECT_EQ(all.count, 4);
  UGV_EXPECT_EQ(rx.frames_accepted(), 4u);
  UGV_EXPECT_EQ(rx.frames_unhandled(), 0u);
  UGV_EXPECT_FALSE(rx.add_handler(0x100, 0x7FF, nullptr, nullptr));
}

UGV_TEST(CanRx, AcceptanceFiltersAsHardwareHasThem) {
  CanRx rx;
  Recorder r;
  rx.add_handler(0x100, CanRx::kExactId, &Recorder::on, &r);
  UGV_EXPECT_TRUE(rx.passes(0x555));  // no filter: everything passes
  UGV_EXPECT_TRUE(rx.add_filter(0x100, 0x700));  // 0x100…0x1FF
  UGV_EXPECT_TRUE(rx.add_filter(0x012, 0x7FF));  // exactly 0x012
  UGV_EXPECT_TRUE(rx.passes(0x1AB));
  UGV_EXPECT_TRUE(rx.passes(0x012));
  UGV_EXPECT_FALSE(rx.passes(0x013));
  UGV_EXPECT_FALSE(rx.passes(0x200));
  rx.feed(frame(0x100, 0));  // accepted, handled
  rx.feed(frame(0x1AB, 0));  // accepted, no handler
  rx.feed(frame(0x200, 0));  // filtered
  CanFrame bad = frame(0x100, 0);
  bad.dlc = 9;
  rx.feed(bad);  // malformed: never dispatched
  UGV_EXPECT_EQ(r.count, 1);
  UGV_EXPECT_EQ(rx.frames_accepted(), 2u);
  UGV_EXPECT_EQ(rx.frames_unhandled(), 1u);
  UGV_EXPECT_EQ(rx.frames_filtered(), 1u);
  UGV_EXPECT_EQ(rx.frames_malformed(), 1u);
  UGV_EXPECT_EQ(rx.filter_count(), 2);
  UGV_EXPECT_EQ(rx.filter(0).mask, 0x700);
  for (int i = 2; i < CanRx::kMaxFilters; ++i) UGV_EXPECT_TRUE(rx.add_filter(0x7FF, 0x7FF));
  UGV_EXPECT_FALSE(rx.add_filter(0x7FF, 0x7FF));
}

// Runs of one id take the answer learned from its first frame; a filter or a
// handler added between two frames of the run applies from the next frame.
UGV_TEST(CanRx, ARunOfOneIdSeesHandlersAndFiltersAddedDuringIt) {
  CanRx rx;
  Recorder first, second;
  rx.add_handler(0x301, CanRx::kExactId, &Recorder::on, &first);
  rx.feed(frame(0x301, 0));
  rx.feed(frame(0x301, 0));
  rx.add_handler(0x300, 0x7FC, &Recorder::on, &second);
  rx.feed(frame(0x301, 0));
  UGV_EXPECT_EQ(first.count, 3);
  UGV_EXPECT_EQ(second.count, 1);
  rx.feed(frame(0x302, 0));  // another id: only the second route
  rx.feed(frame(0x301, 0));  // and back
  UGV_EXPECT_EQ(first.count, 4);
  UGV_EXPECT_EQ(second.count, 3);
  rx.add_filter(0x100, 0x7FF);  // from now only 0x100 passes
  rx.feed(frame(0x301, 0));
  UGV_EXPECT_EQ(first.count, 4);
  UGV_EXPECT_EQ(rx.frames_filtered(), 1u);
  UGV_EXPECT_EQ(rx.frames_accepted(), 5u);
  // Sixteen routes of one id: every one of them called for every frame.
  CanRx many;
  Recorder each[CanRx::kMaxHandlers];
  for (auto& r : each) UGV_EXPECT_TRUE(many.add_handler(0x123, CanRx::kExactId, &Recorder::on, &r));
  many.feed(frame(0x123, 0));
  many.feed(frame(0x123, 0));
  for (auto& r : each) UGV_EXPECT_EQ(r.count, 2);
}

// Drained from a ring under a budget; silent after `silence_limit` ticks without a frame.
UGV_TEST(CanRx, InboxBudgetAndSilence) {
  static rt::Ring<CanFrame, 8> ring;
  CanRx rx;
  Recorder r;
  rx.add_handler(0, 0, &Recorder::on, &r);
  rx.set_inbox(&ring, 2);
  rx.set_silence_limit(10);
  for (uint8_t i = 0; i < 3; ++i) ring.push(frame(0x100, i));
  rx.release(rt::Release{100, 1, 0});
  UGV_EXPECT_EQ(r.count, 2);  // budget
  UGV_EXPECT_TRUE(rx.state() == RxState::Receiving);
  rx.release(rt::Release{101, 1, 0});
  UGV_EXPECT_EQ(r.count, 3);
  UGV_EXPECT_EQ(rx.last_frame_tick(), 101u);
  rx.release(rt::Release{110, 1, 0});
  UGV_EXPECT_TRUE(rx.state() == RxState::Receiving);  // 9 ticks of silence
  rx.release(rt::Release{111, 1, 0});
  UGV_EXPECT_TRUE(rx.state() == RxState::Silent);
  ring.push(frame(0x555, 0));  // filtered or not, a frame means the bus is alive
  rx.add_filter(0x100, 0x7FF);
  rx.release(rt::Release{112, 1, 0});
  UGV_EXPECT_TRUE(rx.state() == RxState::Receiving);
  UGV_EXPECT_EQ(rx.frames_filtered(), 1u);
}
