#pragma once
// WGS84 geodetic coordinates <-> UTM, by Krüger's series to sixth order in the
// third flattening n, as given by Karney (2011), "Transverse Mercator with an
// accuracy of a few nanometers", J. Geodesy 85:475-485. Within the UTM domain
// (and much farther: ~3900 km from the central meridian) the truncation error is
// a few nanometres; what is left is double-precision rounding (~1e-8 m).
//
// Angles of geodetic positions are in degrees (`lat_deg`, `lon_deg`) because the
// zone rules are stated in whole degrees (a longitude of exactly 6° must fall in
// zone 32, which a round trip through radians cannot promise); everything else
// is SI: metres and radians.
//
// Conventions
//   zone        1..60, standard zones with the Norway (32V) and Svalbard
//               (31X/33X/35X/37X) exceptions; a longitude exactly on a 6° border
//               belongs to the zone east of it; 180° is zone 1. Latitude 84° N
//               itself is UTM (band X ends there; GeographicLib's default
//               switches to UPS at exactly 84°, its UTMUPS::UTM setting does not).
//   hemisphere  North for lat >= 0. Northing carries a false northing of
//               10 000 km in the south, easting a false easting of 500 km.
//   convergence γ = the bearing of grid north measured clockwise from true north
//               (the angle from the meridian to the grid's northing axis, positive
//               clockwise). East of the central meridian in the northern
//               hemisphere γ > 0 (grid north lies east of true north), west of it
//               γ < 0; signs flip in the south. Hence a grid bearing β_grid and a
//               true bearing β_true of the same direction satisfy
//               β_true = β_grid + γ. Same convention as GeographicLib's `gamma`.
//   scale       point scale k (grid distance / ellipsoid distance), 0.9996 on the
//               central meridian.
//
// No heap, no exceptions, bounded time: the only loop is Newton's method for the
// latitude in the reverse direction, capped at kMaxNewtonSteps.
#include <cstdint>
#include "msg/units.hpp"

namespace ugv::geo {

// WGS84 defining parameters and the UTM constants.
inline constexpr double kWgs84SemiMajor_m = 6378137.0;
inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;
inline constexpr double kUtmScaleOnCentralMeridian = 0.9996;
inline constexpr double kUtmFalseEasting_m = 500000.0;
inline constexpr double kUtmFalseNorthingSouth_m = 10000000.0;
inline constexpr double kUtmMinLatitude_deg = -80.0;  // UTM's domain; beyond it is UPS
inline constexpr double kUtmMaxLatitude_deg = 84.0;
// How far from its central meridian a point may be projected in a forced zone
// (a vehicle's local frame keeps the zone of its origin across a zone border).
// The series stays nanometre-accurate well beyond this.
inline constexpr double kMaxCentralMeridianOffset_deg = 30.0;
inline constexpr int kMaxNewtonSteps = 6;

enum class Hemisphere : uint8_t { North, South };

enum class GeoStatus : uint8_t {
  Ok,
  NotFinite,                  // NaN or infinity among the inputs
  LatitudeOutOfRange,         // outside -80..84 (standard zone) or -90..90 (forced zone)
  LongitudeOutOfRange,        // outside -180..180
  BadZone,                    // zone not in 1..60
  TooFarFromCentralMeridian,  // more than kMaxCentralMeridianOffset_deg from it
  GridOutOfRange,             // easting/northing outside what the zone can hold
  NoOrigin,                   // local frame used before its origin was set
};

// A short English reason, e.g. "latitude outside the UTM range -80..84 degrees".
const char* status_text(GeoStatus status);

struct Utm {
  uint8_t zone = 0;
  Hemisphere hemisphere = Hemisphere::North;
  double easting_m = 0.0;
  double northing_m = 0.0;
  double convergence_rad = 0.0;  // γ, see the header comment for the sign
  double scale = 0.0;            // point scale k
};

struct Geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;          // in [-180, 180)
  double convergence_rad = 0.0;  // γ at that point, same convention as Utm
  double scale = 0.0;
};

// Standard zone of a position (with the Norway/Svalbard exceptions), or 0 if the
// position is outside the UTM domain or not finite.
uint8_t utm_standard_zone(double lat_deg, double lon_deg);
// Longitude of a zone's central meridian: 6·zone − 183 degrees.
double utm_central_meridian_deg(uint8_t zone);

// WGS84 -> UTM in the standard zone; latitude must be in -80..84.
GeoStatus utm_forward(double lat_deg, double lon_deg, Utm& out);
// WGS84 -> UTM in a given zone and hemisphere (latitude -90..90, within
// kMaxCentralMeridianOffset_deg of the zone's central meridian). The northing
// may be negative (a southern point in the northern system) or above 10 000 km.
GeoStatus utm_forward_in_zone(double lat_deg, double lon_deg, uint8_t zone, Hemisphere hemisphere,
                              Utm& out);
// UTM -> WGS84. Accepts easting 0..1000 km and any northing up to a quarter
// meridian from the equator of the given hemisphere's system.
GeoStatus utm_reverse(uint8_t zone, Hemisphere hemisphere, double easting_m, double northing_m,
                      Geodetic& out);
inline constexpr double deg_to_rad(double deg) { return deg * (msg::kPi / 180.0); }
inline constexpr double rad_to_deg(double rad) { return rad * (180.0 / msg::kPi); }

}  // namespace ugv::geo
