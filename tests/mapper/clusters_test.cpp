// Segmentation thresholds by hand, circle fits on arcs of known circles (also
// the near side of a cylinder with noise: not biased to the arc's centroid),
// wall pieces, and the thesis's growing circles with the corrected update.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "machines/mapper/clusters.hpp"
#include "tests/mapper/scan_sim.hpp"
#include "msg/units.hpp"

using namespace ugv;
using namespace ugv::mapper;
using namespace ugv::mapper::test;

namespace {

pose_history::PoseHistoryBuffer<384> g_history;
ScanPoints g_points;
msg::Scan g_scan;

const Trajectory kAtOrigin = [](double) { return TruePose{0.0, 0.0, 0.0}; };

void still_at_origin() {
  g_history.clear();
  fill_history(g_history, kAtOrigin, 0, 300000);
}

// Points from explicit ranges starting at `first_step` (0 = no return).
void scan_of(uint16_t first_step, const std::vector<uint16_t>& ranges) {
  g_scan = msg::Scan{};
  g_scan.start_us = 100000;
  g_scan.first_step = first_step;
  g_scan.last_step = static_cast<uint16_t>(first_step + ranges.size() - 1);
  g_scan.count = static_cast<uint16_t>(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) g_scan.range_mm[i] = ranges[i];
  ASSERT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points), TransformStatus::Ok);
}

void scan_world(const ScanWorld& w, Rng* rng, const Trajectory& traj = kAtOrigin) {
  synth_scan(g_scan, 100000, traj, w, rng);
  ASSERT_EQ(transform_scan(g_scan, g_history, TransformConfig{}, g_points), TransformStatus::Ok);
}

// Fills a ScanPoints directly with the given NF points (all valid).
void points_of(const std::vector<std::pair<double, double>>& p) {
  g_points = ScanPoints{};
  for (uint32_t& w : g_points.valid_bits) w = 0;
  g_points.count = static_cast<uint16_t>(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    g_points.x_um[i] = static_cast<int32_t>(std::lround(p[i].first * 1e6));
    g_points.y_um[i] = static_cast<int32_t>(std::lround(p[i].second * 1e6));
    g_points.valid_bits[i >> 5] |= 1u << (i & 31u);
  }
  g_points.valid = g_points.count;
}

uint16_t segments(Segment* out, uint16_t cap = 16) {
  uint16_t dropped = 0;
  return segment_scan(g_scan, g_points, SegmentConfig{}, out, cap, dropped);
}

}  // namespace

TEST(Segmentation, AdaptiveThresholdByHand) {
  still_at_origin();
  // Adjacent returns at 2 m: D_max = 2 sin(0.3516 deg)/sin(10 deg - 0.3516 deg)
  // + 3 * 10 mm = 0.07323 + 0.03 = 0.1032 m. A second return at 2.090 m is
  // 0.0909 m away (law of cosines): joined; at 2.110 m, 0.1107 m: a break.
  Segment s[16];
  scan_of(380, {2000, 2000, 2000, 2090, 2090, 2090});
  EXPECT_EQ(segments(s), 1);
  scan_of(380, {2000, 2000, 2000, 2110, 2110, 2110});
  ASSERT_EQ(segments(s), 2);
  EXPECT_EQ(s[0].first, 0);
  EXPECT_EQ(s[0].last, 2);
  EXPECT_EQ(s[1].first, 3);
  // Two steps apart (one return missing) the threshold grows to
  // 2 sin(0.7031 deg)/sin(9.297 deg) + 0.03 = 0.1819 m: 2.000 -> 2.150 m
  // (0.1521 m) stays joined across the hole, but breaks when adjacent.
  scan_of(380, {2000, 2000, 2000, 0, 2150, 2150, 2150});
  ASSERT_EQ(segments(s), 1);
  EXPECT_EQ(s[0].points, 6);
  scan_of(380, {2000, 2000, 2000, 2150, 2150, 2150});
  EXPECT_EQ(segments(s), 2);
  // The threshold grows with range: at 1 m the same 2.1 % step (1.000 ->
  // 1.050 m, 0.0501 m apart) is within 1 sin/sin + 0.03 = 0.0666 m.
  scan_of(380, {1000, 1000, 1000, 1050, 1050, 1050});
  EXPECT_EQ(segments(s), 1);
  // 29 missing steps (10.2 deg > lambda) always break, whatever the ranges.
  std::vector<uint16_t> r(35, 0);
  r[0] = r[1] = r[2] = 2000;
  r[32] = r[33] = r[34] = 2000;
  scan_of(380, r);
  EXPECT_EQ(segments(s), 2);
  // Fewer than three returns are not an obstacle.
  scan_of(380, {2000, 2000, 0, 0, 0, 3000, 3000, 3000});
  ASSERT_EQ(segments(s), 1);
  EXPECT_EQ(s[0].first, 5);
  // A full table counts what it cannot hold.
  scan_of(380, {1000, 1000, 1000, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2000, 2000, 2000});
  uint16_t dropped = 0;
  EXPECT_EQ(segment_scan(g_scan, g_points, SegmentConfig{}, s, 1, dropped), 1);
  EXPECT_EQ(dropped, 1);
}

