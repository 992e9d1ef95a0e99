// Obstacle tracks: averaging, confirmation, fading only when the track should
// have been seen, forgetting, merging, the local-map radius and the full table.
#include <gtest/gtest.h>

#include <cmath>

#include "machines/mapper/tracks.hpp"
#include "tests/mapper/scan_sim.hpp"

using namespace ugv;
using namespace ugv::mapper;
using namespace ugv::mapper::test;

namespace {

pose_history::PoseHistoryBuffer<384> g_history;
ScanPoints g_points;
msg::Scan g_scan;

// The vehicle at (x, y) facing north; one scan of world w.
void scan_from(double x, double y, const ScanWorld& w) {
  const Trajectory traj = [=](double) { return TruePose{x, y, 0.0}; };
  g_history.clear();
  fill_history(g_history, traj, 0, 300000);
  synth_scan(g_scan, 100000, traj, w, nullptr);
  ASSERT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points), TransformStatus::Ok);
}

Observation obs(double x, double y, double r, double sd = 0.01) {
  return make_observation(x, y, r, sd * sd, sd * sd, false);
}

}  // namespace

TEST(Tracks, AveragesConfirmsAndNarrows) {
  TrackTable t;
  ScanWorld w;
  w.cylinders = {{2.0, 0.5, 0.1}};
  scan_from(0, 0, w);
  // Three observations 1 cm either side of the truth, equal weights: the
  // information-weighted mean of (2.01, 1.99, 2.00) is 2.000.
  const double xs[] = {2.01, 1.99, 2.00};
  for (int k = 0; k < 3; ++k) {
    const Observation o = obs(xs[k], 0.5, 0.1);
    t.update(&o, 1, g_scan, g_points);
    ASSERT_EQ(t.size(), 1);
    EXPECT_EQ(t.track(0).confirmed, k == 2) << k;
  }
  // First 2.01; then K = v/(v+v) = 1/2 (+ process noise) -> ~2.000; then 1/3.
  EXPECT_NEAR(t.track(0).x_m, 2.0, 2e-4);
  EXPECT_NEAR(t.track(0).y_m, 0.5, 1e-6);
  EXPECT_LT(t.track(0).var_centre_m2, 0.4 * 1e-4);  // ~1e-4/3 + process noise
  EXPECT_EQ(t.track(0).hits, 3);
  // Confidence 0.3 -> 0.51 -> 0.657.
  EXPECT_NEAR(t.track(0).confidence, 0.657, 1e-6);
  EXPECT_EQ(t.confirmed_count(), 1);
  EXPECT_EQ(t.stats().created, 1u);
  EXPECT_EQ(t.stats().updated, 2u);
}

TEST(Tracks, OutsideTheGateIsANewTrack) {
  TrackTable t;
  ScanWorld w;
  scan_from(0, 0, w);
  const Observation a[2] = {obs(2.0, 0.0, 0.1), obs(2.0, 0.31, 0.1)};  // gate 0.3 m
  t.update(a, 2, g_scan, g_points);
  EXPECT_EQ(t.size(), 2);
  const Observation b = obs(2.0, 0.29, 0.1);  // nearer the second: updates it
  t.update(&b, 1, g_scan, g_points);
  EXPECT_EQ(t.size(), 2);
  EXPECT_EQ(t.stats().created, 2u);
}

