#include <stdexcept>
#include <string>

#include "hostsim/sensors/geo_mapping.hpp"

namespace ugv::hostsim::sensors {

LocalFrameMapping::LocalFrameMapping(double origin_lat_deg, double origin_lon_deg) {
  const geo::GeoStatus status = frame_.set_origin(origin_lat_deg, origin_lon_deg);
  if (status != geo::GeoStatus::Ok) {
    throw std::invalid_argument(std::string("geo: origin: ") + geo::status_text(status));
  }
}

LatLon LocalFrameMapping::to_latlon(const Eigen::Vector2d& nf_m) const {
  LatLon ll{0.0, 0.0};
  const geo::GeoStatus status = frame_.to_geodetic(nf_m, ll.lat_deg, ll.lon_deg);
  if (status != geo::GeoStatus::Ok) throw std::out_of_range(std::string("geo: ") + geo::status_text(status));
  return ll;
}

}  // namespace ugv::hostsim::sensors
