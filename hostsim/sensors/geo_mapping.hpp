#pragma once
// Where the simulated GPS is on the Earth: the navigation frame (origin at the
// start, X true north, Y east) mapped to WGS84 latitude/longitude.
//
// LocalFrameMapping is the vehicle's own conversion (machines/geo) run
// backwards, so that the simulated GPS and the vehicle agree exactly on what
// NF is. LocalTangentMapping, a tangent plane, is an approximation that drifts
// from it over kilometres (d² tan φ / 2N: about 0.4 m at 3 km); it stays as an
// independent check of the other in tests (it shares no code with machines/geo).
#include <Eigen/Core>

#include "machines/geo/local_frame.hpp"

namespace ugv::hostsim::sensors {

struct LatLon {
  double lat_deg;
  double lon_deg;
};

struct GeoMapping {
  virtual ~GeoMapping() = default;
  virtual LatLon to_latlon(const Eigen::Vector2d& nf_m) const = 0;
};

// NF → WGS84 as the inverse of the vehicle's geo::LocalFrame with the same
// origin: the NF offset rotated back by the meridian convergence γ at the origin
// and multiplied by the point scale k there gives the UTM grid offset in the
// origin's zone and hemisphere (kept across a zone border, as the vehicle keeps
// it); Krüger's series (6th order) turn the grid position into latitude and
// longitude. A position mapped here and back by LocalFrame::to_nf returns to
// within ~1e-8 m. Heights do not enter: one NF metre is one metre on the
// ellipsoid, in the vehicle's frame as here. Throws std::invalid_argument for an
// origin outside UTM, std::out_of_range for a point the grid cannot hold.
// (Built only with the geo component: hostsim/sensors/CMakeLists.txt.)
class LocalFrameMapping final : public GeoMapping {
 public:
  LocalFrameMapping(double origin_lat_deg, double origin_lon_deg);
  LatLon to_latlon(const Eigen::Vector2d& nf_m) const override;
  const geo::LocalFrame& frame() const { return frame_; }

 private:
  geo::LocalFrame frame_;
};

// A local tangent plane at the origin on the WGS84 ellipsoid:
// φ = φ0 + X / (M + h), λ = λ0 + Y / ((N + h) cos φ0), with the meridional and
// prime-vertical radii M, N at φ0. Over the tens of metres of a mission the
// neglected curvature terms (~d² tan φ / 2N) stay below 0.1 mm.
class LocalTangentMapping final : public GeoMapping {
 public:
  LocalTangentMapping(double origin_lat_deg, double origin_lon_deg, double height_m = 0.0);
  LatLon to_latlon(const Eigen::Vector2d& nf_m) const override;

  double meridional_radius_m() const { return m_; }
  double prime_vertical_radius_m() const { return n_; }

 private:
  double lat0_deg_, lon0_deg_;
  double m_, n_, h_;
  double cos_lat0_;
};

}  // namespace ugv::hostsim::sensors
