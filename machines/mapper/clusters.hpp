#pragma once
// Points -> obstacle observations, two ways:
//
// 1. Breakpoint segmentation + circle fit (the default). Adjacent returns belong
//    to one cluster unless they are further apart than the adaptive breakpoint
//    threshold of Borges & Aldon (2004):
//       D_max = r_prev sin(dphi) / sin(lambda - dphi) + 3 sigma_r,
//    the distance two returns dphi apart would have on a surface seen at the
//    grazing angle lambda, plus the range noise: it grows with range and with
//    the angle between the returns (a dropped return in between doubles dphi).
//    Each cluster gets a circle: the hyperaccurate algebraic fit of
//    Al-Sharadqah & Chernov (2009), from the points' moments in one pass (the
//    derivation is at fit_circle). Kasa's algebraic fit, the same formulas at
//    eta = 0, is biased towards small circles on a short noisy arc (the near
//    side of a cylinder); the hyper fit has no essential bias. A cluster that
//    is not a plausible cylinder (too large a radius, centre in front of its
//    own points, poor residual, or collinear) is a wall: it becomes a row of
//    small circles along it.
//
// 2. The thesis's growing circles (§5.3.2.1), for comparison: each point joins
//    the nearest circle whose boundary is within C_r of it, and the circle grows
//    to the smallest circle enclosing the old circle and the point. Corrected
//    update (the thesis prints the next centre without the old one):
//       u = (P - C)/|P - C|,  far point Q = C - r u,
//       C' = (Q + P)/2,  r' = |P - Q|/2 = (|P - C| + r)/2.
//    A point inside the circle leaves it unchanged. The gate on the distance to
//    the boundary is what lets a circle grow along a wall without bound.
#include <cstdint>

#include "msg/scan.hpp"
#include "machines/mapper/scan_points.hpp"
#include "msg/units.hpp"

namespace ugv::mapper {

struct Segment {
  uint16_t first;   // return index of the first point
  uint16_t last;    // of the last point (inclusive)
  uint16_t points;  // valid returns in [first, last]
};

struct SegmentConfig {
  double lambda_rad = 10.0 * msg::kPi / 180.0;
  double sigma_r_m = 0.01;  // URG-04LX: 10 mm
  uint16_t min_points = 3;  // fewer returns are noise, not an obstacle
};

// Splits the valid returns of a scan into segments; at most `capacity` segments
// with at least min_points returns are written, the rest counted in `dropped`.
uint16_t segment_scan(const msg::Scan& scan, const ScanPoints& points, const SegmentConfig& config,
                      Segment* out, uint16_t capacity, uint16_t& dropped);

enum class FitStatus : uint8_t {
  Ok,
  TooFew,       // fewer than 3 points
  Degenerate,   // collinear or ill-conditioned
  TooLarge,     // radius above max_radius_m
  Concave,      // centre in front of the points as seen from the sensor
  PoorFit,      // rms residual above max_rms_m
};

const char* fit_status_name(FitStatus s);

struct FitConfig {
  double max_radius_m = 0.5;
  double max_rms_m = 0.03;
  double sigma_r_m = 0.01;  // floor of the residual scale in the covariance
  uint8_t iterations = 20;  // Newton steps on the fit's characteristic polynomial
  // A cluster with more valid points is fitted on every k-th one (k the
  // smallest that keeps at most this many): a 0.127 m cylinder at 0.3 m has
  // 140 returns, and the fit's cost, not its accuracy, grows with them.
  uint16_t max_points = 64;
};

struct CircleFit {
  double x_m = 0.0;
  double y_m = 0.0;
  double r_m = 0.0;
  double var_centre_m2 = 0.0;  // per axis (the mean of the two)
  double var_radius_m2 = 0.0;
  double rms_m = 0.0;
  uint16_t points = 0;   // used by the fit
  uint16_t stride = 1;   // every stride-th valid point was used
  uint8_t iterations = 0;
  // The algebraic (Kasa) start, kept for comparison.
  double kasa_x_m = 0.0;
  double kasa_y_m = 0.0;
  double kasa_r_m = 0.0;
};

// Fits a circle to the valid points in [first, last]; sensor_x/y is where they
// were seen from (the concavity test).
FitStatus fit_circle(const ScanPoints& points, uint16_t first, uint16_t last, double sensor_x_m,
                     double sensor_y_m, const FitConfig& config, CircleFit& out);

// What the mapper hands the tracks: a circle in NF and how well it is known.
// (float: these are NF coordinates like the points; 24 bytes each.)
struct Observation {
  float x_m;
  float y_m;
  float r_m;
  float var_centre_m2;
  float var_radius_m2;
  bool wall;  // a piece of a wall, not a fitted cylinder
};

inline Observation make_observation(double x_m, double y_m, double r_m, double var_centre_m2,
                                    double var_radius_m2, bool wall) {
  return Observation{static_cast<float>(x_m),           static_cast<float>(y_m),
                     static_cast<float>(r_m),           static_cast<float>(var_centre_m2),
                     static_cast<float>(var_radius_m2), wall};
}

struct ClusterConfig {
  SegmentConfig segment{};
  FitConfig fit{};
  double wall_piece_m = 0.3;  // longest piece of a wall one circle stands for
};

struct ClusterStats {
  uint16_t segments = 0;
  uint16_t segments_dropped = 0;  // beyond the segment table
  uint16_t circles = 0;
  uint16_t walls = 0;             // segments turned into wall pieces
  uint16_t observations_dropped = 0;
};

// Segments, fits and turns a scan's points into observations (at most capacity).
uint16_t breakpoint_observations(const msg::Scan& scan, const ScanPoints& points,
                                 const ClusterConfig& config, Observation* out,
                                 uint16_t capacity, ClusterStats& stats);

struct GrowingConfig {
  double gate_m = 0.5;            // C_r: the platform's width
  double initial_radius_m = 0.05; // r_t < C_r
};

struct GrowingCircle {
  double x_m;
  double y_m;
  double r_m;
  uint16_t points;
};

// Adds one point to a growing circle (the corrected update above).
void grow_circle(GrowingCircle& c, double px_m, double py_m);

// The smallest circle enclosing both (a becomes it).
void enclose_circles(GrowingCircle& a, const GrowingCircle& b);

// The thesis's clustering of a scan's valid points, in scan order; a point that
// finds no circle when the table is full joins the nearest one (counted). Then
// circles closer than C_r (boundary to boundary) are joined, as its rules ask.
uint16_t growing_circles(const ScanPoints& points, const GrowingConfig& config,
                         GrowingCircle* out, uint16_t capacity, uint16_t& forced);

}  // namespace ugv::mapper