TEST(Tracks, FadesOnlyWhenItShouldHaveBeenSeen) {
  TrackConfig cfg;
  TrackTable t(cfg);
  ScanWorld empty;  // no echoes at all
  scan_from(0, 0, empty);
  // In view (14 deg right, 2 m), behind the vehicle, and beyond the range.
  const Observation a[3] = {obs(2.0, 0.5, 0.1), obs(-2.0, 0.0, 0.1), obs(3.85, 0.0, 0.1)};
  t.update(a, 3, g_scan, g_points);
  EXPECT_EQ(t.size(), 3);
  EXPECT_EQ(t.visibility(2.0, 0.5, 0.1, g_scan, g_points), TrackTable::Visibility::Visible);
  EXPECT_EQ(t.visibility(-2.0, 0.0, 0.1, g_scan, g_points), TrackTable::Visibility::OutOfView);
  EXPECT_EQ(t.visibility(3.85, 0.0, 0.1, g_scan, g_points), TrackTable::Visibility::OutOfView);
  // Half hidden by the edge of the field of view (-119.5 deg): not judged.
  EXPECT_EQ(t.visibility(-1.0, -1.75, 0.1, g_scan, g_points), TrackTable::Visibility::OutOfView);
  // Empty scans: 0.3 * 0.7^n drops below 0.1 at n = 4 (0.103 after 3).
  for (int n = 1; n <= 3; ++n) {
    t.update(nullptr, 0, g_scan, g_points);
    EXPECT_EQ(t.size(), 3) << n;
  }
  t.update(nullptr, 0, g_scan, g_points);
  ASSERT_EQ(t.size(), 2);
  EXPECT_EQ(t.stats().forgotten, 1u);
  EXPECT_EQ(t.stats().faded, 4u);
  // The two that could not be seen keep their confidence.
  for (uint8_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t.track(i).confidence, 0.3, 1e-7);
}

TEST(Tracks, AnOccludedTrackIsKept) {
  TrackTable t;
  ScanWorld w;
  w.cylinders = {{1.0, 0.25, 0.127}};  // on the line of sight to (2, 0.5)
  scan_from(0, 0, w);
  EXPECT_EQ(t.visibility(2.0, 0.5, 0.1, g_scan, g_points), TrackTable::Visibility::Occluded);
  const Observation a = obs(2.0, 0.5, 0.1);
  t.update(&a, 1, g_scan, g_points);
  for (int n = 0; n < 20; ++n) t.update(nullptr, 0, g_scan, g_points);
  ASSERT_EQ(t.size(), 1);
  EXPECT_NEAR(t.track(0).confidence, 0.3, 1e-7);
  EXPECT_EQ(t.stats().occluded, 20u);
  // A return just behind the track's near side is the track itself, not an
  // occluder: (2, 0.25) seen through (1, 0.125)... the near side of a circle at
  // the occluder's own place is not occluded by it.
  EXPECT_EQ(t.visibility(1.0, 0.25, 0.127, g_scan, g_points), TrackTable::Visibility::Visible);
}

TEST(Tracks, LeavesTheLocalMapBeyondKeepRadius) {
  TrackTable t;
  ScanWorld empty;
  scan_from(0, 0, empty);
  const Observation a = obs(-3.0, 0.0, 0.1);  // behind: never faded
  t.update(&a, 1, g_scan, g_points);
  scan_from(5.1, 0, empty);  // 8.1 m away now
  t.update(nullptr, 0, g_scan, g_points);
  EXPECT_EQ(t.size(), 0);
  EXPECT_EQ(t.stats().left_map, 1u);
}

TEST(Tracks, MergesTracksThatConverge) {
  TrackTable t;
  ScanWorld empty;
  scan_from(0, 0, empty);
  // Two tracks 0.35 m apart (outside the 0.3 m gate). A precise observation at
  // 0.2 goes to the nearer second track (0.15 away) and pulls it to ~0.21; one
  // at 0.1 goes to the first (0.1 away vs 0.109) and pulls it to ~0.094: now
  // 0.115 m apart, closer than merge_m (0.15 m), so they are one obstacle.
  const Observation a[2] = {obs(-2.0, 0.0, 0.1, 0.02), obs(-2.0, 0.35, 0.1, 0.02)};
  t.update(a, 2, g_scan, g_points);
  ASSERT_EQ(t.size(), 2);
  const Observation b = obs(-2.0, 0.2, 0.1, 0.005);
  t.update(&b, 1, g_scan, g_points);
  ASSERT_EQ(t.size(), 2);
  const Observation c = obs(-2.0, 0.1, 0.1, 0.005);
  t.update(&c, 1, g_scan, g_points);
  ASSERT_EQ(t.size(), 1);
  EXPECT_EQ(t.stats().merged, 1u);
  EXPECT_GT(t.track(0).y_m, 0.09);
  EXPECT_LT(t.track(0).y_m, 0.21);
  EXPECT_EQ(t.track(0).hits, 4);
}

