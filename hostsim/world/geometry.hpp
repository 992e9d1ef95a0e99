#pragma once
// Plane geometry in the navigation frame (docs/design.md §4): X north, Y east,
// heading θ clockwise from X. Obstacles are cylinders (circles) and walls
// (segments); rays are cast exactly against them, and the vehicle's footprint
// is an oriented rectangle checked against both.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>
#include "msg/messages.hpp"

namespace ugv::hostsim::world {

using Vector2d = Eigen::Vector2d;

// Unit vector of a world bearing (θ + α for a body bearing α, positive right).
Vector2d direction(double bearing_rad);
// p_NF = p_v + R(θ) p_body, body x forward, y right.
Vector2d to_world(const msg::Pose& pose, const Vector2d& body_m);

struct Circle {
  Vector2d centre_m;
  double radius_m;
};

struct Segment {
  Vector2d a_m;
  Vector2d b_m;
};

// Vehicle outline: a rectangle centred on the pose, length along the heading.
struct Footprint {
  double length_m;
  double width_m;
};

// Distance along a ray (origin, unit direction) to where it first meets the
// circle's boundary, or nothing. From inside the circle, the exit point.
inline std::optional<double> ray_circle_m(const Vector2d& origin, const Vector2d& dir, const Circle& c) {
  // |o + t d - c|² = r² with |d| = 1: t² + 2 b t + k = 0.
  const Vector2d oc = origin - c.centre_m;
  const double b = oc.dot(dir);
  const double k = oc.squaredNorm() - c.radius_m * c.radius_m;
  const double disc = b * b - k;
  if (disc < 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  if (k > 0.0) {  // outside: both roots share a sign, positive only when heading towards it
    if (b >= 0.0) return std::nullopt;
    return k / (-b + root);  // = -b - root, without its cancellation on a grazing ray
  }
  return -b + root;  // inside or on the boundary: the exit
}
// Distance along the ray to the segment, or nothing (a ray along the segment's
// own line counts as a hit at the nearer end).
std::optional<double> ray_segment_m(const Vector2d& origin, const Vector2d& dir, const Segment& s);

double point_segment_distance_m(const Vector2d& p, const Segment& s);
// Distance from a point to the footprint at pose (0 inside it).
double point_footprint_distance_m(const Vector2d& p, const msg::Pose& pose, const Footprint& f);
// The corners in order front left, front right, rear right, rear left (body y
// points right, so "left" is y = -width/2).
std::vector<Vector2d> footprint_corners(const msg::Pose& pose, const Footprint& f);

// cos and sin of the last angle asked for, evaluated again only when the angle
// changes: exactly what std::cos and std::sin give.
struct TrigCache {
  double arg = std::numeric_limits<double>::quiet_NaN();
  double cos = 1.0, sin = 0.0;
  void at(double angle_rad) {
    if (angle_rad != arg) {
      arg = angle_rad;
      cos = std::cos(angle_rad);
      sin = std::sin(angle_rad);
    }
  }
};

// Clearance between the footprint and an obstacle: the gap between the
// outlines, negative when the circle's boundary is inside the rectangle by that
// much (its centre's distance minus the radius).
double footprint_circle_clearance_m(const msg::Pose& pose, const Footprint& f, const Circle& c);
// The same with cos and sin of the pose's heading given.
double footprint_circle_clearance_m(const msg::Pose& pose, double cos_heading, double sin_heading, const Footprint& f,
                                    const Circle& c);
// Gap between the footprint and a segment; 0 when they touch or cross.
double footprint_segment_clearance_m(const msg::Pose& pose, const Footprint& f, const Segment& s);

// The static obstacles of a world.
struct Obstacles {
  std::vector<Circle> cylinders;
  std::vector<Segment> walls;

  // Nearest hit of the ray (a world bearing, or a unit direction) within
  // max_range_m, or nothing.
  std::optional<double> cast_m(const Vector2d& origin, double bearing_rad, double max_range_m) const {
    return cast_m(origin, direction(bearing_rad), max_range_m);
  }
  std::optional<double> cast_m(const Vector2d& origin, const Vector2d& dir, double max_range_m) const {
    // Inline: the laser casts some 7 000 rays a simulated second.
    double best = max_range_m;
    bool hit = false;
    for (const Circle& c : cylinders) {
      if (const auto t = ray_circle_m(origin, dir, c); t && *t <= best) {
        best = *t;
        hit = true;
      }
    }
    for (const Segment& w : walls) {
      if (const auto t = ray_segment_m(origin, dir, w); t && *t <= best) {
        best = *t;
        hit = true;
      }
    }
    if (!hit) return std::nullopt;
    return best;
  }
  // Smallest clearance of the footprint to any obstacle; +inf when there are none.
  double clearance_m(const msg::Pose& pose, const Footprint& f) const;
  // The same with cos and sin of the pose's heading given.
  double clearance_m(const msg::Pose& pose, double cos_heading, double sin_heading, const Footprint& f) const;
  // At most clearance_m(pose, cos_heading, sin_heading, f), with no hypot:
  // each cylinder's centre beyond the nearer of the rectangle's side lines.
  double clearance_lower_bound_m(const msg::Pose& pose, double cos_heading, double sin_heading, const Footprint& f) const;
};

// Angles here are rarely more than a turn away from the range, so a branch
// usually does the work of fmod (which the 1 kHz pose history would feel);
// inline, as the laser interpolates the pose for every step.

// Wraps an angle into [0, 2π).
inline double wrap_two_pi(double angle_rad) {
  constexpr double two_pi = 2.0 * msg::kPi;
  double a = angle_rad;
  if (a >= two_pi && a < 2.0 * two_pi) {
    a -= two_pi;
  } else if (a < 0.0 && a >= -two_pi) {
    a += two_pi;
  } else if (a < 0.0 || a >= two_pi) {
    a = std::fmod(a, two_pi);
    if (a < 0.0) a += two_pi;
  }
  if (a >= two_pi) a = 0.0;
  return a;
}

}  // namespace ugv::hostsim::world
