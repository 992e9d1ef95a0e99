// The whole thesis obstacle mission as `ugv sim thesis-obstacle-1` runs it, with
// the lockstep slot clock (--reproducible, host_clock:0) and with the host's
// (the default, host_clock:1): the three nodes, the CAN bus with every frame
// written to can.log as it ends, the world and its byte-level sensors. The
// counter sim_speed is simulated seconds per wall second (the requirement is
// 1000); one iteration each, so that the suite's smoke run stays short
// (--benchmark_repetitions=N for a spread).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/simulation.hpp"

namespace {

void BM_SimThesisObstacleMission(benchmark::State& state) {
  using namespace ugv::hostsim;
  const scenario::Scenario s =
      scenario::load_scenario(std::filesystem::path(UGV_SOURCE_DIR) / "scenarios" / "thesis-obstacle-1.json");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ugv_sim_speed_bench";
  std::filesystem::create_directories(dir);
  sim::SimOptions o;
  // 0: the lockstep slot clock (--reproducible); 1: the host's (ugv sim's default).
  o.slot_clock = state.range(0) == 0 ? sim::SimOptions::SlotClock::Virtual : sim::SimOptions::SlotClock::Host;
  o.keep_can_log = false;
  o.can_log_file = (dir / "can.log").string();
  sim::SimResult r;
  for (auto _ : state) {
    r = sim::run(s, o);
    benchmark::DoNotOptimize(r.final_x_m);
  }
  state.counters["sim_speed"] = r.sim_speed;
  state.counters["mission_s"] = r.mission_time_s;
  state.counters["frames"] = static_cast<double>(r.bus_frames);
  if (!r.success) state.SkipWithError("the mission failed");
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_SimThesisObstacleMission)->ArgName("host_clock")->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