TEST(Tracks, AFullTableEvictsTheLeastConfident) {
  TrackTable t;
  ScanWorld empty;
  scan_from(0, 0, empty);
  // 32 tracks behind the vehicle (never faded), 0.5 m apart; the one at
  // index 7 gets more hits, then 31 others one each more, leaving track 20 the
  // least confident.
  Observation row[TrackTable::kCapacity];
  for (int k = 0; k < TrackTable::kCapacity; ++k) row[k] = obs(-1.0 - 0.5 * (k % 8), -2.0 + 0.5 * (k / 8), 0.1);
  t.update(row, TrackTable::kCapacity, g_scan, g_points);
  ASSERT_EQ(t.size(), TrackTable::kCapacity);
  Observation again[TrackTable::kCapacity - 1];
  int m = 0;
  for (int k = 0; k < TrackTable::kCapacity; ++k) {
    if (k != 20) again[m++] = row[k];
  }
  t.update(again, static_cast<uint16_t>(m), g_scan, g_points);
  const Observation fresh = obs(-2.0, 3.0, 0.1);
  t.update(&fresh, 1, g_scan, g_points);
  EXPECT_EQ(t.size(), TrackTable::kCapacity);
  EXPECT_EQ(t.stats().evicted, 1u);
  bool has_fresh = false;
  bool has_20 = false;
  for (uint8_t i = 0; i < t.size(); ++i) {
    const Track& tr = t.track(i);
    if (std::fabs(tr.x_m - (-2.0)) < 1e-6 && std::fabs(tr.y_m - 3.0) < 1e-6) has_fresh = true;
    if (std::fabs(tr.x_m - row[20].x_m) < 1e-6 && std::fabs(tr.y_m - row[20].y_m) < 1e-6) has_20 = true;
  }
  EXPECT_TRUE(has_fresh);
  EXPECT_FALSE(has_20);
}

TEST(Tracks, AnOutlyingRadiusIsRefusedUntilItPersists) {
  TrackTable t;
  ScanWorld w;
  w.cylinders = {{2.0, 0.5, 0.127}};
  scan_from(0, 0, w);
  // Twenty fits of r = 0.127 ± 1 cm: confirmed, radius variance ~1e-4/20.
  for (int k = 0; k < 20; ++k) {
    const Observation o = obs(2.0, 0.5, 0.127);
    t.update(&o, 1, g_scan, g_points);
  }
  ASSERT_EQ(t.size(), 1);
  ASSERT_TRUE(t.track(0).confirmed);
  const double var = t.track(0).var_radius_m2;
  // A fit claiming r = 0.028 with σ = 4.3 mm (what a few points at an edge gave
  // in simulation): innovation 0.099 m against 4·sqrt(var + 1.8e−5) ≈ 0.019 m.
  const Observation edge = make_observation(2.0, 0.5, 0.028, 1e-4, 1.83e-5, false);
  t.update(&edge, 1, g_scan, g_points);
  EXPECT_NEAR(t.track(0).r_m, 0.127, 1e-6);
  EXPECT_EQ(t.stats().radius_outliers, 1u);
  EXPECT_EQ(t.track(0).hits, 21);  // still a hit
  // Without the gate the Kalman gain var/(var + 1.83e−5) would have pulled it.
  EXPECT_GT(var / (var + 1.83e-5) * (0.127 - 0.028), 0.01);
  // A consistent fit in between resets the run of outliers.
  const Observation good = obs(2.0, 0.5, 0.127);
  t.update(&good, 1, g_scan, g_points);
  EXPECT_EQ(t.track(0).radius_outliers, 0);
  // Ten in a row: the evidence wins, the track takes the latest radius.
  const Observation post = make_observation(2.0, 0.5, 0.2, 1e-4, 1e-5, false);
  for (int k = 0; k < 9; ++k) t.update(&post, 1, g_scan, g_points);
  EXPECT_NEAR(t.track(0).r_m, 0.127, 1e-6);
  t.update(&post, 1, g_scan, g_points);
  EXPECT_NEAR(t.track(0).r_m, 0.2, 1e-6);
  EXPECT_EQ(t.stats().radius_resets, 1u);
  EXPECT_EQ(t.stats().radius_outliers, 11u);
}
