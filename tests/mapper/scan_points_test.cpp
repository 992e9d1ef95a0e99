// Scan -> NF points. Hand cases fix the signs (docs/design.md §4); a sweep over
// headings, positions, speeds, mounts and all 682 bearings checks every mapped
// point to 1 mm against ranges synthesized by ray-circle intersection; a turn
// in place shows what per-return poses buy over one pose per scan, the
// thesis's transposed matrix and a 6 s old pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "machines/mapper/scan_points.hpp"
#include "tests/mapper/scan_sim.hpp"
#include "msg/units.hpp"

using namespace ugv;
using namespace ugv::mapper;
using namespace ugv::mapper::test;

namespace {

pose_history::PoseHistoryBuffer<384> g_history;
ScanPoints g_points;
msg::Scan g_scan;

void still_history(double x, double y, double heading) {
  g_history.clear();
  fill_history(g_history, [&](double) { return TruePose{x, y, heading}; }, 0, 200000);
}

// A one-return scan at `step`, range r_mm, starting at t = 50 ms.
void one_return(uint16_t step, uint16_t r_mm) {
  g_scan = msg::Scan{};
  g_scan.start_us = 50000;
  g_scan.first_step = step;
  g_scan.last_step = step;
  g_scan.count = 1;
  g_scan.range_mm[0] = r_mm;
}

}  // namespace

TEST(ScanPoints, StepGeometry) {
  // Step 384 is straight ahead, 128 is 90 deg to the right, 640 90 deg left.
  EXPECT_NEAR(msg::step_bearing_rad(384), 0.0, 1e-15);
  EXPECT_NEAR(msg::step_bearing_rad(128), msg::kPi / 2, 1e-15);
  EXPECT_NEAR(msg::step_bearing_rad(640), -msg::kPi / 2, 1e-15);
  EXPECT_NEAR(msg::step_bearing_rad(44), 119.53125 * kDeg, 1e-12);
  // 100 ms / 1024 = 97.65625 us a step; step 725 at 70.8 ms.
  EXPECT_NEAR(msg::step_time_offset_us(1), 97.65625, 1e-12);
  EXPECT_EQ(msg::expected_returns(44, 725, 1), 682);
  EXPECT_EQ(msg::expected_returns(44, 725, 2), 341);
  EXPECT_EQ(msg::expected_returns(44, 725, 3), 228);
  msg::Scan s;
  s.start_us = 1000;
  s.count = 682;
  EXPECT_EQ(msg::return_time_us(s, 681), 1000u + 70801u);  // 725 * 97.65625 = 70800.78
  s.cluster_count = 2;
  EXPECT_NEAR(msg::return_step(s, 0), 44.5, 0.0);
}

TEST(ScanPoints, HandPlacedReturns) {
  const TransformConfig cfg;
  // Facing east, a return 90 deg to the right points south: X decreases.
  still_history(10.0, 20.0, 90 * kDeg);
  one_return(128, 1500);
  ASSERT_EQ(transform_scan(g_scan, g_history, cfg, g_points), TransformStatus::Ok);
  ASSERT_TRUE(g_points.is_valid(0));
  EXPECT_NEAR(g_points.x_m(0), 8.5, 1e-5);
  EXPECT_NEAR(g_points.y_m(0), 20.0, 1e-5);
  // Facing north, 90 deg to the left is west: Y decreases.
  still_history(10.0, 20.0, 0.0);
  one_return(640, 1500);
  ASSERT_EQ(transform_scan(g_scan, g_history, cfg, g_points), TransformStatus::Ok);
  EXPECT_NEAR(g_points.x_m(0), 10.0, 1e-5);
  EXPECT_NEAR(g_points.y_m(0), 18.5, 1e-5);
  // Heading 30 deg (north-north-east), straight ahead.
  still_history(10.0, 20.0, 30 * kDeg);
  one_return(384, 1500);
  ASSERT_EQ(transform_scan(g_scan, g_history, cfg, g_points), TransformStatus::Ok);
  EXPECT_NEAR(g_points.x_m(0), 10.0 + 1.5 * std::sqrt(3.0) / 2, 1e-5);
  EXPECT_NEAR(g_points.y_m(0), 20.75, 1e-5);
  // The mount: 0.2 m forward and 0.1 m right of the pose point, facing east:
  // forward is +Y, right is -X; a 1 m return ahead lands at (9.9, 21.2).
  TransformConfig mounted;
  mounted.mount_x_fwd_m = 0.2;
  mounted.mount_y_right_m = 0.1;
  still_history(10.0, 20.0, 90 * kDeg);
  one_return(384, 1000);
  ASSERT_EQ(transform_scan(g_scan, g_history, mounted, g_points), TransformStatus::Ok);
  EXPECT_NEAR(g_points.x_m(0), 9.9, 1e-5);
  EXPECT_NEAR(g_points.y_m(0), 21.2, 1e-5);
  // (The heading is stored as float: cos(float(pi/2)) = -4e-8.)
  EXPECT_NEAR(g_points.sensor_x_m, 9.9, 1e-6);
  EXPECT_NEAR(g_points.sensor_y_m, 20.2, 1e-6);
  // The thesis's eq. 5.3-5.4 would put that east-facing return at (10, 18.5):
  // behind the vehicle, to the west.
  const double th = 90 * kDeg;
  EXPECT_NEAR(10.0 + 1.5 * std::cos(th - 0.0), 10.0, 1e-12);
  EXPECT_NEAR(20.0 - 1.5 * std::sin(th - 0.0), 18.5, 1e-12);
}

