// Cost of the mapper on the host: one 682-return scan end to end (transform,
// segmentation, circle fits, track update, PTEM rebuild) and its stages, and
// the PTEM value + gradient with 32 obstacles (what guidance pays per query).
#include <benchmark/benchmark.h>

#include <cmath>

#include "machines/mapper/mapper.hpp"
#include "tests/mapper/scan_sim.hpp"

using namespace ugv;
using namespace ugv::mapper;
using namespace ugv::msg;
using namespace ugv::mapper::test;

namespace {

// Every one of the 682 returns valid: a round room (3 m) with six cylinders
// inside it, seen while driving at 0.5 m/s and turning at 30 deg/s.
struct Scene {
  pose_history::PoseHistoryBuffer<384> history;
  Scan scan{};
  Trajectory traj = [](double t) {
    return TruePose{0.5 * (t - 1.0), 0.0, 30 * kDeg * (t - 1.0), 0.5};
  };
  Scene() {
    fill_history(history, traj, 900000, 1300000);
    ScanWorld w;
    w.rings = {{0.0, 0.0, 3.0}};
    w.cylinders = {{1.5, 0.0, 0.127}, {1.2, 1.0, 0.127}, {0.5, -1.5, 0.2},
                   {-1.0, 1.5, 0.127}, {2.0, -1.2, 0.1},  {1.0, 2.2, 0.15}};
    w.noise_m = 0.01;
    Rng rng(7);
    synth_scan(scan, 1000000, traj, w, &rng);
  }
};

Scene& scene() {
  static Scene s;
  return s;
}

void BM_TransformScan(benchmark::State& state) {
  Scene& s = scene();
  static ScanPoints points;
  for (auto _ : state) {
    transform_scan(s.scan, s.history, TransformConfig{}, points);
    benchmark::DoNotOptimize(points.x_um[100]);
  }
  state.counters["valid"] = points.valid;
}
BENCHMARK(BM_TransformScan);

void BM_SegmentAndFit(benchmark::State& state) {
  Scene& s = scene();
  static ScanPoints points;
  transform_scan(s.scan, s.history, TransformConfig{}, points);
  Observation obs[48];
  ClusterStats stats;
  uint16_t n = 0;
  for (auto _ : state) {
    n = breakpoint_observations(s.scan, points, ClusterConfig{}, obs, 48, stats);
    benchmark::DoNotOptimize(obs[0].x_m);
  }
  state.counters["observations"] = n;
  state.counters["circles"] = stats.circles;
}
BENCHMARK(BM_SegmentAndFit);

void BM_ThesisGrowingCircles(benchmark::State& state) {
  Scene& s = scene();
  static ScanPoints points;
  transform_scan(s.scan, s.history, TransformConfig{}, points);
  GrowingCircle circles[48];
  uint16_t forced = 0;
  uint16_t n = 0;
  for (auto _ : state) {
    n = growing_circles(points, GrowingConfig{}, circles, 48, forced);
    benchmark::DoNotOptimize(circles[0].x_m);
  }
  state.counters["circles"] = n;
}
BENCHMARK(BM_ThesisGrowingCircles);

// The whole release: a new scan each time, the track table in steady state.
void BM_MapperScan(benchmark::State& state) {
  Scene& s = scene();
  static rt::Out<Scan> scans;
  static Mapper m(s.history);
  m.scans.bind(scans);
  uint32_t tick = 0;
  for (auto _ : state) {
    s.scan.seq++;
    scans.write(tick, s.scan);
    m.step(tick);
    tick += 100;
  }
  state.counters["tracks"] = m.tracks().size();
  state.counters["gaussians"] = m.ptem().size();
  state.counters["mapped"] = m.stats().scans_mapped;
}
BENCHMARK(BM_MapperScan);

void BM_PtemValueGradient32(benchmark::State& state) {
  static ptem::Ptem p(0.05);
  p.clear();
  // 32 obstacles on a 8 x 4 grid 1.2 m apart, queried inside the grid, where
  // every Gaussian is within reach (no far-field skipping helps).
  for (int i = 0; i < 32; ++i) p.add(Eigen::Vector2d(1.2 * (i % 8), 1.2 * (i / 8)), 0.5);
  Eigen::Vector2d q(3.9, 1.7);
  double acc = 0.0;
  for (auto _ : state) {
    Eigen::Vector2d g;
    acc += p.value_and_gradient(q, g);
    q.x() += 1e-9;
    benchmark::DoNotOptimize(g);
  }
  benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_PtemValueGradient32);

void BM_PtemRebuild32(benchmark::State& state) {
  static ptem::Ptem p(0.05);
  for (auto _ : state) {
    p.clear();
    for (int i = 0; i < 32; ++i) p.add(Eigen::Vector2d(1.2 * (i % 8), 1.2 * (i / 8)), 0.3 + 0.01 * i);
    benchmark::DoNotOptimize(p.gaussian(31).sigma2_m2);
  }
}
BENCHMARK(BM_PtemRebuild32);

}  // namespace
