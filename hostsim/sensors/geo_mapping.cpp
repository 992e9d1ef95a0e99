#include "hostsim/sensors/geo_mapping.hpp"

#include <cmath>
#include <stdexcept>
#include "msg/units.hpp"

namespace ugv::hostsim::sensors {

namespace {
constexpr double kA_m = 6378137.0;
constexpr double kF = 1.0 / 298.257223563;
constexpr double kE2 = kF * (2.0 - kF);
constexpr double kDeg = msg::kDegToRad;
}  // namespace

LocalTangentMapping::LocalTangentMapping(double origin_lat_deg, double origin_lon_deg, double height_m)
    : lat0_deg_(origin_lat_deg), lon0_deg_(origin_lon_deg), h_(height_m) {
  if (!(std::abs(origin_lat_deg) < 89.0) || !(std::abs(origin_lon_deg) <= 180.0)) {
    throw std::invalid_argument("geo: origin must have |lat| < 89 deg and |lon| <= 180 deg");
  }
  const double s = std::sin(origin_lat_deg * kDeg);
  const double w = 1.0 - kE2 * s * s;
  n_ = kA_m / std::sqrt(w);
  m_ = kA_m * (1.0 - kE2) / (w * std::sqrt(w));
  cos_lat0_ = std::cos(origin_lat_deg * kDeg);
}

LatLon LocalTangentMapping::to_latlon(const Eigen::Vector2d& nf_m) const {
  return {lat0_deg_ + nf_m.x() / (m_ + h_) / kDeg, lon0_deg_ + nf_m.y() / ((n_ + h_) * cos_lat0_) / kDeg};
}

}  // namespace ugv::hostsim::sensors
