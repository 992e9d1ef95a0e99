// The exact tick at which each written value becomes visible to its reader.
#include "runtime/rate_transition.hpp"

#include "tests/portable/ugv_test.hpp"
#include "tests/runtime/test_machines.hpp"

using namespace ugv::rt;
using test::Probe;

namespace {

Probe a_fast{"fast_writer"}, a_slow{"slow_reader"};
constexpr SlotDecl kFastToSlow[] = {
    {"fast", 1, 0, 100, {&a_fast}},
    {"slow", 10, 3, 100, {&a_slow}},
};
static_assert(valid_schedule(kFastToSlow));

Probe b_fast{"fast_reader"}, b_slow{"slow_writer"};
constexpr SlotDecl kSlowToFast[] = {
    {"fast", 1, 0, 100, {&b_fast}},
    {"slow", 10, 3, 100, {&b_slow}},
};

Probe c_mid{"mid"}, c_slow{"slow"};
constexpr SlotDecl kPhased[] = {
    {"mid", 10, 3, 100, {&c_mid}},
    {"slow", 100, 57, 100, {&c_slow}},
};

template <size_t N>
void run(const SlotDecl (&table)[N], uint32_t ticks) {
  Scheduler<N> s{table};
  s.start(0);
  for (uint32_t t = 0; t < ticks; ++t) s.run_tick(t);
}

}  // namespace

UGV_TEST(RateTransition, FastToSlowHoldsTheValueOfTheReleaseTick) {
  RateTransition<uint32_t> channel{kFastToSlow[0], kFastToSlow[1], 7777u};
  UGV_EXPECT_EQ(channel.delay_ticks(), 0u);
  a_fast.reset();
  a_slow.reset();
  a_fast.writes = &channel;
  a_slow.reads = &channel;
  run(kFastToSlow, 60);
  a_fast.writes = nullptr;
  a_slow.reads = nullptr;
  UGV_ASSERT_EQ(a_slow.count, 6);
  for (int k = 0; k < 6; ++k) {
    const uint32_t tick = 3u + 10u * k;
    UGV_EXPECT_EQ(a_slow.ticks[k], tick);
    UGV_EXPECT_EQ(a_slow.seen_value[k], tick);     // written at the same tick, earlier slot
    UGV_EXPECT_EQ(a_slow.seen_seq[k], tick + 1u);  // writes at 0..tick
  }
}

UGV_TEST(RateTransition, SlowToFastIsDelayedOneSlowPeriod) {
  RateTransition<uint32_t> channel{kSlowToFast[1], kSlowToFast[0], 7777u};
  UGV_EXPECT_EQ(channel.delay_ticks(), 10u);
  b_fast.reset();
  b_slow.reset();
  b_slow.writes = &channel;
  b_fast.reads = &channel;
  run(kSlowToFast, 50);
  b_slow.writes = nullptr;
  b_fast.reads = nullptr;
  UGV_ASSERT_EQ(b_fast.count, 50);
  for (uint32_t t = 0; t < 50; ++t) {
    // Written at 3, 13, 23, 33, 43; each visible from the next slow release.
    uint32_t value = 7777u, seq = 0;
    if (t >= 13) {
      seq = (t - 13) / 10 + 1;
      value = 3 + 10 * (seq - 1);
    }
    UGV_EXPECT_EQ(b_fast.seen_value[t], value);
    UGV_EXPECT_EQ(b_fast.seen_seq[t], seq);
  }
  // The switch happens exactly at the slow release, before the slow slot runs.
  UGV_EXPECT_EQ(b_fast.seen_value[12], 7777u);
  UGV_EXPECT_EQ(b_fast.seen_value[13], 3u);
  UGV_EXPECT_EQ(b_fast.seen_value[22], 3u);
  UGV_EXPECT_EQ(b_fast.seen_value[23], 13u);
}

