// The mapper machine: every edge of its table, the scans it must refuse, and a
// static scene end to end: a cylinder becomes a confirmed track and a PTEM
// Gaussian whose restricted boundary is obstacle radius + half-width + margin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "machines/mapper/mapper.hpp"
#include "tests/mapper/scan_sim.hpp"

using namespace ugv;
using namespace ugv::mapper;
using namespace ugv::mapper::test;

namespace {

// A static scene: the vehicle at (1, 2) facing east, a cylinder 1.5 m ahead.
struct Bench {
  pose_history::PoseHistoryBuffer<384> history;
  rt::Out<msg::Scan> scans;  // from the 1 ms CAN slot: held for the 100 ms nav slot
  msg::Scan scan{};
  ScanWorld world;
  Trajectory traj = [](double) { return TruePose{1.0, 2.0, 90 * kDeg}; };
  uint32_t seq = 0;
  uint32_t tick = 0;

  Bench() { world.cylinders = {{1.0, 3.5, 0.127}}; }
  // Poses up to t_us (every 10 ms from where the history ends).
  void poses_until(uint32_t t_us) {
    const uint32_t from = history.size() == 0 ? 0 : history.newest().t_us + 10000;
    fill_history(history, traj, from, t_us);
  }
  void send_scan(uint32_t start_us) {
    synth_scan(scan, start_us, traj, world, nullptr);
    scan.seq = ++seq;
    scans.write(tick, scan);
  }
  void release(Mapper& m) {
    m.step(tick);
    tick += 100;
  }
};

}  // namespace

TEST(Mapper, MapsAStaticCylinderIntoTheTracksAndThePtem) {
  Bench b;
  MapperConfig cfg;
  Mapper m(b.history, cfg);
  m.scans.bind(b.scans);
  std::printf("sizeof(Mapper) = %zu bytes, sizeof(PoseHistoryBuffer<384>) = %zu bytes, "
              "sizeof(Track) = %zu, sizeof(msg::Scan) = %zu, sizeof(ScanPoints) = %zu\n",
              sizeof(Mapper), sizeof(b.history), sizeof(Track), sizeof(msg::Scan), sizeof(ScanPoints));
  EXPECT_EQ(m.state(), MapperState::NoScan);
  EXPECT_FALSE(m.fresh());
  b.poses_until(2000000);
  for (int k = 0; k < 5; ++k) {
    b.send_scan(1000000 + k * 100000);  // every 100 ms, all well inside the history
    b.release(m);
    EXPECT_EQ(m.state(), MapperState::Live);
    EXPECT_TRUE(m.fresh());
  }
  EXPECT_EQ(m.stats().scans_mapped, 5u);
  ASSERT_EQ(m.tracks().size(), 1);
  const Track& t = m.tracks().track(0);
  EXPECT_TRUE(t.confirmed);
  EXPECT_NEAR(t.x_m, 1.0, 2e-3);
  EXPECT_NEAR(t.y_m, 3.5, 2e-3);
  EXPECT_NEAR(t.r_m, 0.127, 2e-3);
  // One Gaussian; its restricted boundary at 0.127 + 0.25 + 0.1 m of the track.
  ASSERT_EQ(m.ptem().size(), 1);
  const double rho = t.r_m + cfg.vehicle_half_width_m + cfg.margin_m;
  EXPECT_NEAR(m.ptem().gaussian(0).rho_m, rho, 1e-6);
  const Eigen::Vector2d c(t.x_m, t.y_m);
  EXPECT_NEAR(m.ptem().value(c + Eigen::Vector2d(0.0, -rho)), cfg.restricted_level, 1e-9);
  EXPECT_TRUE(m.ptem().restricted(c + Eigen::Vector2d(0.0, -0.99 * rho)));
  EXPECT_FALSE(m.ptem().restricted(c + Eigen::Vector2d(0.0, -1.01 * rho)));
  // The same sample held: nothing new to map.
  b.release(m);
  EXPECT_EQ(m.stats().scans_mapped, 5u);
}

TEST(Mapper, WaitsForThePoseAndCatchesUp) {
  Bench b;
  Mapper m(b.history);
  m.scans.bind(b.scans);
  b.poses_until(1050000);
  // A scan whose last return (70.8 ms after its start) is after the newest pose.
  b.send_scan(1000000);
  b.release(m);
  EXPECT_EQ(m.state(), MapperState::WaitPose);  // wait_first
  EXPECT_FALSE(m.fresh());
  b.poses_until(1080000);
  b.release(m);
  EXPECT_EQ(m.state(), MapperState::Live);  // caught_up
  EXPECT_EQ(m.stats().scans_mapped, 1u);
  b.send_scan(1100000);
  b.release(m);
  EXPECT_EQ(m.state(), MapperState::WaitPose);  // wait
  EXPECT_TRUE(m.fresh());  // the map of one release ago is still current
  b.poses_until(1200000);
  b.release(m);
  EXPECT_EQ(m.state(), MapperState::Live);
  EXPECT_EQ(m.stats().scans_mapped, 2u);
}

TEST(Mapper, GivesUpOnAPoseThatNeverComes) {
  Bench b;
  MapperConfig cfg;  // max_wait 3 releases, stale 5
  Mapper m(b.history, cfg);
  m.scans.bind(b.scans);
  b.poses_until(1200000);
  b.send_scan(1000000);
  b.release(m);
  ASSERT_EQ(m.state(), MapperState::Live);
  b.send_scan(1300000);  // dead reckoning stops at 1.2 s
  b.release(m);
  ASSERT_EQ(m.state(), MapperState::WaitPose);
  for (int k = 0; k < 2; ++k) {
    b.release(m);
    EXPECT_EQ(m.state(), MapperState::WaitPose) << k;
  }
  b.release(m);  // waited 3 releases, mapped 4 releases ago: give_up
  EXPECT_EQ(m.state(), MapperState::Live);
  EXPECT_EQ(m.stats().scans_given_up, 1u);
  EXPECT_TRUE(m.fresh());
  b.release(m);  // 5 releases without a mapped scan: stale
  EXPECT_EQ(m.state(), MapperState::NoScan);
  EXPECT_FALSE(m.fresh());
  // The tracks outlive the silence.
  EXPECT_EQ(m.tracks().size(), 1);
}

