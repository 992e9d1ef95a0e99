// Exact ray casting and footprint clearances against geometry worked by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hostsim/world/geometry.hpp"

namespace w = ugv::hostsim::world;
namespace msg = ugv::msg;
using w::Vector2d;

TEST(HostsimGeometry, RayMeetsCircleAtItsNearSide) {
  const w::Circle c{{2.0, 0.0}, 0.127};
  const auto t = w::ray_circle_m({0, 0}, {1, 0}, c);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.0 - 0.127, 1e-12);
  // Off-axis: a chord at lateral offset d is hit at sqrt(D² - d²)... from the tangent geometry.
  const w::Circle off{{3.0, 0.1}, 0.2};
  const auto t2 = w::ray_circle_m({0, 0}, {1, 0}, off);
  ASSERT_TRUE(t2);
  EXPECT_NEAR(*t2, 3.0 - std::sqrt(0.2 * 0.2 - 0.1 * 0.1), 1e-12);
}

TEST(HostsimGeometry, RayMissesCircleBehindOrBeside) {
  const w::Circle c{{2.0, 0.0}, 0.5};
  EXPECT_FALSE(w::ray_circle_m({0, 0}, {-1, 0}, c));  // behind
  EXPECT_FALSE(w::ray_circle_m({0, 0}, {0, 1}, c));   // beside
  EXPECT_FALSE(w::ray_circle_m({0, 0.6}, {1, 0}, c));  // passes at 0.6 > r
  // Grazing at exactly r: one touching point.
  const auto g = w::ray_circle_m({0, 0.5}, {1, 0}, c);
  ASSERT_TRUE(g);
  EXPECT_NEAR(*g, 2.0, 1e-6);
  // From inside: the exit.
  const auto in = w::ray_circle_m({2, 0}, {1, 0}, c);
  ASSERT_TRUE(in);
  EXPECT_NEAR(*in, 0.5, 1e-12);
}

TEST(HostsimGeometry, RayMeetsSegment) {
  const w::Segment s{{3, -1}, {3, 1}};
  const auto t = w::ray_segment_m({0, 0}, {1, 0}, s);
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(*t, 3.0);
  const Vector2d d = w::direction(std::atan2(1.0, 3.0));  // through the end (3, 1)
  const auto end = w::ray_segment_m({0, 0}, d, s);
  ASSERT_TRUE(end);
  EXPECT_NEAR(*end, std::sqrt(10.0), 1e-12);
  EXPECT_FALSE(w::ray_segment_m({0, 0}, w::direction(std::atan2(1.01, 3.0)), s));
  EXPECT_FALSE(w::ray_segment_m({0, 0}, {-1, 0}, s));
  // Along the segment's own line: the nearer end.
  const auto along = w::ray_segment_m({3, -3}, {0, 1}, s);
  ASSERT_TRUE(along);
  EXPECT_DOUBLE_EQ(*along, 2.0);
}

TEST(HostsimGeometry, ObstaclesCastReturnsTheNearestWithinRange) {
  w::Obstacles o;
  o.cylinders = {{{3, 0}, 0.2}, {{2, 0}, 0.1}};
  o.walls = {{{5, -1}, {5, 1}}};
  EXPECT_NEAR(*o.cast_m({0, 0}, 0.0, 4.0), 1.9, 1e-12);
  EXPECT_FALSE(o.cast_m({0, 0}, 0.0, 1.8));
  EXPECT_NEAR(*o.cast_m({2.5, 0.5}, 0.0, 4.0), 2.5, 1e-12);  // misses both cylinders, meets the wall
}

TEST(HostsimGeometry, BodyToWorldFollowsDesignFrame) {
  // θ = 90° (facing east): body forward is +Y, body right is −X (south).
  const msg::Pose p{1.0, 2.0, std::numbers::pi / 2};
  const Vector2d f = w::to_world(p, {1, 0});
  EXPECT_NEAR(f.x(), 1.0, 1e-12);
  EXPECT_NEAR(f.y(), 3.0, 1e-12);
  const Vector2d r = w::to_world(p, {0, 1});
  EXPECT_NEAR(r.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.y(), 2.0, 1e-12);
}

TEST(HostsimGeometry, FootprintClearanceToCircle) {
  const w::Footprint f{0.6, 0.5};
  const msg::Pose p{0, 0, 0};
  // Ahead: the front face is at x = 0.3.
  EXPECT_NEAR(w::footprint_circle_clearance_m(p, f, {{1.0, 0.0}, 0.2}), 0.5, 1e-12);
  // To the right: the side at y = 0.25.
  EXPECT_NEAR(w::footprint_circle_clearance_m(p, f, {{0.0, 1.0}, 0.2}), 0.55, 1e-12);
  // Off the front-right corner (0.3, 0.25).
  EXPECT_NEAR(w::footprint_circle_clearance_m(p, f, {{0.6, 0.65}, 0.1}), 0.5 - 0.1, 1e-12);
  // Overlapping: negative.
  EXPECT_LT(w::footprint_circle_clearance_m(p, f, {{0.35, 0.0}, 0.1}), 0.0);
  EXPECT_NEAR(w::footprint_circle_clearance_m(p, f, {{0.35, 0.0}, 0.1}), -0.05, 1e-12);
  // Rotated 90°: the length now lies along Y, so a circle 0.5 m east clears the front by 0.2 − r.
  const msg::Pose east{0, 0, std::numbers::pi / 2};
  EXPECT_NEAR(w::footprint_circle_clearance_m(east, f, {{0.0, 0.5}, 0.1}), 0.1, 1e-12);
}

TEST(HostsimGeometry, FootprintClearanceToSegment) {
  const w::Footprint f{0.6, 0.5};
  const msg::Pose p{0, 0, 0};
  EXPECT_NEAR(w::footprint_segment_clearance_m(p, f, {{1.0, -2.0}, {1.0, 2.0}}), 0.7, 1e-12);
  EXPECT_EQ(w::footprint_segment_clearance_m(p, f, {{0.0, -2.0}, {0.0, 2.0}}), 0.0);  // crosses
  EXPECT_EQ(w::footprint_segment_clearance_m(p, f, {{-0.1, 0.0}, {0.1, 0.0}}), 0.0);  // inside
  // A segment whose nearest point is its end, off the corner.
  EXPECT_NEAR(w::footprint_segment_clearance_m(p, f, {{0.6, 0.65}, {2.0, 2.0}}), 0.5, 1e-12);
  // Corner nearest to the segment's interior: a diagonal line past the front-left corner (0.3, −0.25).
  const double d = w::footprint_segment_clearance_m(p, f, {{1.3, -0.25}, {0.3, -1.25}});
  EXPECT_NEAR(d, 1.0 / std::sqrt(2.0), 1e-12);
}