TEST(ScanPoints, DropsErrorCodesAndFarRanges) {
  still_history(0, 0, 0);
  g_scan = msg::Scan{};
  g_scan.start_us = 50000;
  g_scan.first_step = 380;
  g_scan.last_step = 385;
  g_scan.count = 6;
  const uint16_t ranges[] = {0, 19, 20, 3800, 3801, 4095};
  for (int i = 0; i < 6; ++i) g_scan.range_mm[i] = ranges[i];
  ASSERT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points), TransformStatus::Ok);
  EXPECT_EQ(g_points.valid, 2);
  EXPECT_EQ(g_points.out_of_range, 4);
  EXPECT_FALSE(g_points.is_valid(1));
  EXPECT_TRUE(g_points.is_valid(2));
  EXPECT_TRUE(g_points.is_valid(3));
  EXPECT_FALSE(g_points.is_valid(4));
}

TEST(ScanPoints, RefusesWhatCannotBePlaced) {
  g_history.clear();
  one_return(384, 1000);
  EXPECT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points), TransformStatus::NoPose);
  fill_history(g_history, [](double) { return TruePose{0, 0, 0}; }, 60000, 80000);
  g_scan.start_us = 10000;  // step 384 at 47.5 ms: before the oldest pose
  EXPECT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points), TransformStatus::TooOld);
  g_scan.start_us = 50000;  // step 384 at 87.5 ms: after the newest pose
  EXPECT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points),
            TransformStatus::InFuture);
  g_scan.count = 2;  // header no longer matches the steps
  EXPECT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points), TransformStatus::BadScan);
  EXPECT_EQ(g_points.valid, 0);
}

TEST(ScanPoints, EveryReturnWithinOneMillimetreOverHeadingsPositionsAndBearings) {
  struct Start {
    double x, y;
  };
  const Start starts[] = {{0.0, 0.0}, {1.3, -0.7}, {-25.0, 40.0}};
  const double speeds[] = {0.0, 1.0};
  const double mounts[][2] = {{0.0, 0.0}, {0.15, -0.05}};
  const uint8_t clusters[] = {1, 3};
  double worst_mm = 0.0;
  long checked = 0;
  for (int k = 0; k < 48; ++k) {
    const double heading = k * 7.5 * kDeg;
    for (const Start& st : starts) {
      for (double v : speeds) {
        for (const auto& m : mounts) {
          for (uint8_t cc : clusters) {
            // Drives straight along its heading; the scan starts at 1.0037 s.
            const Trajectory traj = [&](double t) {
              return TruePose{st.x + v * (t - 1.0) * std::cos(heading),
                              st.y + v * (t - 1.0) * std::sin(heading), heading, v};
            };
            g_history.clear();
            fill_history(g_history, traj, 900000, 1200000);
            ScanWorld w;
            w.rings.push_back(Circle{st.x + 0.4, st.y - 0.3, 3.0});
            w.mount_x_fwd_m = m[0];
            w.mount_y_right_m = m[1];
            std::vector<double> tx, ty;
            synth_scan(g_scan, 1003700, traj, w, nullptr, &tx, &ty, cc);
            TransformConfig cfg;
            cfg.mount_x_fwd_m = m[0];
            cfg.mount_y_right_m = m[1];
            ASSERT_EQ(transform_scan(g_scan, g_history, cfg, g_points), TransformStatus::Ok);
            ASSERT_EQ(g_points.valid, g_scan.count) << "every return hits the ring";
            for (uint16_t i = 0; i < g_scan.count; ++i) {
              const double e = std::hypot(g_points.x_m(i) - tx[i], g_points.y_m(i) - ty[i]);
              if (e * 1000.0 > worst_mm) worst_mm = e * 1000.0;
              ASSERT_LT(e, 1e-3) << "heading " << k * 7.5 << " deg, return " << i << ", v " << v;
              ++checked;
            }
          }
        }
      }
    }
  }
  std::printf("sweep: %ld returns checked, worst error %.3f mm (1 mm quantisation of ranges: 0.5)\n",
              checked, worst_mm);
  EXPECT_EQ(checked, 48L * 3 * 2 * 2 * (682 + 228));
}

