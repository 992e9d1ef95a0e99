#include "runtime/ring.hpp"

#include "tests/portable/ugv_test.hpp"

using namespace ugv::rt;

UGV_TEST(Ring, FifoOrderAndCapacity) {
  Ring<uint16_t, 8> r;
  UGV_EXPECT_TRUE(r.empty());
  for (uint16_t i = 0; i < 8; ++i) UGV_EXPECT_TRUE(r.push(i));
  UGV_EXPECT_EQ(r.size(), 8u);
  uint16_t v = 0;
  for (uint16_t i = 0; i < 8; ++i) {
    UGV_ASSERT_TRUE(r.pop(v));
    UGV_EXPECT_EQ(v, i);
  }
  UGV_EXPECT_FALSE(r.pop(v));
}

UGV_TEST(Ring, FullRingRefusesAndCountsNeverOverwrites) {
  Ring<uint8_t, 4> r;
  for (uint8_t i = 1; i <= 4; ++i) r.push(i);
  UGV_EXPECT_FALSE(r.push(99));
  UGV_EXPECT_FALSE(r.push(98));
  UGV_EXPECT_EQ(r.overflows(), 2u);
  uint8_t v = 0;
  for (uint8_t i = 1; i <= 4; ++i) {
    r.pop(v);
    UGV_EXPECT_EQ(v, i);  // the oldest items survived
  }
  UGV_EXPECT_TRUE(r.push(5));
  r.pop(v);
  UGV_EXPECT_EQ(v, 5);
}

UGV_TEST(Ring, IndicesWrapManyTimes) {
  Ring<uint32_t, 16> r;
  uint32_t next_out = 0, v = 0;
  for (uint32_t i = 0; i < 10000; ++i) {
    r.push(i);
    if (i % 3 != 0) {
      r.pop(v);
      UGV_EXPECT_EQ(v, next_out++);
    }
    if (r.size() == 16) {
      while (r.pop(v)) UGV_EXPECT_EQ(v, next_out++);
    }
  }
  while (r.pop(v)) UGV_EXPECT_EQ(v, next_out++);
  UGV_EXPECT_EQ(next_out, 10000u);
  UGV_EXPECT_EQ(r.overflows(), 0u);
}

UGV_TEST(Ring, PeekShowsTheOldestContiguousRunAndDropTakesIt) {
  Ring<uint8_t, 8> r;
  const uint8_t* p = nullptr;
  UGV_EXPECT_EQ(r.peek(p), 0u);
  for (uint8_t i = 0; i < 6; ++i) r.push(i);
  UGV_ASSERT_EQ(r.peek(p), 6u);
  UGV_EXPECT_EQ(p[0], 0);
  UGV_EXPECT_EQ(p[5], 5);
  r.drop(5);
  UGV_EXPECT_EQ(r.size(), 1u);
  for (uint8_t i = 6; i < 13; ++i) UGV_EXPECT_TRUE(r.push(i));  // 5..12: wraps the storage
  UGV_EXPECT_FALSE(r.push(13));
  // The run ends at the storage's end (slots 5, 6, 7), the rest follows from slot 0.
  UGV_ASSERT_EQ(r.peek(p), 3u);
  UGV_EXPECT_EQ(p[0], 5);
  UGV_EXPECT_EQ(p[2], 7);
  r.drop(3);
  UGV_ASSERT_EQ(r.peek(p), 5u);
  UGV_EXPECT_EQ(p[0], 8);
  UGV_EXPECT_EQ(p[4], 12);
  r.drop(2);
  uint8_t v = 0;
  UGV_ASSERT_TRUE(r.pop(v));
  UGV_EXPECT_EQ(v, 10);  // pop and drop take from the same end
  UGV_EXPECT_EQ(r.size(), 2u);
}

UGV_TEST(Ring, PushRunTakesWhatFitsAcrossTheWrapAndCountsTheRest) {
  Ring<uint8_t, 8> r;
  uint8_t v = 0;
  for (uint8_t i = 0; i < 5; ++i) r.push(i);
  for (uint8_t i = 0; i < 5; ++i) r.pop(v);  // the next item goes to slot 5
  const uint8_t run[10] = {10, 11, 12, 13, 14, 15, 16, 17, 18, 19};
  UGV_EXPECT_EQ(r.push_run(run, 3), 3u);
  UGV_EXPECT_EQ(r.push_run(run + 3, 7), 5u);  // 8 fit in all; 18 and 19 refused
  UGV_EXPECT_EQ(r.overflows(), 2u);
  UGV_EXPECT_EQ(r.size(), 8u);
  for (uint8_t i = 10; i < 18; ++i) {
    UGV_ASSERT_TRUE(r.pop(v));
    UGV_EXPECT_EQ(v, i);
  }
  UGV_EXPECT_FALSE(r.pop(v));
  UGV_EXPECT_EQ(r.push_run(run, 0), 0u);
  UGV_EXPECT_EQ(r.overflows(), 2u);
}