UGV_TEST(RateTransition, PhasedTenToOneHundredAndBack) {
  // mid (10, phase 3) writes its tick; slow (100, phase 57) reads: zero-order hold.
  RateTransition<uint32_t> up{kPhased[0], kPhased[1]};
  // slow writes its tick; mid reads: unit delay of 100 ticks.
  RateTransition<uint32_t> down{kPhased[1], kPhased[0]};
  c_mid.reset();
  c_slow.reset();
  c_mid.writes = &up;
  c_slow.reads = &up;
  c_slow.writes = &down;
  c_mid.reads = &down;
  run(kPhased, 400);
  c_mid.writes = c_mid.reads = c_slow.writes = c_slow.reads = nullptr;

  UGV_ASSERT_EQ(c_slow.count, 4);  // 57, 157, 257, 357
  for (int k = 0; k < 4; ++k) {
    UGV_EXPECT_EQ(c_slow.ticks[k], 57u + 100u * k);
    UGV_EXPECT_EQ(c_slow.seen_value[k], 53u + 100u * k);  // mid's last write, at 53 + 100k
    UGV_EXPECT_EQ(c_slow.seen_seq[k], 6u + 10u * k);      // writes at 3, 13, ..., 53 + 100k
  }
  UGV_ASSERT_EQ(c_mid.count, 40);  // 3, 13, ..., 393
  for (int k = 0; k < 40; ++k) {
    const uint32_t t = 3u + 10u * k;
    // slow writes at 57 + 100j, visible from 157 + 100j: first seen at 163.
    uint32_t seq = t < 157 ? 0 : (t - 157) / 100 + 1;
    UGV_EXPECT_EQ(c_mid.seen_seq[k], seq);
    UGV_EXPECT_EQ(c_mid.seen_value[k], seq == 0 ? 0u : 57u + 100u * (seq - 1));
  }
  UGV_EXPECT_EQ(c_mid.seen_seq[15], 0u);   // tick 153
  UGV_EXPECT_EQ(c_mid.seen_seq[16], 1u);   // tick 163
  UGV_EXPECT_EQ(c_mid.seen_value[25], 57u);   // tick 253: v157 not visible before 257
  UGV_EXPECT_EQ(c_mid.seen_value[26], 157u);  // tick 263
}

UGV_TEST(RateTransition, ReaderNeverSeesTheBufferBeingWritten) {
  struct Pair {
    uint32_t a, b;
  };
  RateTransition<Pair> channel{kSlowToFast[1], kSlowToFast[0], Pair{0, 0}};
  channel.write(3, Pair{1, 1});
  const Pair& seen = channel.read(4).value;
  channel.write(4, Pair{2, 2});  // overwrites the pending value, not the visible one
  UGV_EXPECT_EQ(seen.a, 0u);
  UGV_EXPECT_EQ(channel.read(13).value.a, 0u);  // the write at 4 is visible from 14
  UGV_EXPECT_EQ(channel.read(14).value.b, 2u);
  UGV_EXPECT_EQ(channel.read(14).seq, 2u);
}

UGV_TEST(RateTransition, InPlaceWriteIsInvisibleUntilCommitted) {
  struct Big {
    uint16_t v[64];
  };
  RateTransition<Big> rt{kSlowToFast[1], kSlowToFast[0]};  // slow writer: unit delay 10
  Big& b = rt.begin_write(3);
  for (uint16_t i = 0; i < 64; ++i) b.v[i] = static_cast<uint16_t>(i + 1);
  UGV_EXPECT_EQ(rt.read(3).seq, 0u);
  UGV_EXPECT_EQ(rt.read(20).seq, 0u);  // not committed: never visible
  rt.commit(23);
  UGV_EXPECT_EQ(rt.read(32).seq, 0u);
  UGV_EXPECT_EQ(rt.read(33).seq, 1u);
  UGV_EXPECT_EQ(rt.read(33).value.v[63], 64u);
  UGV_EXPECT_EQ(rt.read(33).written_tick, 23u);
  // Filling the next one leaves the visible one whole.
  Big& next = rt.begin_write(33);
  next.v[63] = 7;
  UGV_EXPECT_EQ(rt.read(40).value.v[63], 64u);
  rt.commit(33);
  UGV_EXPECT_EQ(rt.read(43).value.v[63], 7u);
  UGV_EXPECT_EQ(rt.read(43).seq, 2u);
}
