#pragma once
// The Linux host board: a monotonic clock and real-time pacing of the base tick.
#include <atomic>
#include <cstdint>
#include <functional>

namespace ugv::boards::host {

// CLOCK_MONOTONIC in microseconds (wraps at 2^32, like the target's clock).
uint32_t monotonic_us();
uint64_t monotonic_ns();

// Makes a microsecond clock the runtime's (slot statistics, trace durations):
// the x86-64 time-stamp counter scaled to CLOCK_MONOTONIC's rate where it is
// invariant, monotonic_us otherwise. Its origin is monotonic_us's at the
// calibration; the two drift apart by the scale's error (parts per 10^5).
void install_clock();

// Paces ticks against CLOCK_MONOTONIC (absolute deadlines, so no drift) and
// notes when tick 0 began on CLOCK_REALTIME as well: the clock of the kernel's
// receive time stamps (SO_TIMESTAMP), which a node puts on its own clock.
class Pacer {
 public:
  // tick_ns: the wall time of one tick (1 ms / time scale for a 1 ms tick).
  explicit Pacer(double tick_ns) : tick_ns_(tick_ns) {}
  // Tick 0 is due now.
  void start();
  // Sleeps until tick k is due; returns how many whole ticks the wall clock is
  // already past it (0 when on time).
  uint32_t wait_for(uint64_t k);
  uint64_t due_ns(uint64_t k) const;  // CLOCK_MONOTONIC
  int64_t start_realtime_ns() const { return start_realtime_ns_; }
  double tick_ns() const { return tick_ns_; }
  uint32_t late_ticks() const { return late_ticks_; }
  uint32_t max_lateness_us() const { return max_lateness_us_; }

 private:
  double tick_ns_;
  uint64_t start_ns_ = 0;
  int64_t start_realtime_ns_ = 0;
  uint32_t late_ticks_ = 0;
  uint32_t max_lateness_us_ = 0;
};

struct PacingReport {
  uint32_t ticks_run = 0;
  uint32_t late_ticks = 0;      // ticks processed after the next one was already due
  uint32_t max_lateness_us = 0;
};

// Runs `ticks` base ticks of `tick_us` each in real time: sleeps until each tick
// is due (absolute deadlines, so no drift) and calls per_tick(tick, now_tick);
// now_tick > tick tells the node that it is behind. Stops early when `stop` is set.
PacingReport run_realtime(uint32_t first_tick, uint32_t ticks, uint32_t tick_us,
                          const std::function<void(uint32_t tick, uint32_t now_tick)>& per_tick,
                          const std::atomic<bool>* stop = nullptr);

}  // namespace ugv::boards::host
