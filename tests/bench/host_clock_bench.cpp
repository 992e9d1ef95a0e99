// The slot clock of a host node: what one read costs with the installed clock
// (the time-stamp counter where it is invariant) against clock_gettime, which
// it replaced. Compare the two within one run.
#include <benchmark/benchmark.h>

#include "boards/host/host_board.hpp"
#include "runtime/clock.hpp"

namespace {

void BM_SlotClockInstalled(benchmark::State& state) {
  ugv::boards::host::install_clock();
  uint32_t sum = 0;
  for (auto _ : state) {
    sum += ugv::rt::clock_us();
    benchmark::DoNotOptimize(sum);
  }
  ugv::rt::set_clock(nullptr);
}
BENCHMARK(BM_SlotClockInstalled);

void BM_SlotClockMonotonic(benchmark::State& state) {
  uint32_t sum = 0;
  for (auto _ : state) {
    sum += ugv::boards::host::monotonic_us();
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_SlotClockMonotonic);

}  // namespace
