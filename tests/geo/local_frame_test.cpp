// The local navigation frame (X true north, Y east, ground metres) against
// geodesics: a point at distance s and azimuth α from the origin (GeographicLib
// Geodesic::Direct, the oracle) must map to (s cos α, s sin α).
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "machines/geo/local_frame.hpp"
#include "msg/units.hpp"

using namespace ugv::geo;
namespace msg = ugv::msg;

namespace {

constexpr double kEarthRadius_m = 6371000.0;

struct Origin {
  const char* name;
  double lat_deg, lon_deg;
};
// Arlington TX (zone 14, 1.9° east of its meridian), the southern hemisphere west
// of a meridian, near a zone border, high north, the Norway exception, the equator.
constexpr Origin kOrigins[] = {
    {"arlington", 32.7357, -97.1081}, {"cape_town", -33.9249, 18.4241}, {"zone_edge", 45.0, 5.9999},
    {"tromso", 69.6492, 18.9553},     {"bergen", 60.3913, 5.3221},      {"equator", 0.0001, -78.4},
};

// The frame's own accuracy statement (local_frame.hpp): within d²·|x|/R² at a
// distance d from an origin x east of its zone's central meridian.
double bound_m(const LocalFrame& f, double d_m) {
  const double x_m = f.origin().easting_m - 500000.0;
  return d_m * d_m * std::fabs(x_m) / (kEarthRadius_m * kEarthRadius_m) + 1e-4;
}

void direct(double lat0, double lon0, double azi_deg, double s_m, double& lat, double& lon) {
  GeographicLib::Geodesic::WGS84().Direct(lat0, lon0, azi_deg, s_m, lat, lon);
}

}  // namespace

// Known geometry: 100 m due north along the meridian is X = 100, Y = 0 in NF,
// but on the grid it leans west by k·100·sin γ (γ > 0 at Arlington: east of the
// central meridian, grid north lies east of true north).
TEST(LocalFrame, DueNorthIsXOnlyButNotGridNorth) {
  LocalFrame f;
  ASSERT_EQ(f.set_origin(32.7357, -97.1081), GeoStatus::Ok);
  double lat, lon;
  direct(32.7357, -97.1081, 0.0, 100.0, lat, lon);
  Eigen::Vector2d p;
  ASSERT_EQ(f.to_nf(lat, lon, p), GeoStatus::Ok);
  EXPECT_NEAR(p.x(), 100.0, 1e-3);
  EXPECT_NEAR(p.y(), 0.0, 1e-3);
  // The grid offsets of the same point, from GeographicLib.
  int zone;
  bool northp;
  double e0, n0, e1, n1, gamma_deg, k;
  GeographicLib::UTMUPS::Forward(32.7357, -97.1081, zone, northp, e0, n0, gamma_deg, k);
  GeographicLib::UTMUPS::Forward(lat, lon, zone, northp, e1, n1, gamma_deg, k, zone);
  EXPECT_LT(e1 - e0, -1.5);  // ≈ −100·sin(1.02°) = −1.79 m
  EXPECT_NEAR(e1 - e0, -100.0 * k * std::sin(f.origin().convergence_rad), 2e-3);
  // Due east is Y only.
  direct(32.7357, -97.1081, 90.0, 100.0, lat, lon);
  ASSERT_EQ(f.to_nf(lat, lon, p), GeoStatus::Ok);
  EXPECT_NEAR(p.x(), 0.0, 1e-3);
  EXPECT_NEAR(p.y(), 100.0, 1e-3);
}

TEST(LocalFrame, PolarCoordinatesOfGeodesicsEverywhere) {
  double worst_100 = 0.0, worst_1000 = 0.0;
  for (const Origin& o : kOrigins) {
    LocalFrame f;
    ASSERT_EQ(f.set_origin(o.lat_deg, o.lon_deg), GeoStatus::Ok) << o.name;
    for (double azi = 0.0; azi < 360.0; azi += 7.5) {
      for (const double s : {1.0, 10.0, 100.0, 1000.0}) {
        double lat, lon;
        direct(o.lat_deg, o.lon_deg, azi, s, lat, lon);
        Eigen::Vector2d p;
        ASSERT_EQ(f.to_nf(lat, lon, p), GeoStatus::Ok) << o.name;
        const double a = azi * msg::kPi / 180;
        const double e = std::hypot(p.x() - s * std::cos(a), p.y() - s * std::sin(a));
        EXPECT_LE(e, bound_m(f, s)) << o.name << " azimuth " << azi << " distance " << s;
        if (s == 100.0) worst_100 = std::fmax(worst_100, e);
        if (s == 1000.0) worst_1000 = std::fmax(worst_1000, e);
        // And back: NF -> lat/lon returns the point.
        double lat2, lon2;
        ASSERT_EQ(f.to_geodetic(p, lat2, lon2), GeoStatus::Ok);
        EXPECT_NEAR(lat2, lat, 1e-10);
        EXPECT_NEAR(lon2, lon, 1e-10);
      }
    }
  }
  std::printf("NF vs geodesic polar coordinates: max error %.3g m at 100 m, %.3g m at 1 km\n", worst_100,
              worst_1000);
  EXPECT_LE(worst_100, 1e-3);  // the brief: 1 mm at 100 m
}

