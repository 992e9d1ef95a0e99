#include "boards/host/host_board.hpp"

#include <time.h>

#include <cstdint>
#include <fstream>
#include <string>

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

#include "runtime/clock.hpp"

namespace ugv::boards::host {

uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000000u + static_cast<uint64_t>(ts.tv_nsec);
}

uint32_t monotonic_us() { return static_cast<uint32_t>(monotonic_ns() / 1000u); }

namespace {

#if defined(__x86_64__)
// The time-stamp counter where it runs at one rate in every power state
// (constant_tsc and nonstop_tsc): about 10 ns a read against 25-30 ns for
// clock_gettime on a virtual machine, and a simulation reads the slot clock
// about a million times a mission. Scaled to microseconds by a factor measured
// against CLOCK_MONOTONIC over 250 us, once a process: the reads at its ends
// are good to ~20 ns, so the scale to ~2e-4, a fraction of a microsecond in
// any slot's time.
struct TscScale {
  bool usable = false;
  uint64_t origin_tsc = 0;
  uint64_t origin_us = 0;
  uint64_t us_per_tick_q32 = 0;  // microseconds per tick, Q32
};
TscScale g_tsc;

bool tsc_is_invariant() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("flags", 0) == 0) {
      return line.find(" constant_tsc") != std::string::npos && line.find(" nonstop_tsc") != std::string::npos;
    }
  }
  return false;
}

// A (counter, CLOCK_MONOTONIC) pair read close together; false if the two
// counter reads around the clock's are far apart (the thread was interrupted).
bool paired_read(uint64_t& tsc, uint64_t& ns) {
  const uint64_t before = __rdtsc();
  ns = monotonic_ns();
  const uint64_t after = __rdtsc();
  tsc = before + (after - before) / 2;
  return after - before < 20000;
}

TscScale calibrate_tsc() {
  TscScale scale;
  if (!tsc_is_invariant()) return scale;
  for (int attempt = 0; attempt < 5; ++attempt) {
    uint64_t tsc0 = 0, ns0 = 0, tsc1 = 0, ns1 = 0;
    if (!paired_read(tsc0, ns0)) continue;
    while (monotonic_ns() - ns0 < 250'000) {
    }
    if (!paired_read(tsc1, ns1) || tsc1 <= tsc0) continue;
    const double us_per_tick = static_cast<double>(ns1 - ns0) / 1000.0 / static_cast<double>(tsc1 - tsc0);
    if (!(us_per_tick > 1e-5 && us_per_tick < 1e-2)) continue;  // 100 MHz ... 100 GHz
    scale.usable = true;
    scale.origin_tsc = tsc1;
    scale.origin_us = ns1 / 1000u;
    scale.us_per_tick_q32 = static_cast<uint64_t>(us_per_tick * 4294967296.0 + 0.5);
    return scale;
  }
  return scale;
}

uint32_t tsc_us() {
  const uint64_t ticks = __rdtsc() - g_tsc.origin_tsc;
  const auto us = static_cast<uint64_t>((static_cast<unsigned __int128>(ticks) * g_tsc.us_per_tick_q32) >> 32);
  const auto now = static_cast<uint32_t>(g_tsc.origin_us + us);
  // The counters of two processors may differ by a little: a thread moved to
  // one that lags must not see time run back (a slot would last 2^32 - 1 us).
  thread_local bool read_before = false;
  thread_local uint32_t last = 0;
  if (read_before && static_cast<int32_t>(now - last) < 0) return last;
  read_before = true;
  last = now;
  return now;
}
#endif

}  // namespace

void install_clock() {
#if defined(__x86_64__)
  static const bool calibrated = [] {
    g_tsc = calibrate_tsc();
    return true;
  }();
  (void)calibrated;
  if (g_tsc.usable) {
    rt::set_clock(&tsc_us);
    return;
  }
#endif
  rt::set_clock(&monotonic_us);
}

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
