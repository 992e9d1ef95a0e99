#include "boards/host/host_board.hpp"

#include <gtest/gtest.h>
#include <time.h>

#include <cstdlib>

#include "runtime/clock.hpp"

using namespace ugv::boards::host;

TEST(HostBoard, MonotonicClockAdvances) {
  const uint64_t a = monotonic_ns();
  const uint64_t b = monotonic_ns();
  EXPECT_GE(b, a);
}

// The installed clock (the time-stamp counter where it is invariant) keeps
// CLOCK_MONOTONIC's rate and origin: a wrong scale or origin shows over 50 ms.
TEST(HostBoard, InstalledClockKeepsTheMonotonicClocksRate) {
  install_clock();
  const uint32_t m0 = monotonic_us();
  const uint32_t c0 = ugv::rt::clock_us();
  timespec ts{0, 50'000'000};
  nanosleep(&ts, nullptr);
  const uint32_t c1 = ugv::rt::clock_us();
  const uint32_t m1 = monotonic_us();
  ugv::rt::set_clock(nullptr);
  const int64_t monotonic = static_cast<int64_t>(m1 - m0);
  const int64_t installed = static_cast<int64_t>(c1 - c0);
  EXPECT_GE(monotonic, 50'000);
  // Read in nested order, the installed interval lies inside the monotonic one.
  EXPECT_LE(installed, monotonic + 50);
  EXPECT_GE(installed, monotonic - 2'000);  // a preemption between two adjacent reads
  // Same origin: the two clocks read the same microsecond, give or take the calibration's error.
  EXPECT_LE(std::abs(static_cast<int32_t>(c0 - m0)), 1000);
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