namespace {
struct SmearStats {
  double max_m = 0.0;
  double rms_m = 0.0;
};
}  // namespace

TEST(ScanPoints, PerReturnPosesRemoveTheSmearOfATurnInPlace) {
  // 90 deg/s clockwise about (2, 3), heading 20 deg at t = 10 s; a round room of
  // 3 m radius around it, so every bearing has a return at 2.4..3.6 m.
  const double omega = 90 * kDeg;
  const Trajectory traj = [&](double t) {
    return TruePose{2.0, 3.0, 20 * kDeg + omega * (t - 10.0), 0.0};
  };
  ScanWorld w;
  w.rings.push_back(Circle{2.5, 2.8, 3.0});
  std::vector<double> tx, ty;
  const uint32_t start = 10000000 + 4321;
  synth_scan(g_scan, start, traj, w, nullptr, &tx, &ty);
  g_history.clear();
  fill_history(g_history, traj, 9000000, 10200000);

  auto smear = [&](auto&& place) {
    SmearStats s;
    double sum = 0.0;
    for (uint16_t i = 0; i < g_scan.count; ++i) {
      double x = 0.0, y = 0.0;
      place(i, x, y);
      const double e = std::hypot(x - tx[i], y - ty[i]);
      if (e > s.max_m) s.max_m = e;
      sum += e * e;
    }
    s.rms_m = std::sqrt(sum / g_scan.count);
    return s;
  };
  // 1. Per-return poses (the mapper's default).
  ASSERT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points), TransformStatus::Ok);
  const SmearStats per_return = smear([&](uint16_t i, double& x, double& y) {
    x = g_points.x_m(i);
    y = g_points.y_m(i);
  });
  // 2. One pose per scan (at its middle return).
  ScanPoints one;
  TransformConfig middle;
  middle.timing = PoseTiming::ScanMiddle;
  ASSERT_EQ(transform_scan(g_scan, g_history, middle, one), TransformStatus::Ok);
  const SmearStats per_scan = smear([&](uint16_t i, double& x, double& y) {
    x = one.x_m(i);
    y = one.y_m(i);
  });
  // 3. The thesis's eq. 5.3-5.4 (transposed rotation), with the right pose.
  const SmearStats transposed = smear([&](uint16_t i, double& x, double& y) {
    const double step = return_step_of(g_scan, i);
    const TruePose p = traj(step_time_s(g_scan, step));
    const double a = bearing_of_step(step);
    const double r = g_scan.range_mm[i] * 1e-3;
    x = p.x_m + r * (std::cos(p.heading_rad) * std::cos(a) + std::sin(p.heading_rad) * std::sin(a));
    y = p.y_m + r * (-std::sin(p.heading_rad) * std::cos(a) + std::cos(p.heading_rad) * std::sin(a));
  });
  // 4. The right rotation with the pose of 6 s earlier (the thesis's latency).
  const SmearStats stale = smear([&](uint16_t i, double& x, double& y) {
    const double step = return_step_of(g_scan, i);
    const TruePose p = traj(step_time_s(g_scan, step) - 6.0);
    const double b = p.heading_rad + bearing_of_step(step);
    const double r = g_scan.range_mm[i] * 1e-3;
    x = p.x_m + r * std::cos(b);
    y = p.y_m + r * std::sin(b);
  });
  std::printf("turn in place at 90 deg/s, 682 returns at 2.4-3.6 m:\n");
  std::printf("  per-return pose     max %8.4f m  rms %8.4f m\n", per_return.max_m, per_return.rms_m);
  std::printf("  one pose per scan   max %8.4f m  rms %8.4f m\n", per_scan.max_m, per_scan.rms_m);
  std::printf("  thesis transposed R max %8.4f m  rms %8.4f m\n", transposed.max_m, transposed.rms_m);
  std::printf("  pose 6 s old        max %8.4f m  rms %8.4f m\n", stale.max_m, stale.rms_m);
  EXPECT_LT(per_return.max_m, 1e-3);
  // With one pose, return i is turned by omega (t_i - t_mid) too little or too
  // much: the chord 2 r sin(omega |t_i - t_mid| / 2), up to 33 ms * 90 deg/s =
  // 52 mrad at the ends of the scan.
  double expected_max = 0.0;
  const double t_mid = step_time_s(g_scan, return_step_of(g_scan, g_scan.count / 2));
  for (uint16_t i = 0; i < g_scan.count; ++i) {
    const double dt = step_time_s(g_scan, return_step_of(g_scan, i)) - t_mid;
    const double chord = 2.0 * g_scan.range_mm[i] * 1e-3 * std::sin(omega * std::fabs(dt) / 2);
    if (chord > expected_max) expected_max = chord;
  }
  std::printf("  (one pose per scan, expected max chord %.4f m)\n", expected_max);
  EXPECT_NEAR(per_scan.max_m, expected_max, 1e-3);
  EXPECT_GT(per_scan.max_m, 0.1);
  EXPECT_GT(transposed.max_m, 1.0);
  EXPECT_GT(stale.max_m, 4.0);  // 540 deg of turn: the map is mirrored
}

