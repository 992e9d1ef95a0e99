// Host execution time of one follower release: the common case (pursuit, a
// sparse map) and the worst case (at a saddle of a full 16-obstacle map, every
// candidate heading sampled).
#include <benchmark/benchmark.h>

#include "machines/guidance/follower.hpp"
#include "tests/guidance/gaussian_field.hpp"

using namespace ugv;

namespace {


void run(benchmark::State& state, bool worst) {
  guidance::test::GaussianField field{guidance::test::kFr};
  rt::Out<msg::Pose> pose;
  rt::Out<msg::WaypointStatus> wp_out;
  rt::Out<msg::VtStatus> vt_out;
  msg::WaypointStatus wp{};
  msg::VtStatus vt{};
  wp.active = true;
  wp.generation = 1;
  vt.active = true;
  vt.p_nf_m = Eigen::Vector2d(3.0, 0.0);
  wp.current_nf_m = vt.p_nf_m;
  if (worst) {
    field.add(Eigen::Vector2d(0.0, 0.3), guidance::test::kSigma);
    field.add(Eigen::Vector2d(0.0, -0.3), guidance::test::kSigma);
    for (int i = 0; i < 14; ++i) field.add(Eigen::Vector2d(-2.0 - i, 5.0), guidance::test::kSigma);
  } else {
    field.add(Eigen::Vector2d(1.0, 2.0), guidance::test::kSigma);
    field.add(Eigen::Vector2d(-2.0, 1.0), guidance::test::kSigma);
  }
  guidance::Follower follower;
  wp_out.write(0, wp);
  vt_out.write(0, vt);
  follower.pose.bind(pose);
  follower.waypoints.bind(wp_out);
  follower.vt.bind(vt_out);
  follower.field.bind(field);
  uint32_t tick = 0;
  for (auto _ : state) {
    msg::Pose p{};
    p.valid = true;
    p.stamp_tick = tick;
    pose.write(tick, p);
    follower.release(rt::Release{tick, 100, 0});
    benchmark::DoNotOptimize(follower.command().heading_rad);
    tick += 100;
  }
}

void BM_FollowerReleasePursuit(benchmark::State& state) { run(state, false); }
void BM_FollowerReleaseSaddle16(benchmark::State& state) { run(state, true); }

}  // namespace

BENCHMARK(BM_FollowerReleasePursuit);
BENCHMARK(BM_FollowerReleaseSaddle16);
