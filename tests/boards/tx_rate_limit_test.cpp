// A node's transmit side held to 500 kbit/s: about four 8-byte frames a
// millisecond, no burst after silence beyond one tick and one frame.
#include "boards/host/tx_rate_limit.hpp"

#include <gtest/gtest.h>

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

using ugv::boards::host::TxRateLimit;
namespace can = ugv::can;

TEST(TxRateLimit, FramesPerTickAtFiveHundredKilobits) {
  TxRateLimit limit(500000, 1000);
  const can::CanFrame f = can::make_frame(can::message(can::id::scan_data));  // all zero: the most stuff bits
  const uint32_t bits = can::bus_bits(f);
  ASSERT_GT(bits, 111u);
  // A fresh limit holds one tick and one frame of credit.
  int sent = 0;
  while (limit.take(f)) ++sent;
  EXPECT_EQ(sent, static_cast<int>((500 + can::worst_case_bus_bits(8)) / bits));
  EXPECT_EQ(limit.refused(), 1u);
  // Then 500 bits a tick, on average.
  int over_100_ticks = 0;
  for (int t = 0; t < 100; ++t) {
    limit.tick();
    while (limit.take(f)) ++over_100_ticks;
  }
  EXPECT_NEAR(over_100_ticks, 50000.0 / bits, 1.0);
  // Silence saves no more than the cap.
  for (int t = 0; t < 1000; ++t) limit.tick();
  sent = 0;
  while (limit.take(f)) ++sent;
  EXPECT_EQ(sent, static_cast<int>((500 + can::worst_case_bus_bits(8)) / bits));
  // A frame the interface refused gives its bits back.
  limit.tick();
  ASSERT_TRUE(limit.take(f));
  limit.give_back(f);
  EXPECT_TRUE(limit.take(f));
}

TEST(TxRateLimit, ZeroIsNoLimit) {
  TxRateLimit limit(0, 1000);
  const can::CanFrame f = can::make_frame(can::message(can::id::scan_data));
  for (int i = 0; i < 10000; ++i) ASSERT_TRUE(limit.take(f));
  EXPECT_EQ(limit.refused(), 0u);
}
