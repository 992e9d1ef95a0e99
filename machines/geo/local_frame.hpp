#pragma once
// The local navigation frame NF of docs/design.md §4 from GPS positions: origin at the
// first good fix, X = true north, Y = east (Z down), in metres on the ground.
//
// A position is projected to UTM in the origin's zone and hemisphere (kept even
// when the vehicle crosses a zone border or the equator), the grid offset from
// the origin (ΔE, ΔN) is rotated by the meridian convergence γ at the origin so
// that X points to true north rather than grid north, and divided by the point
// scale k at the origin so that one NF metre is one metre on the ellipsoid.
//
// The rotation. γ is the bearing of grid north clockwise from true north (see
// utm.hpp), so a direction with grid bearing β_g has true bearing β_t = β_g + γ.
// An offset of ground length s along it has grid components
//   ΔN = k·s·cos β_g,  ΔE = k·s·sin β_g,
// and NF components X = s·cos β_t, Y = s·sin β_t. Expanding cos(β_g + γ) and
// sin(β_g + γ):
//   X = ( ΔN·cos γ − ΔE·sin γ) / k
//   Y = ( ΔE·cos γ + ΔN·sin γ) / k
// Check: due true north (β_t = 0) the grid bearing is −γ, so east of the central
// meridian in the north (γ > 0) ΔE = −k·s·sin γ < 0 while Y = 0: true north
// leans towards the central meridian on the grid. The inverse is the transpose:
//   ΔN = k·( X·cos γ + Y·sin γ),  ΔE = k·(−X·sin γ + Y·cos γ).
//
// Accuracy. γ and k are those of the origin. On the conformal grid a straight
// line from the origin bends away from the geodesic by the arc-to-chord angle
// (≈ x·d/(2R²)) and the scale changes by ≈ x·d/R² over a distance d, x being
// the origin's distance from the central meridian; so a point at distance d is
// off by about d²·|x|/(2R²) (R ≈ 6371 km), under d²·|x|/R² everywhere: at
// Arlington (x ≈ 177 km) 0.02 mm at 100 m and 2 mm at 1 km; tests check the
// bound against geodesics. The change of γ across the area does not add to
// this: γ is needed only at the origin, where the direction is measured.
#include <Eigen/Core>

#include "machines/geo/utm.hpp"

namespace ugv::geo {

class LocalFrame {
 public:
  // Makes (lat, lon) the origin (the caller decides what a good fix is, e.g. the
  // first RTK fix). The origin may be anywhere in the UTM domain.
  GeoStatus set_origin(double lat_deg, double lon_deg);
  void clear() { has_origin_ = false; }
  bool has_origin() const { return has_origin_; }
  const Utm& origin() const { return origin_; }

  // WGS84 -> NF (X north, Y east, metres).
  GeoStatus to_nf(double lat_deg, double lon_deg, Eigen::Vector2d& p_nf_m) const;
  // WGS84 -> NF by the second-order Taylor expansion of to_nf about the origin
  // (its derivatives taken once, by central differences, in set_origin), where
  // the point is within kNearDeg of the origin in latitude and longitude, and
  // by to_nf beyond. The third-order terms are of the order R·Δ³ (Δ the angular
  // distance): ~10 µm at 1 km (the tests measure it). A projection's series
  // costs ~100 000 instructions on a Cortex-M3 in software double; this is a
  // few dozen operations, which is what a GPS fix ten times a second affords.
  static constexpr double kNearDeg = 0.01;
  GeoStatus to_nf_near(double lat_deg, double lon_deg, Eigen::Vector2d& p_nf_m) const;
  // NF -> WGS84 (exact inverse of to_nf, to rounding).
  GeoStatus to_geodetic(const Eigen::Vector2d& p_nf_m, double& lat_deg, double& lon_deg) const;

  // The rotation and scale alone, for callers that already hold grid offsets
  // from the origin (metres on the grid of the origin's zone).
  Eigen::Vector2d nf_from_grid_offset(double d_easting_m, double d_northing_m) const;
  void grid_offset_from_nf(const Eigen::Vector2d& p_nf_m, double& d_easting_m, double& d_northing_m) const;

 private:
  Utm origin_{};
  double cos_gamma_ = 1.0;
  double sin_gamma_ = 0.0;
  bool has_origin_ = false;
  // The expansion of to_nf at the origin, per degree: X and Y's first and
  // second derivatives in latitude (p) and longitude (l).
  double lat0_deg_ = 0.0;
  double lon0_deg_ = 0.0;
  double x_p_ = 0.0, x_l_ = 0.0, x_pp_ = 0.0, x_pl_ = 0.0, x_ll_ = 0.0;
  double y_p_ = 0.0, y_l_ = 0.0, y_pp_ = 0.0, y_pl_ = 0.0, y_ll_ = 0.0;
  bool near_ok_ = false;
};

}  // namespace ugv::geo
