#include "boards/host/host_board.hpp"

#include <gtest/gtest.h>
#include <time.h>

using namespace ugv::boards::host;

TEST(HostBoard, MonotonicClockAdvances) {
  const uint64_t a = monotonic_ns();
  const uint64_t b = monotonic_ns();
  EXPECT_GE(b, a);
}

TEST(HostBoard, PacerRunsEveryTickInOrderAndReportsLateness) {
  std::vector<std::pair<uint32_t, uint32_t>> seen;
  const auto report = run_realtime(10, 30, 1000, [&](uint32_t tick, uint32_t now) {
    seen.emplace_back(tick, now);
    if (tick == 15) {
      timespec ts{0, 5000000};  // 5 ms stall: the next ticks are processed late
      nanosleep(&ts, nullptr);
    }
  });
  ASSERT_EQ(seen.size(), 30u);
  for (uint32_t k = 0; k < 30; ++k) {
    EXPECT_EQ(seen[k].first, 10 + k);
    EXPECT_GE(seen[k].second, seen[k].first);
  }
  EXPECT_GT(seen[6].second, seen[6].first);  // tick 16 came while the board was at ~20
  EXPECT_GE(report.late_ticks, 1u);
  EXPECT_GE(report.max_lateness_us, 3000u);
}

TEST(HostBoard, PacerStopsWhenAsked) {
  std::atomic<bool> stop{false};
  uint32_t calls = 0;
  run_realtime(0, 1000, 100, [&](uint32_t tick, uint32_t) {
    ++calls;
    if (tick == 4) stop = true;
  }, &stop);
  EXPECT_EQ(calls, 5u);
}

// Deadlines are absolute: tick k is due k tick lengths after the start, for any
// tick length (a time scale of 4 makes a 1 ms tick 250 us of wall time).
TEST(HostBoard, PacerDeadlinesForAScaledTick) {
  Pacer pacer(1e6 / 4.0);
  pacer.start();
  EXPECT_EQ(pacer.due_ns(4) - pacer.due_ns(0), 1000000u);
  EXPECT_EQ(pacer.due_ns(4000) - pacer.due_ns(0), 1000000000u);
  Pacer third(1e6 / 3.0);  // 333 333.3 ns: no drift from rounding each tick
  third.start();
  EXPECT_EQ(third.due_ns(3000) - third.due_ns(0), 1000000000u);
  EXPECT_GT(pacer.start_realtime_ns(), 1500000000LL * 1000000000LL) << "CLOCK_REALTIME, after 2017";
}
