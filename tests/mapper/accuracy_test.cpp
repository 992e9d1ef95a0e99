// The accuracy target of the mapping (issue 4): a 0.127 m cylinder, driven past
// at closest distances of 0.5, 1, 2, 3 and 3.5 m, scanned at 10 Hz by a
// simulated URG-04LX (exact ray-circle ranges at each step's own time, sigma
// 10 mm Gaussian noise from a fixed seed, quantised to 1 mm, no echo beyond
// 4 m, 3.8 m usable): the track's centre must be within 5 cm and its radius
// within 3 cm of the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "machines/mapper/mapper.hpp"
#include "tests/mapper/scan_sim.hpp"

using namespace ugv;
using namespace ugv::mapper;
using namespace ugv::mapper::test;

namespace {

constexpr Circle kCylinder{5.0, 2.0, 0.127};

struct Result {
  double centre_err_m = 1e9;
  double radius_err_m = 1e9;
  int confirmed = 0;
  uint32_t scans = 0;
  uint16_t hits = 0;
};

// Drives the trajectory from t0 to t1 (s), a scan every 100 ms, the mapper
// released 150 ms after each scan's start (its end is then 79 ms old: the bus
// and the receiver's latency), the pose history fed at 100 Hz as it goes.
Result drive_past(const Trajectory& traj, double t0, double t1, uint64_t seed, ClusterMode mode) {
  static pose_history::PoseHistoryBuffer<384> history;
  static msg::Scan scan;
  history.clear();
  rt::Out<msg::Scan> scans;  // from the 1 ms CAN slot: held for the 100 ms nav slot
  MapperConfig cfg;
  cfg.mode = mode;
  Mapper m(history, cfg);
  m.scans.bind(scans);
  ScanWorld w;
  w.cylinders = {kCylinder};
  w.noise_m = 0.01;
  Rng rng(seed);
  uint32_t tick = 0;
  uint32_t seq = 0;
  const uint32_t start_us = static_cast<uint32_t>(t0 * 1e6);
  fill_history(history, traj, start_us - 200000, start_us);
  for (uint32_t t_us = start_us; t_us < t1 * 1e6; t_us += 100000) {
    synth_scan(scan, t_us, traj, w, &rng);
    scan.seq = ++seq;
    fill_history(history, traj, history.newest().t_us + 10000, t_us + 150000);
    scans.write(tick, scan);
    m.step(tick);
    tick += 100;
  }
  Result r;
  r.scans = m.stats().scans_mapped;
  r.confirmed = m.tracks().confirmed_count();
  for (uint8_t i = 0; i < m.tracks().size(); ++i) {
    const Track& t = m.tracks().track(i);
    const double e = std::hypot(t.x_m - kCylinder.x_m, t.y_m - kCylinder.y_m);
    if (e < r.centre_err_m) {
      r.centre_err_m = e;
      r.radius_err_m = t.r_m - kCylinder.r_m;
      r.hits = t.hits;
    }
  }
  return r;
}

}  // namespace

TEST(MapperAccuracy, CylinderDrivenPastAtHalfToThreeAndAHalfMetres) {
  const double distances[] = {0.5, 1.0, 2.0, 3.0, 3.5};
  std::printf("0.127 m cylinder at (5, 2), driven past northwards at 0.5 m/s, sigma 10 mm:\n");
  std::printf("  closest  scans  hits  centre error  radius error  confirmed tracks\n");
  for (double d : distances) {
    // Heading north along Y = 2 - d (the cylinder passes on the right), from
    // 3 m before abeam to 1.5 m after.
    const Trajectory traj = [d](double t) {
      return TruePose{5.0 - 3.0 + 0.5 * (t - 20.0), 2.0 - d, 0.0, 0.5};
    };
    const Result r = drive_past(traj, 20.0, 29.0, 0xC0FFEE ^ static_cast<uint64_t>(d * 10), ClusterMode::Breakpoint);
    std::printf("  %5.1f m  %5u  %4u  %9.4f m  %+10.4f m  %d\n", d, r.scans, r.hits,
                r.centre_err_m, r.radius_err_m, r.confirmed);
    EXPECT_LT(r.centre_err_m, 0.05) << d;
    EXPECT_LT(std::fabs(r.radius_err_m), 0.03) << d;
    EXPECT_EQ(r.confirmed, 1) << d;
  }
}

TEST(MapperAccuracy, CylinderSeenFromEachDistanceOnly) {
  // Standing still, 30 scans from one distance only (at 3.5 m the cylinder is
  // 12 returns wide): the accuracy of each range on its own.
  const double distances[] = {0.5, 1.0, 2.0, 3.0, 3.5};
  std::printf("standing at one distance, 30 scans, cylinder 20 deg to the right:\n");
  for (double d : distances) {
    const double b = 20 * kDeg;
    const Trajectory traj = [d, b](double) {
      return TruePose{5.0 - d * std::cos(b), 2.0 - d * std::sin(b), 0.0, 0.0};
    };
    const Result r = drive_past(traj, 20.0, 23.0, 0xD15 ^ static_cast<uint64_t>(d * 10),
                                ClusterMode::Breakpoint);
    std::printf("  %3.1f m: %u hits, centre error %.4f m, radius error %+.4f m\n", d, r.hits,
                r.centre_err_m, r.radius_err_m);
    EXPECT_LT(r.centre_err_m, 0.05) << d;
    EXPECT_LT(std::fabs(r.radius_err_m), 0.03) << d;
    EXPECT_EQ(r.confirmed, 1) << d;
  }
}

TEST(MapperAccuracy, CylinderPassedOnATurningArc) {
  // 0.5 m/s while turning right at 10 deg/s (a 2.9 m radius arc), so every
  // scan is taken while rotating; closest approach about 1.3 m.
  const double v = 0.5;
  const double w = 10 * kDeg;
  const Trajectory traj = [=](double t) {
    const double th = -40 * kDeg + w * (t - 20.0);
    return TruePose{2.5 + v / w * (std::sin(th) - std::sin(-40 * kDeg)),
                    0.0 + v / w * (std::cos(-40 * kDeg) - std::cos(th)), th, v};
  };
  const Result r = drive_past(traj, 20.0, 29.0, 0xBEEF, ClusterMode::Breakpoint);
  std::printf("on a 10 deg/s arc: %u scans, %u hits, centre error %.4f m, radius error %+.4f m\n",
              r.scans, r.hits, r.centre_err_m, r.radius_err_m);
  EXPECT_LT(r.centre_err_m, 0.05);
  EXPECT_LT(std::fabs(r.radius_err_m), 0.03);
  EXPECT_EQ(r.confirmed, 1);
}

TEST(MapperAccuracy, ThesisClusteringOnTheSameDriveForComparison) {
  const Trajectory traj = [](double t) {
    return TruePose{5.0 - 3.0 + 0.5 * (t - 20.0), 2.0 - 1.0, 0.0, 0.5};
  };
  const Result r = drive_past(traj, 20.0, 29.0, 0xC0FFEE, ClusterMode::ThesisGrowing);
  std::printf("thesis growing circles (corrected) at 1 m: centre error %.4f m, radius error "
              "%+.4f m, %d confirmed tracks\n",
              r.centre_err_m, r.radius_err_m, r.confirmed);
  // The enclosing circle of the visible arc is not the cylinder: worse than the fit.
  EXPECT_GT(r.centre_err_m, 0.02);
}