// NF -> lat/lon of (100 m north, 50 m east) lands where the geodesic of that
// length and azimuth does.
TEST(LocalFrame, InverseMatchesTheGeodesic) {
  for (const Origin& o : kOrigins) {
    LocalFrame f;
    ASSERT_EQ(f.set_origin(o.lat_deg, o.lon_deg), GeoStatus::Ok);
    const Eigen::Vector2d p(100.0, 50.0);
    double lat, lon;
    ASSERT_EQ(f.to_geodetic(p, lat, lon), GeoStatus::Ok);
    double s, azi1, azi2;
    GeographicLib::Geodesic::WGS84().Inverse(o.lat_deg, o.lon_deg, lat, lon, s, azi1, azi2);
    EXPECT_NEAR(s, p.norm(), 1e-3) << o.name;
    EXPECT_NEAR(azi1 * msg::kPi / 180, std::atan2(p.y(), p.x()), 1e-3 / p.norm()) << o.name;
  }
}

// The frame keeps the origin's zone and hemisphere: crossing a zone border or the
// equator is continuous.
TEST(LocalFrame, ContinuousAcrossZoneBorderAndEquator) {
  LocalFrame f;
  ASSERT_EQ(f.set_origin(45.0, 5.9999), GeoStatus::Ok);
  EXPECT_EQ(f.origin().zone, 31);
  double lat, lon;
  direct(45.0, 5.9999, 90.0, 100.0, lat, lon);  // into zone 32
  ASSERT_GT(lon, 6.0);
  Eigen::Vector2d p;
  ASSERT_EQ(f.to_nf(lat, lon, p), GeoStatus::Ok);
  EXPECT_NEAR(p.x(), 0.0, 1e-3);
  EXPECT_NEAR(p.y(), 100.0, 1e-3);

  ASSERT_EQ(f.set_origin(0.0001, -78.4), GeoStatus::Ok);
  direct(0.0001, -78.4, 180.0, 100.0, lat, lon);  // into the southern hemisphere
  ASSERT_LT(lat, 0.0);
  ASSERT_EQ(f.to_nf(lat, lon, p), GeoStatus::Ok);
  EXPECT_NEAR(p.x(), -100.0, 1e-3);
  EXPECT_NEAR(p.y(), 0.0, 1e-3);
}

TEST(LocalFrame, OriginIsZeroAndErrorsAreReported) {
  LocalFrame f;
  Eigen::Vector2d p;
  double lat, lon;
  EXPECT_FALSE(f.has_origin());
  EXPECT_EQ(f.to_nf(32.0, -97.0, p), GeoStatus::NoOrigin);
  EXPECT_EQ(f.to_geodetic(Eigen::Vector2d(0, 0), lat, lon), GeoStatus::NoOrigin);
  EXPECT_EQ(f.set_origin(85.0, 0.0), GeoStatus::LatitudeOutOfRange);
  EXPECT_FALSE(f.has_origin());
  ASSERT_EQ(f.set_origin(-33.9249, 18.4241), GeoStatus::Ok);
  ASSERT_EQ(f.to_nf(-33.9249, 18.4241, p), GeoStatus::Ok);
  EXPECT_NEAR(p.norm(), 0.0, 1e-9);
  EXPECT_EQ(f.to_nf(-33.9, 60.0, p), GeoStatus::TooFarFromCentralMeridian);
  EXPECT_EQ(f.to_geodetic(Eigen::Vector2d(NAN, 0), lat, lon), GeoStatus::NotFinite);
  f.clear();
  EXPECT_FALSE(f.has_origin());
}

// The expansion about the origin against the projection itself: within
// kNearDeg its third-order remainder (~R·Δ³) is measured, beyond it to_nf_near
// is to_nf.
TEST(LocalFrame, ExpansionAboutTheOriginAgreesWithTheProjection) {
  double worst_100 = 0.0, worst_1000 = 0.0;
  for (const Origin& o : kOrigins) {
    LocalFrame f;
    ASSERT_EQ(f.set_origin(o.lat_deg, o.lon_deg), GeoStatus::Ok) << o.name;
    for (double azi = 0.0; azi < 360.0; azi += 15.0) {
      for (const double s : {1.0, 10.0, 100.0, 300.0, 1000.0, 3000.0}) {
        double lat, lon;
        direct(o.lat_deg, o.lon_deg, azi, s, lat, lon);
        Eigen::Vector2d exact, near;
        ASSERT_EQ(f.to_nf(lat, lon, exact), GeoStatus::Ok);
        ASSERT_EQ(f.to_nf_near(lat, lon, near), GeoStatus::Ok);
        const double e = (near - exact).norm();
        const bool inside = std::fabs(lat - o.lat_deg) < LocalFrame::kNearDeg &&
                            std::fabs(lon - o.lon_deg) < LocalFrame::kNearDeg;
        if (!inside) {
          EXPECT_EQ(e, 0.0) << o.name << " " << azi << " " << s;  // the projection itself
          continue;
        }
        // R·Δ³ with Δ = s/R, a factor 4 of room, and the rounding of the grid.
        const double d = s / kEarthRadius_m;
        EXPECT_LE(e, 4.0 * kEarthRadius_m * d * d * d + 1e-8) << o.name << " " << azi << " " << s;
        if (s == 100.0) worst_100 = std::fmax(worst_100, e);
        if (s == 1000.0) worst_1000 = std::fmax(worst_1000, e);
      }
    }
  }
  std::printf("expansion vs projection: max %.3g m at 100 m, %.3g m at 1 km\n", worst_100, worst_1000);
  EXPECT_GT(worst_1000, 0.0);  // it is an expansion, not the projection again
  LocalFrame none;
  Eigen::Vector2d p;
  EXPECT_EQ(none.to_nf_near(32.0, -97.0, p), GeoStatus::NoOrigin);
}
