#include "hostsim/world/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace ugv::hostsim::world {

namespace {
double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Proper or touching intersection of segments pq and rs.
bool segments_intersect(const Vector2d& p, const Vector2d& q, const Vector2d& r, const Vector2d& s) {
  const double d1 = cross(q - p, r - p), d2 = cross(q - p, s - p);
  const double d3 = cross(s - r, p - r), d4 = cross(s - r, q - r);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  const auto on = [](const Vector2d& a, const Vector2d& b, const Vector2d& c, double d) {
    return d == 0.0 && std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
  };
  return on(p, q, r, d1) || on(p, q, s, d2) || on(r, s, p, d3) || on(r, s, q, d4);
}
}  // namespace

Vector2d direction(double bearing_rad) { return {std::cos(bearing_rad), std::sin(bearing_rad)}; }

Vector2d to_world(const msg::Pose& pose, const Vector2d& body_m) {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  return {pose.x_m + c * body_m.x() - s * body_m.y(), pose.y_m + s * body_m.x() + c * body_m.y()};
}

std::optional<double> ray_segment_m(const Vector2d& origin, const Vector2d& dir, const Segment& s) {
  const Vector2d e = s.b_m - s.a_m;
  const Vector2d w = s.a_m - origin;
  const double denom = cross(dir, e);
  if (denom == 0.0) {
    if (cross(w, dir) != 0.0) return std::nullopt;  // parallel, apart
    const double ta = w.dot(dir), tb = (s.b_m - origin).dot(dir);
    if (ta < 0.0 && tb < 0.0) return std::nullopt;
    if (ta < 0.0 || tb < 0.0) return 0.0;  // the origin lies on the segment
    return std::min(ta, tb);
  }
  const double t = cross(w, e) / denom;  // along the ray
  const double u = cross(w, dir) / denom;  // along the segment, 0..1
  if (t < 0.0 || u < 0.0 || u > 1.0) return std::nullopt;
  return t;
}

double point_segment_distance_m(const Vector2d& p, const Segment& s) {
  const Vector2d e = s.b_m - s.a_m;
  const double len2 = e.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - s.a_m).dot(e) / len2, 0.0, 1.0) : 0.0;
  return (s.a_m + u * e - p).norm();
}

double point_footprint_distance_m(const Vector2d& p, const msg::Pose& pose, const Footprint& f) {
  const Vector2d d = p - pose.position_m();
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  // Into the body frame: R(θ)ᵀ d.
  const double bx = c * d.x() + s * d.y();
  const double by = -s * d.x() + c * d.y();
  const double gx = std::max(std::abs(bx) - 0.5 * f.length_m, 0.0);
  const double gy = std::max(std::abs(by) - 0.5 * f.width_m, 0.0);
  return std::hypot(gx, gy);
}

std::vector<Vector2d> footprint_corners(const msg::Pose& pose, const Footprint& f) {
  const double hl = 0.5 * f.length_m, hw = 0.5 * f.width_m;
  return {to_world(pose, {hl, -hw}), to_world(pose, {hl, hw}), to_world(pose, {-hl, hw}),
          to_world(pose, {-hl, -hw})};
}

double footprint_circle_clearance_m(const msg::Pose& pose, const Footprint& f, const Circle& c) {
  return footprint_circle_clearance_m(pose, std::cos(pose.heading_rad), std::sin(pose.heading_rad), f, c);
}

namespace {
// How far the circle's centre lies beyond the footprint's side lines, along
// the body's x and y (negative inside the rectangle).
struct BeyondSides {
  double ex, ey;
};
BeyondSides beyond_sides(const msg::Pose& pose, double co, double si, const Footprint& f, const Circle& c) {
  const Vector2d d = c.centre_m - pose.position_m();
  const double bx = co * d.x() + si * d.y();
  const double by = -si * d.x() + co * d.y();
  return {std::abs(bx) - 0.5 * f.length_m, std::abs(by) - 0.5 * f.width_m};
}
}  // namespace

double footprint_circle_clearance_m(const msg::Pose& pose, double co, double si, const Footprint& f, const Circle& c) {
  const auto [ex, ey] = beyond_sides(pose, co, si, f, c);
  // Signed distance from the centre to the rectangle (negative inside);
  // hypot(x, 0) is |x| exactly (C Annex F), and beside a side one is 0.
  const double ox = std::max(ex, 0.0), oy = std::max(ey, 0.0);
  const double outside = oy == 0.0 ? ox : ox == 0.0 ? oy : std::hypot(ox, oy);
  const double inside = std::min(std::max(ex, ey), 0.0);
  return outside + inside - c.radius_m;
}

double footprint_segment_clearance_m(const msg::Pose& pose, const Footprint& f, const Segment& s) {
  const std::vector<Vector2d> k = footprint_corners(pose, f);
  if (point_footprint_distance_m(s.a_m, pose, f) == 0.0) return 0.0;
  for (size_t i = 0; i < k.size(); ++i) {
    if (segments_intersect(k[i], k[(i + 1) % k.size()], s.a_m, s.b_m)) return 0.0;
  }
  // Apart: the closest pair involves an endpoint of the segment or a corner.
  double best = std::min(point_footprint_distance_m(s.a_m, pose, f), point_footprint_distance_m(s.b_m, pose, f));
  for (const Vector2d& corner : k) best = std::min(best, point_segment_distance_m(corner, s));
  return best;
}

double Obstacles::clearance_lower_bound_m(const msg::Pose& pose, double co, double si, const Footprint& f) const {
  if (!walls.empty()) return -std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  for (const Circle& c : cylinders) {
    // The distance to the rectangle is at least max(ex, ey) outside it and
    // exactly that inside.
    const auto [ex, ey] = beyond_sides(pose, co, si, f, c);
    best = std::min(best, std::max(ex, ey) - c.radius_m);
  }
  return best;
}

double Obstacles::clearance_m(const msg::Pose& pose, const Footprint& f) const {
  return clearance_m(pose, std::cos(pose.heading_rad), std::sin(pose.heading_rad), f);
}

double Obstacles::clearance_m(const msg::Pose& pose, double cos_heading, double sin_heading, const Footprint& f) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Circle& c : cylinders) {
    best = std::min(best, footprint_circle_clearance_m(pose, cos_heading, sin_heading, f, c));
  }
  for (const Segment& w : walls) best = std::min(best, footprint_segment_clearance_m(pose, f, w));
  return best;
}

}  // namespace ugv::hostsim::world