TEST(Segmentation, TwoCylindersOneBehindTheOther) {
  still_at_origin();
  ScanWorld w;
  w.cylinders = {{2.0, 0.3, 0.127}, {2.6, 0.65, 0.127}};  // B partly hidden behind A
  scan_world(w, nullptr);
  Segment s[16];
  ASSERT_EQ(segments(s), 2);
  CircleFit a, b;
  ASSERT_EQ(fit_circle(g_points, s[0].first, s[0].last, 0, 0, FitConfig{}, a), FitStatus::Ok);
  ASSERT_EQ(fit_circle(g_points, s[1].first, s[1].last, 0, 0, FitConfig{}, b), FitStatus::Ok);
  // Scan order runs right to left: A (8.5 deg right) first... but B is further
  // right (14 deg); whichever comes first, each fits its own cylinder.
  const CircleFit& fa = std::fabs(a.x_m - 2.0) < 0.1 ? a : b;
  const CircleFit& fb = std::fabs(a.x_m - 2.0) < 0.1 ? b : a;
  EXPECT_NEAR(fa.x_m, 2.0, 2e-3);
  EXPECT_NEAR(fa.y_m, 0.3, 2e-3);
  EXPECT_NEAR(fa.r_m, 0.127, 2e-3);
  EXPECT_NEAR(fb.x_m, 2.6, 5e-3);
  EXPECT_NEAR(fb.y_m, 0.65, 5e-3);
  EXPECT_NEAR(fb.r_m, 0.127, 5e-3);
}

TEST(CircleFit, ExactArcsOfKnownCircles) {
  // 60 deg and 150 deg arcs of the circle (5, -3), R 0.2, seen from the origin
  // side (the arc faces the sensor at the origin).
  for (double span_deg : {60.0, 150.0}) {
    std::vector<std::pair<double, double>> p;
    const double mid = std::atan2(3.0, -5.0);  // direction from the centre to the sensor
    for (int k = 0; k <= 30; ++k) {
      const double a = mid + (k / 30.0 - 0.5) * span_deg * kDeg;
      p.push_back({5.0 + 0.2 * std::cos(a), -3.0 + 0.2 * std::sin(a)});
    }
    points_of(p);
    CircleFit f;
    ASSERT_EQ(fit_circle(g_points, 0, 30, 0, 0, FitConfig{}, f), FitStatus::Ok);
    EXPECT_NEAR(f.x_m, 5.0, 1e-5);
    EXPECT_NEAR(f.y_m, -3.0, 1e-5);
    EXPECT_NEAR(f.r_m, 0.2, 1e-5);
    EXPECT_LT(f.rms_m, 1e-5);
    EXPECT_EQ(f.points, 31);
    EXPECT_EQ(f.stride, 1);
  }
  // 201 points: fitted on every 4th (51 <= 64), just as exactly.
  std::vector<std::pair<double, double>> p;
  for (int k = 0; k <= 200; ++k) {
    const double a = msg::kPi / 2 + (k / 200.0 - 0.5) * 120 * kDeg;
    p.push_back({-1.0 + 0.3 * std::cos(a), 2.0 + 0.3 * std::sin(a)});
  }
  points_of(p);
  CircleFit f;
  ASSERT_EQ(fit_circle(g_points, 0, 200, -1.0, 4.0, FitConfig{}, f), FitStatus::Ok);
  EXPECT_EQ(f.stride, 4);
  EXPECT_EQ(f.points, 51);
  EXPECT_NEAR(f.x_m, -1.0, 1e-5);
  EXPECT_NEAR(f.y_m, 2.0, 1e-5);
  EXPECT_NEAR(f.r_m, 0.3, 1e-5);
}