TEST(ScanPoints, IncrementalRotationMatchesDirectEvaluation) {
  // Turning at 90 deg/s through the +-180 deg seam while driving, LRF mounted
  // off-centre: every return against PoseHistory::at() and the formula of
  // docs/design.md §4 evaluated directly (the at() time is rounded to 1 us: < 3 um).
  const double omega = 90 * kDeg;
  const Trajectory traj = [&](double t) {
    const double th = 177 * kDeg + omega * (t - 5.0);
    return TruePose{1.0 + 0.8 * (t - 5.0), -2.0 + 0.3 * (t - 5.0), th, 0.85};
  };
  g_history.clear();
  fill_history(g_history, traj, 4800000, 5200000);
  ScanWorld w;
  w.rings.push_back(Circle{1.2, -2.1, 3.2});
  w.mount_x_fwd_m = 0.12;
  w.mount_y_right_m = 0.04;
  for (uint8_t cc : {1, 2}) {
    synth_scan(g_scan, 5000000 - 35000, traj, w, nullptr, nullptr, nullptr, cc);
    TransformConfig cfg;
    cfg.mount_x_fwd_m = 0.12;
    cfg.mount_y_right_m = 0.04;
    ASSERT_EQ(transform_scan(g_scan, g_history, cfg, g_points), TransformStatus::Ok);
    double worst = 0.0;
    for (uint16_t i = 0; i < g_scan.count; ++i) {
      ASSERT_TRUE(g_points.is_valid(i));
      msg::Pose p;
      ASSERT_EQ(g_history.at(msg::return_time_us(g_scan, i), p), pose_history::Lookup::Ok);
      const double a = msg::step_bearing_rad(msg::return_step(g_scan, i));
      const double r = g_scan.range_mm[i] * 1e-3;
      const double c = std::cos(p.heading_rad), s = std::sin(p.heading_rad);
      const double x = p.x_m + c * 0.12 - s * 0.04 + r * std::cos(p.heading_rad + a);
      const double y = p.y_m + s * 0.12 + c * 0.04 + r * std::sin(p.heading_rad + a);
      const double e = std::hypot(g_points.x_m(i) - x, g_points.y_m(i) - y);
      if (e > worst) worst = e;
    }
    EXPECT_LT(worst, 1e-5) << int(cc);
  }
}

TEST(ScanPoints, ReturnsInAPoseGapAreNotPlaced) {
  // Poses every 10 ms, except none between 1.010 and 1.070 s (a 60 ms hole,
  // longer than the 50 ms the history bridges): the returns 10..70 ms after a
  // scan starting at 1.0 s fall in it.
  const Trajectory traj = [](double t) { return TruePose{0.3 * t, 0.0, 0.2, 0.3}; };
  g_history.clear();
  fill_history(g_history, traj, 900000, 1010000);
  fill_history(g_history, traj, 1070000, 1200000);
  ScanWorld w;
  w.rings.push_back(Circle{0.3, 0.0, 3.0});
  std::vector<double> tx, ty;
  synth_scan(g_scan, 1000000, traj, w, nullptr, &tx, &ty);
  ASSERT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points), TransformStatus::Ok);
  // Step s is in the gap when 10000 <= s * 97.65625 < 70000: s = 103 .. 716.
  EXPECT_EQ(g_points.pose_gaps, 716 - 103 + 1);
  EXPECT_EQ(g_points.valid, 682 - (716 - 103 + 1));
  for (uint16_t i = 0; i < g_scan.count; ++i) {
    const uint16_t step = static_cast<uint16_t>(44 + i);
    EXPECT_EQ(g_points.is_valid(i), step < 103 || step > 716) << step;
    if (g_points.is_valid(i)) {
      EXPECT_LT(std::hypot(g_points.x_m(i) - tx[i], g_points.y_m(i) - ty[i]), 1e-3);
    }
  }
}
