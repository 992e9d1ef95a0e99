// Per-slot execution time of the master node on the host, in the closed loop
// of the thesis's obstacle mission (hostsim): the worst and the mean release of
// every slot over the first 40 simulated seconds (the obstacle is met in them),
// as counters `<slot>_max_us` and `<slot>_mean_us`. The host's clock counts
// whole microseconds; the Cortex-M3 figures come from the target (instruction
// counts under QEMU).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/simulation.hpp"

namespace {

void BM_MasterSlotsThesisObstacleMission(benchmark::State& state) {
  using namespace ugv::hostsim;
  const scenario::Scenario s =
      scenario::load_scenario(std::filesystem::path(UGV_SOURCE_DIR) / "scenarios" / "thesis-obstacle-1.json");
  sim::SimOptions o;
  o.time_limit_s = 40.0;
  o.keep_can_log = false;
  o.keep_laser_hits = false;
  sim::SimResult r;
  for (auto _ : state) {
    r = sim::run(s, o);
    benchmark::DoNotOptimize(r.final_x_m);
  }
  for (const sim::SlotResult& slot : r.slots) {
    if (slot.node != "master") continue;
    state.counters[slot.slot + "_max_us"] = slot.max_us;
    state.counters[slot.slot + "_mean_us"] = slot.mean_us;
  }
  state.counters["sim_speed"] = r.sim_speed;
}
BENCHMARK(BM_MasterSlotsThesisObstacleMission)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