TEST(CircleFit, NearSideOfACylinderWithNoiseIsNotBiasedToTheArc) {
  // The URG sees the near side of a 0.127 m cylinder 1 m ahead: about 100 deg
  // of arc. Over 300 noisy scans (sigma 10 mm, 1 mm quantisation), the fitted
  // centre must sit at the true centre, not at the visible arc's centroid
  // (which is ~R * 0.6 towards the sensor).
  still_at_origin();
  ScanWorld w;
  w.cylinders = {{1.0, 0.0, 0.127}};
  w.noise_m = 0.01;
  Rng rng(0x5EED0001);
  double fit_dx = 0, fit_dy = 0, fit_dr = 0, fit_e2 = 0;
  double kasa_dx = 0, kasa_dr = 0, cen_dx = 0;
  int n = 0;
  for (int trial = 0; trial < 300; ++trial) {
    scan_world(w, &rng);
    Segment s[16];
    uint16_t dropped = 0;
    const uint16_t ns = segment_scan(g_scan, g_points, SegmentConfig{}, s, 16, dropped);
    ASSERT_GE(ns, 1);
    // The largest segment is the cylinder (edge returns may split off).
    uint16_t best = 0;
    for (uint16_t k = 1; k < ns; ++k) if (s[k].points > s[best].points) best = k;
    CircleFit f;
    ASSERT_EQ(fit_circle(g_points, s[best].first, s[best].last, 0, 0, FitConfig{}, f),
              FitStatus::Ok);
    double cx = 0;
    int m = 0;
    for (uint16_t i = s[best].first; i <= s[best].last; ++i) {
      if (!g_points.is_valid(i)) continue;
      cx += g_points.x_m(i);
      ++m;
    }
    cx /= m;
    fit_dx += f.x_m - 1.0;
    fit_dy += f.y_m;
    fit_dr += f.r_m - 0.127;
    fit_e2 += (f.x_m - 1.0) * (f.x_m - 1.0) + f.y_m * f.y_m;
    kasa_dx += f.kasa_x_m - 1.0;
    kasa_dr += f.kasa_r_m - 0.127;
    cen_dx += cx - 1.0;
    ++n;
  }
  std::printf("near side of R 0.127 m at 1 m, %d noisy scans (mean errors):\n", n);
  std::printf("  hyper fit    : centre dx %+.4f dy %+.4f m (rms %.4f), radius %+.4f m\n",
              fit_dx / n, fit_dy / n, std::sqrt(fit_e2 / n), fit_dr / n);
  std::printf("  Kasa start   : centre dx %+.4f m, radius %+.4f m\n", kasa_dx / n, kasa_dr / n);
  std::printf("  arc centroid : centre dx %+.4f m\n", cen_dx / n);
  EXPECT_LT(std::fabs(fit_dx / n), 0.005);
  EXPECT_LT(std::fabs(fit_dy / n), 0.005);
  EXPECT_LT(std::fabs(fit_dr / n), 0.005);
  EXPECT_LT(cen_dx / n, -0.06);  // the centroid is well in front of the centre
}

TEST(CircleFit, RefusesWhatIsNotACylinder) {
  CircleFit f;
  points_of({{1.0, 0.0}, {1.0, 0.1}});
  EXPECT_EQ(fit_circle(g_points, 0, 1, 0, 0, FitConfig{}, f), FitStatus::TooFew);
  // Collinear: a straight wall.
  points_of({{2.0, -0.2}, {2.0, -0.1}, {2.0, 0.0}, {2.0, 0.1}, {2.0, 0.2}});
  const FitStatus line = fit_circle(g_points, 0, 4, 0, 0, FitConfig{}, f);
  EXPECT_TRUE(line == FitStatus::Degenerate || line == FitStatus::TooLarge) << fit_status_name(line);
  points_of({{1.0, 1.0}, {1.0, 1.0}, {1.0, 1.0}});
  EXPECT_EQ(fit_circle(g_points, 0, 2, 0, 0, FitConfig{}, f), FitStatus::Degenerate);
  // A gentle bend of radius 2 m: a wall, not an obstacle of 0.5 m or less.
  std::vector<std::pair<double, double>> p;
  for (int k = -10; k <= 10; ++k) p.push_back({4.0 - 2.0 * std::cos(k * 0.03), 2.0 * std::sin(k * 0.03)});
  points_of(p);
  EXPECT_EQ(fit_circle(g_points, 0, 20, 0, 0, FitConfig{}, f), FitStatus::TooLarge);
  // The inside of a 0.4 m ring around the sensor: concave.
  p.clear();
  for (int k = -10; k <= 10; ++k) p.push_back({0.4 * std::cos(k * 0.05), 0.4 * std::sin(k * 0.05)});
  points_of(p);
  EXPECT_EQ(fit_circle(g_points, 0, 20, 0, 0, FitConfig{}, f), FitStatus::Concave);
  // A zigzag of +-4 cm around a 0.2 m circle: not a clean surface.
  p.clear();
  for (int k = -10; k <= 10; ++k) {
    const double a = msg::kPi + k * 0.12;
    const double r = 0.2 + ((k & 1) != 0 ? 0.04 : -0.04);
    p.push_back({3.0 + r * std::cos(a), r * std::sin(a)});
  }
  points_of(p);
  EXPECT_EQ(fit_circle(g_points, 0, 20, 0, 0, FitConfig{}, f), FitStatus::PoorFit);
  EXPECT_STREQ(fit_status_name(FitStatus::PoorFit), "poor_fit");
}

