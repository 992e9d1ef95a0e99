// hostsim's NF → WGS84 mapping against the vehicle's own forward path
// (machines/geo: WGS84 → UTM in the origin's zone → rotation by γ and scale by
// k): a point of NF comes back to itself over kilometres, true north is true
// north, and near the origin the mapping agrees with the tangent plane the
// simulation used before.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hostsim/sensors/geo_mapping.hpp"
#include "machines/geo/local_frame.hpp"
#include "machines/geo/utm.hpp"

namespace s = ugv::hostsim::sensors;
namespace geo = ugv::geo;

namespace {

struct Site {
  const char* name;
  double lat_deg, lon_deg;
};

// Arlington (TX) of the thesis, a site 2.9° from its central meridian, one in
// the south, one a few km from a zone border (the frame keeps its zone).
constexpr Site kSites[] = {
    {"Arlington", 32.7299, -97.1139},
    {"far from the meridian", 47.5, 11.9},
    {"south", -33.9, 18.4},
    {"zone border", 52.0, 5.98},
};

// Where the vehicle puts a GPS position: its own LocalFrame with the same origin.
Eigen::Vector2d vehicle_nf(const Site& site, const s::LatLon& ll) {
  geo::LocalFrame frame;
  EXPECT_EQ(frame.set_origin(site.lat_deg, site.lon_deg), geo::GeoStatus::Ok);
  Eigen::Vector2d nf;
  EXPECT_EQ(frame.to_nf(ll.lat_deg, ll.lon_deg, nf), geo::GeoStatus::Ok);
  return nf;
}

}  // namespace

TEST(HostsimLocalFrameMapping, NfPointsReturnWithinAMillimetreOverKilometres) {
  for (const Site& site : kSites) {
    const s::LocalFrameMapping geo_map(site.lat_deg, site.lon_deg);
    double worst_m = 0.0;
    for (double x = -4000.0; x <= 4000.0; x += 250.0) {
      for (double y = -4000.0; y <= 4000.0; y += 250.0) {
        const Eigen::Vector2d p(x, y);
        const Eigen::Vector2d back = vehicle_nf(site, geo_map.to_latlon(p));
        worst_m = std::max(worst_m, (back - p).norm());
      }
    }
    EXPECT_LT(worst_m, 1e-3) << site.name;
    EXPECT_LT(worst_m, 1e-6) << site.name;  // what it is: rounding of the series, ~1e-8 m
  }
}

TEST(HostsimLocalFrameMapping, TheOriginIsTheOrigin) {
  for (const Site& site : kSites) {
    const s::LocalFrameMapping geo_map(site.lat_deg, site.lon_deg);
    const s::LatLon o = geo_map.to_latlon({0.0, 0.0});
    EXPECT_NEAR(o.lat_deg, site.lat_deg, 1e-11) << site.name;
    EXPECT_NEAR(o.lon_deg, site.lon_deg, 1e-11) << site.name;
  }
}

TEST(HostsimLocalFrameMapping, XIsTrueNorthNotGridNorth) {
  // At Arlington grid north is about 1° east of true north (γ > 0 east of the
  // central meridian, 99° W, in the north): 1 km of grid north would drift
  // 18 m east. 1 km of NF X stays on the origin's meridian to within the
  // arc-to-chord bend, ~2 mm here.
  const Site& site = kSites[0];
  const s::LocalFrameMapping geo_map(site.lat_deg, site.lon_deg);
  const geo::Utm& origin = geo_map.frame().origin();
  EXPECT_NEAR(geo::rad_to_deg(origin.convergence_rad), 1.02, 0.02);
  const s::LatLon north = geo_map.to_latlon({1000.0, 0.0});
  const double east_drift_m = (north.lon_deg - site.lon_deg) * geo::deg_to_rad(1.0) * 6378137.0 *
                              std::cos(geo::deg_to_rad(site.lat_deg));
  EXPECT_LT(std::abs(east_drift_m), 0.005);
  EXPECT_GT(north.lat_deg, site.lat_deg);
}

TEST(HostsimLocalFrameMapping, AgreesWithTheTangentPlaneNearTheOrigin) {
  const Site& site = kSites[0];
  const s::LocalFrameMapping frame_map(site.lat_deg, site.lon_deg);
  const s::LocalTangentMapping tangent(site.lat_deg, site.lon_deg);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(100.0, 0.0), Eigen::Vector2d(0.0, 100.0),
                                  Eigen::Vector2d(-70.0, 70.0)}) {
    const Eigen::Vector2d a = vehicle_nf(site, frame_map.to_latlon(p));
    const Eigen::Vector2d b = vehicle_nf(site, tangent.to_latlon(p));
    EXPECT_LT((a - b).norm(), 0.005);  // a mission's tens of metres see no difference
  }
  // Over kilometres the tangent plane's neglected curvature shows.
  const Eigen::Vector2d far(0.0, 3000.0);
  EXPECT_GT((vehicle_nf(site, tangent.to_latlon(far)) - far).norm(), 0.1);
  EXPECT_LT((vehicle_nf(site, frame_map.to_latlon(far)) - far).norm(), 1e-6);
}

TEST(HostsimLocalFrameMapping, RefusesWhatUtmCannotHold) {
  EXPECT_THROW(s::LocalFrameMapping(85.0, 0.0), std::invalid_argument);
  EXPECT_THROW(s::LocalFrameMapping(std::nan(""), 0.0), std::invalid_argument);
  const s::LocalFrameMapping geo_map(32.7299, -97.1139);
  EXPECT_THROW(geo_map.to_latlon({std::nan(""), 0.0}), std::out_of_range);
}
