#include "boards/host/host_board.hpp"

#include <time.h>

#include <cstdint>

#include "runtime/clock.hpp"

namespace ugv::boards::host {

uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000000u + static_cast<uint64_t>(ts.tv_nsec);
}

uint32_t monotonic_us() { return static_cast<uint32_t>(monotonic_ns() / 1000u); }

void install_clock() { rt::set_clock(&monotonic_us); }

void Pacer::start() {
  timespec real{};
  clock_gettime(CLOCK_REALTIME, &real);
  start_ns_ = monotonic_ns();
  start_realtime_ns_ = static_cast<int64_t>(real.tv_sec) * 1000000000 + real.tv_nsec;
  late_ticks_ = 0;
  max_lateness_us_ = 0;
}

uint64_t Pacer::due_ns(uint64_t k) const {
  return start_ns_ + static_cast<uint64_t>(static_cast<double>(k) * tick_ns_ + 0.5);
}

uint32_t Pacer::wait_for(uint64_t k) {
  const uint64_t due = due_ns(k);
  uint64_t now_ns = monotonic_ns();
  if (now_ns < due) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(due / 1000000000u);
    ts.tv_nsec = static_cast<long>(due % 1000000000u);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    now_ns = monotonic_ns();
  }
  const uint64_t late_ns = now_ns - due;
  const uint32_t behind = static_cast<uint32_t>(static_cast<double>(late_ns) / tick_ns_);
  const uint64_t lateness_us = late_ns / 1000u;
  if (behind > 0) ++late_ticks_;
  if (lateness_us > max_lateness_us_) max_lateness_us_ = static_cast<uint32_t>(lateness_us > UINT32_MAX ? UINT32_MAX : lateness_us);
  return behind;
}

PacingReport run_realtime(uint32_t first_tick, uint32_t ticks, uint32_t tick_us,
                          const std::function<void(uint32_t, uint32_t)>& per_tick,
                          const std::atomic<bool>* stop) {
  PacingReport report;
  Pacer pacer(static_cast<double>(tick_us) * 1000.0);
  pacer.start();
  for (uint32_t k = 0; k < ticks; ++k) {
    if (stop != nullptr && stop->load()) break;
    const uint32_t behind = pacer.wait_for(k);
    per_tick(first_tick + k, first_tick + k + behind);
    ++report.ticks_run;
  }
  report.late_ticks = pacer.late_ticks();
  report.max_lateness_us = pacer.max_lateness_us();
  return report;
}

}  // namespace ugv::boards::host