TEST(Observations, CylinderAndWallPieces) {
  still_at_origin();
  ScanWorld w;
  // A "wall": the near side of a 50 m circle is straight to 2 mm over 1.4 m;
  // it runs across the front at X = 2.5, from Y = -0.7 to 0.7 (it hides
  // nothing else). A cylinder to the left at (1.5, -1.5).
  w.cylinders = {{52.5, 0.0, 50.0}, {1.5, -1.5, 0.127}};
  scan_world(w, nullptr);
  Observation obs[48];
  ClusterStats stats;
  const uint16_t n = breakpoint_observations(g_scan, g_points, ClusterConfig{}, obs, 48, stats);
  EXPECT_EQ(stats.circles, 1);
  EXPECT_EQ(stats.walls, 1);
  int cylinders = 0;
  int pieces = 0;
  for (uint16_t k = 0; k < n; ++k) {
    if (obs[k].wall) {
      ++pieces;
      // On the wall (X = 2.5 m at Y = 0, curving 50 m away), no bigger than
      // half a piece plus the spread of its points.
      const double wall_x = 52.5 - std::sqrt(50.0 * 50.0 - obs[k].y_m * obs[k].y_m);
      EXPECT_NEAR(obs[k].x_m, wall_x, 0.01);
      EXPECT_LE(obs[k].r_m, 0.16);
    } else {
      ++cylinders;
      EXPECT_NEAR(obs[k].x_m, 1.5, 2e-3);
      EXPECT_NEAR(obs[k].y_m, -1.5, 2e-3);
      EXPECT_NEAR(obs[k].r_m, 0.127, 2e-3);
    }
  }
  EXPECT_EQ(cylinders, 1);
  EXPECT_GE(pieces, 3);  // the wall is seen over several metres
  // A table too small: what does not fit is counted.
  const uint16_t few = breakpoint_observations(g_scan, g_points, ClusterConfig{}, obs, 2, stats);
  EXPECT_EQ(few, 2);
  EXPECT_EQ(stats.observations_dropped, n - 2);
}

TEST(ThesisClusters, CorrectedUpdateKeepsTheOldCentre) {
  // C = (10, 10), r = 0.1, P = (10.3, 10): the far point Q = (9.9, 10), so the
  // new circle has QP for diameter: C' = (10.1, 10), r' = 0.2.
  GrowingCircle c{10.0, 10.0, 0.1, 1};
  grow_circle(c, 10.3, 10.0);
  EXPECT_NEAR(c.x_m, 10.1, 1e-12);
  EXPECT_NEAR(c.y_m, 10.0, 1e-12);
  EXPECT_NEAR(c.r_m, 0.2, 1e-12);
  EXPECT_EQ(c.points, 2);
  // The thesis's printed update, X_c = (X_p + X_2)/2 with X_p = r1 cos(alpha)
  // (no old centre), would have put the centre at (-0.1 + 10.3)/2 = 5.1.
  EXPECT_GT(std::fabs(c.x_m - 5.1), 5.0);
  // A point already inside changes nothing.
  grow_circle(c, 10.0, 10.1);
  EXPECT_NEAR(c.x_m, 10.1, 1e-12);
  EXPECT_NEAR(c.r_m, 0.2, 1e-12);
  // A diagonal case: C = (0, 0), r = 1, P = (3, 4) (d = 5): Q = (-0.6, -0.8),
  // C' = (1.2, 1.6), r' = 3.
  GrowingCircle d{0.0, 0.0, 1.0, 1};
  grow_circle(d, 3.0, 4.0);
  EXPECT_NEAR(d.x_m, 1.2, 1e-12);
  EXPECT_NEAR(d.y_m, 1.6, 1e-12);
  EXPECT_NEAR(d.r_m, 3.0, 1e-12);
}