TEST(Mapper, AWaitFromSilenceEndsStale) {
  Bench b;
  Mapper m(b.history);
  m.scans.bind(b.scans);
  b.send_scan(1000000);  // no pose at all yet
  b.release(m);
  ASSERT_EQ(m.state(), MapperState::WaitPose);
  for (int k = 0; k < 3; ++k) b.release(m);
  EXPECT_EQ(m.state(), MapperState::NoScan);  // stale_wait: never mapped anything
  EXPECT_EQ(m.stats().scans_given_up, 1u);
  EXPECT_EQ(m.stats().scans_mapped, 0u);
}

TEST(Mapper, CountsBadOldLostAndSupersededScans) {
  Bench b;
  Mapper m(b.history);
  m.scans.bind(b.scans);
  b.poses_until(5000000);  // the history holds 1.17 .. 5.0 s (384 poses)
  b.send_scan(500000);     // older than the history
  b.release(m);
  EXPECT_EQ(m.stats().scans_too_old, 1u);
  EXPECT_EQ(m.state(), MapperState::NoScan);
  b.scan.count = 5;        // a header that does not match its steps
  b.scan.seq = ++b.seq;
  b.scans.write(b.tick, b.scan);
  b.release(m);
  EXPECT_EQ(m.stats().scans_bad, 1u);
  b.seq += 2;              // two scans lost on the bus
  b.send_scan(4000000);
  b.release(m);
  EXPECT_EQ(m.stats().scans_lost, 2u);
  EXPECT_EQ(m.state(), MapperState::Live);
  // A scan waiting for its pose is replaced by a newer one: counted.
  b.send_scan(5000000);
  b.release(m);
  ASSERT_EQ(m.state(), MapperState::WaitPose);
  b.send_scan(5100000);
  b.release(m);
  EXPECT_EQ(m.stats().scans_superseded, 1u);
  b.poses_until(5300000);
  b.release(m);
  EXPECT_EQ(m.state(), MapperState::Live);
  EXPECT_EQ(m.stats().scans_mapped, 2u);
}

TEST(Mapper, ClampsAnObstacleTooLargeForOneGaussian) {
  Bench b;
  MapperConfig cfg;
  cfg.restricted_level = 1.0;  // rho_max = 1/sqrt(pi e) = 0.342 m < 0.127 + 0.35
  Mapper m(b.history, cfg);
  m.scans.bind(b.scans);
  b.poses_until(2000000);
  for (int k = 0; k < 3; ++k) {
    b.send_scan(1000000 + k * 100000);
    b.release(m);
  }
  ASSERT_EQ(m.ptem().size(), 1);
  EXPECT_GE(m.stats().ptem_clamped, 1u);
  EXPECT_NEAR(m.ptem().gaussian(0).rho_m, ptem::max_boundary_radius_m(1.0), 1e-6);
}

TEST(Mapper, ThesisModeMapsTheGrowingCircle) {
  Bench b;
  MapperConfig cfg;
  cfg.mode = ClusterMode::ThesisGrowing;
  Mapper m(b.history, cfg);
  m.scans.bind(b.scans);
  b.poses_until(2000000);
  for (int k = 0; k < 3; ++k) {
    b.send_scan(1000000 + k * 100000);
    b.release(m);
  }
  ASSERT_EQ(m.tracks().size(), 1);
  const Track& t = m.tracks().track(0);
  // The circle enclosing the visible arc: in front of the centre (towards the
  // vehicle at Y = 2), and only as wide as the visible chord.
  std::printf("thesis mode: track at (%.4f, %.4f) r %.4f for a 0.127 m cylinder at (1, 3.5)\n",
              t.x_m, t.y_m, t.r_m);
  EXPECT_LT(t.y_m, 3.5 - 0.03);
  EXPECT_NEAR(t.x_m, 1.0, 0.05);  // (order-dependent growth: off to one side too)
  EXPECT_EQ(m.stats().last_clusters.circles, 1);
  EXPECT_TRUE(t.confirmed);
}

TEST(Mapper, AFixedMapIsKeptWhileScansStillBuildTracks) {
  Bench b;
  MapperConfig cfg;
  Mapper m(b.history, cfg);
  m.scans.bind(b.scans);
  const Eigen::Vector2d centres[] = {{2.74, 5.94}, {0.60, 6.15}};
  const double radii[] = {0.127, 0.2};
  EXPECT_EQ(m.fix_map(centres, radii, 2), 2u);
  EXPECT_TRUE(m.map_fixed());
  ASSERT_EQ(m.ptem().size(), 2);
  EXPECT_NEAR(m.ptem().gaussian(1).rho_m, 0.2 + cfg.vehicle_half_width_m + cfg.margin_m, 1e-12);
  b.poses_until(2000000);
  for (int k = 0; k < 4; ++k) {
    b.send_scan(1000000 + k * 100000);
    b.release(m);
  }
  EXPECT_EQ(m.stats().scans_mapped, 4u);
  EXPECT_EQ(m.tracks().confirmed_count(), 1u);  // the scene's cylinder, tracked
  ASSERT_EQ(m.ptem().size(), 2);                // but the PTEM is still the given one
  EXPECT_NEAR(m.ptem().gaussian(0).mu_x_m, 2.74, 1e-12);
}