TEST(ThesisClusters, EveryPointStaysEnclosed) {
  Rng rng(42);
  GrowingCircle c{0.0, 0.0, 0.05, 1};
  std::vector<std::pair<double, double>> seen = {{0.0, 0.0}};
  for (int k = 0; k < 200; ++k) {
    const double x = 0.5 * rng.normal();
    const double y = 0.5 * rng.normal();
    const double r_before = c.r_m;
    grow_circle(c, x, y);
    EXPECT_GE(c.r_m, r_before);
    seen.push_back({x, y});
    for (const auto& p : seen) {
      ASSERT_LE(std::hypot(p.first - c.x_m, p.second - c.y_m), c.r_m + 1e-9);
    }
  }
}

TEST(ThesisClusters, GrowsAlongAWallWithoutBoundAndJoinsNeighbours) {
  // 81 points 5 cm apart along a 4 m wall: each is within C_r of the growing
  // circle's boundary, so one circle swallows the wall: radius ~2 m.
  std::vector<std::pair<double, double>> p;
  for (int k = 0; k <= 80; ++k) p.push_back({3.0, -2.0 + 0.05 * k});
  points_of(p);
  GrowingCircle circles[8];
  uint16_t forced = 0;
  ASSERT_EQ(growing_circles(g_points, GrowingConfig{}, circles, 8, forced), 1);
  EXPECT_NEAR(circles[0].r_m, 2.0, 0.05);
  EXPECT_NEAR(circles[0].y_m, 0.0, 0.05);
  EXPECT_EQ(circles[0].points, 81);
  // Two tight groups 2 m apart stay two circles; 0.3 m apart (less than C_r
  // boundary to boundary) they become one.
  points_of({{2.0, 0.0}, {2.0, 0.02}, {2.0, 2.0}, {2.0, 2.02}});
  ASSERT_EQ(growing_circles(g_points, GrowingConfig{}, circles, 8, forced), 2);
  points_of({{2.0, 0.0}, {2.0, 0.02}, {2.0, 0.9}, {2.0, 0.92}, {2.0, 0.35}});
  ASSERT_EQ(growing_circles(g_points, GrowingConfig{}, circles, 8, forced), 1);
  for (const auto& q : std::vector<std::pair<double, double>>{{2.0, 0.0}, {2.0, 0.92}}) {
    EXPECT_LE(std::hypot(q.first - circles[0].x_m, q.second - circles[0].y_m), circles[0].r_m + 1e-9);
  }
  // A full table: a far point joins the nearest circle, counted.
  points_of({{1.0, 0.0}, {5.0, 0.0}, {9.0, 0.0}});
  EXPECT_EQ(growing_circles(g_points, GrowingConfig{}, circles, 2, forced), 2);
  EXPECT_EQ(forced, 1);
  // enclose_circles: one inside the other, and apart.
  GrowingCircle a{0.0, 0.0, 1.0, 1};
  enclose_circles(a, GrowingCircle{0.2, 0.0, 0.5, 1});
  EXPECT_NEAR(a.r_m, 1.0, 1e-12);
  GrowingCircle small{0.2, 0.0, 0.1, 1};
  enclose_circles(small, GrowingCircle{0.0, 0.0, 1.0, 1});
  EXPECT_NEAR(small.r_m, 1.0, 1e-12);
  EXPECT_NEAR(small.x_m, 0.0, 1e-12);
  GrowingCircle l{0.0, 0.0, 1.0, 1};
  enclose_circles(l, GrowingCircle{4.0, 0.0, 1.0, 1});  // spans -1 .. 5
  EXPECT_NEAR(l.x_m, 2.0, 1e-12);
  EXPECT_NEAR(l.r_m, 3.0, 1e-12);
  EXPECT_EQ(l.points, 2);
}

TEST(ThesisClusters, ACylinderComesOutAsItsVisibleChordNotItsCentre) {
  // For comparison with the fit: the growing circle encloses the visible arc,
  // so its centre sits in front of the true centre and its radius is about
  // half the visible chord.
  still_at_origin();
  ScanWorld w;
  w.cylinders = {{1.0, 0.0, 0.127}};
  scan_world(w, nullptr);
  GrowingCircle circles[8];
  uint16_t forced = 0;
  ASSERT_EQ(growing_circles(g_points, GrowingConfig{}, circles, 8, forced), 1);
  std::printf("thesis circle for R 0.127 m at (1, 0): centre (%.4f, %.4f), radius %.4f\n",
              circles[0].x_m, circles[0].y_m, circles[0].r_m);
  EXPECT_LT(circles[0].x_m, 0.97);  // in front of the true centre
  for (uint16_t i = 0; i < g_points.count; ++i) {
    if (!g_points.is_valid(i)) continue;
    EXPECT_LE(std::hypot(g_points.x_m(i) - circles[0].x_m, g_points.y_m(i) - circles[0].y_m),
              circles[0].r_m + 1e-6);
  }
}
