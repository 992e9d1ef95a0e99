// Krüger series of the transverse Mercator projection, sixth order in n, after
// Karney (2011). Notation follows the paper:
//   τ = tan φ, τ' = tan of the conformal latitude,
//   ζ' = ξ' + iη'   Gauss-Schreiber coordinates on the conformal sphere,
//   ζ  = ξ  + iη    Gauss-Krüger coordinates, y = k0·A·ξ, x = k0·A·η,
//   ζ  = ζ' + Σ α_j sin(2jζ')      (eq. 11),
//   ζ' = ζ  − Σ β_j sin(2jζ)       (eq. 12).
// Both sums and the derivatives dζ/dζ', dζ'/dζ (which give the Krüger part of
// the convergence and scale) are evaluated together by Clenshaw's recurrence in
// complex arithmetic.
#include "machines/geo/utm.hpp"

#include <cmath>
#include "msg/units.hpp"

namespace ugv::geo {
namespace {

// std::sqrt is not constexpr before C++26: Newton from above, which decreases
// monotonically to the rounded root and stops as soon as it no longer does.
constexpr double const_sqrt(double x) {
  double r = x > 1.0 ? x : 1.0;
  for (int i = 0; i < 200; ++i) {
    const double next = 0.5 * (r + x / r);
    if (!(next < r)) break;
    r = next;
  }
  return r;
}

constexpr double kA = kWgs84SemiMajor_m;
constexpr double kF = kWgs84Flattening;
constexpr double kE2 = kF * (2.0 - kF);  // first eccentricity squared
constexpr double kE = const_sqrt(kE2);
constexpr double kE2m = 1.0 - kE2;
constexpr double kN = kF / (2.0 - kF);  // third flattening
constexpr double kN2 = kN * kN;
// Rectifying radius A (Karney eq. 14): the meridian quadrant is A·π/2.
constexpr double kRectifying_m = kA / (1.0 + kN) * (1.0 + kN2 * (1.0 / 4.0 + kN2 * (1.0 / 64.0 + kN2 / 256.0)));

// α_j (eq. 35) and β_j (eq. 36), in Horner form in n; index 0 unused.
constexpr double kAlpha[7] = {
    0.0,
    kN * (1.0 / 2 + kN * (-2.0 / 3 + kN * (5.0 / 16 + kN * (41.0 / 180 + kN * (-127.0 / 288 + kN * (7891.0 / 37800)))))),
    kN2 * (13.0 / 48 + kN * (-3.0 / 5 + kN * (557.0 / 1440 + kN * (281.0 / 630 + kN * (-1983433.0 / 1935360))))),
    kN2 * kN * (61.0 / 240 + kN * (-103.0 / 140 + kN * (15061.0 / 26880 + kN * (167603.0 / 181440)))),
    kN2 * kN2 * (49561.0 / 161280 + kN * (-179.0 / 168 + kN * (6601661.0 / 7257600))),
    kN2 * kN2 * kN * (34729.0 / 80640 + kN * (-3418889.0 / 1995840)),
    kN2 * kN2 * kN2 * (212378941.0 / 319334400),
};
constexpr double kBeta[7] = {
    0.0,
    kN * (1.0 / 2 + kN * (-2.0 / 3 + kN * (37.0 / 96 + kN * (-1.0 / 360 + kN * (-81.0 / 512 + kN * (96199.0 / 604800)))))),
    kN2 * (1.0 / 48 + kN * (1.0 / 15 + kN * (-437.0 / 1440 + kN * (46.0 / 105 + kN * (-1118711.0 / 3870720))))),
    kN2 * kN * (17.0 / 480 + kN * (-37.0 / 840 + kN * (-209.0 / 4480 + kN * (5569.0 / 90720)))),
    kN2 * kN2 * (4397.0 / 161280 + kN * (-11.0 / 504 + kN * (-830251.0 / 7257600))),
    kN2 * kN2 * kN * (4583.0 / 161280 + kN * (-108847.0 / 3991680)),
    kN2 * kN2 * kN2 * (20648693.0 / 638668800),
};
constexpr int kOrder = 6;

struct Complex {
  double re;
  double im;
};
constexpr Complex operator+(Complex a, Complex b) { return {a.re + b.re, a.im + b.im}; }
constexpr Complex operator-(Complex a, Complex b) { return {a.re - b.re, a.im - b.im}; }
constexpr Complex operator*(Complex a, Complex b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
constexpr Complex operator*(double s, Complex a) { return {s * a.re, s * a.im}; }

// Σ_{j=1..6} c_j sin(2jζ) and Σ_{j=1..6} 2j·c_j cos(2jζ) for complex ζ = ξ + iη,
// by Clenshaw: b_j = c_j + 2cos(2ζ)·b_{j+1} − b_{j+2};
//   Σ c_j sin(2jζ) = sin(2ζ)·b_1,   Σ d_j cos(2jζ) = cos(2ζ)·b_1 − b_2.
struct SeriesSums {
  Complex sin_sum;
  Complex derivative_sum;
};
SeriesSums clenshaw(const double (&c)[7], double xi, double eta) {
  const double s2 = std::sin(2.0 * xi), c2 = std::cos(2.0 * xi);
  const double sh2 = std::sinh(2.0 * eta), ch2 = std::cosh(2.0 * eta);
  const Complex cos2{c2 * ch2, -s2 * sh2};  // cos(2ζ)
  const Complex sin2{s2 * ch2, c2 * sh2};   // sin(2ζ)
  const Complex two_cos2 = 2.0 * cos2;
  Complex b1{0, 0}, b2{0, 0};  // for the sine sum
  Complex d1{0, 0}, d2{0, 0};  // for the derivative (cosine) sum
  for (int j = kOrder; j >= 1; --j) {
    const Complex b0 = two_cos2 * b1 - b2 + Complex{c[j], 0.0};
    const Complex d0 = two_cos2 * d1 - d2 + Complex{2.0 * j * c[j], 0.0};
    b2 = b1;
    b1 = b0;
    d2 = d1;
    d1 = d0;
  }
  return {sin2 * b1, cos2 * d1 - d2};
}

double e_atanh_e(double x) { return kE * std::atanh(kE * x); }

// τ' from τ (Karney eq. 7-9): τ' = τ·√(1+σ²) − σ·√(1+τ²), σ = sinh(e·atanh(e·τ/√(1+τ²))).
double conformal_tan(double tau) {
  const double tau1 = std::hypot(1.0, tau);
  const double sigma = std::sinh(e_atanh_e(tau / tau1));
  return std::hypot(1.0, sigma) * tau - sigma * tau1;
}

// τ from τ' by Newton's method (Karney eq. 19-21), started at τ'/(1−e²), which
// is exact at the equator and a few 1e-3 relative off elsewhere; converges in
// 2-3 steps to full precision, capped for bounded time.
double geodetic_tan(double taup) {
  double tau = taup / kE2m;
  const double tolerance = 1e-15 * (std::fabs(taup) > 1.0 ? std::fabs(taup) : 1.0);
  for (int i = 0; i < kMaxNewtonSteps; ++i) {
    const double taupa = conformal_tan(tau);
    const double dtau = (taup - taupa) * (1.0 + kE2m * tau * tau) /
                        (kE2m * std::hypot(1.0, tau) * std::hypot(1.0, taupa));
    tau += dtau;
    if (!(std::fabs(dtau) >= tolerance)) break;
  }
  return tau;
}

// Longitude difference reduced to [-180, 180).
double reduce_deg(double d) {
  d = std::fmod(d, 360.0);
  if (d < -180.0) d += 360.0;
  if (d >= 180.0) d -= 360.0;
  return d;
}

// Transverse Mercator (scale k0 on the central meridian), no false origin.
// The work is done in the first quadrant (φ ≥ 0, λ ≥ 0) and the signs restored:
// the projection is symmetric about the equator and the central meridian.
struct TmPoint {
  double x_m, y_m, convergence_rad, scale;
};
TmPoint tm_forward(double lat_deg, double lam_deg, double k0) {
  const double lat_sign = lat_deg < 0 ? -1.0 : 1.0;
  const double lon_sign = lam_deg < 0 ? -1.0 : 1.0;
  const double phi = deg_to_rad(std::fabs(lat_deg));
  const double lam = deg_to_rad(std::fabs(lam_deg));
  const double c = std::cos(lam), s = std::sin(lam);
  const double tau = std::tan(phi);
  const double taup = conformal_tan(tau);
  const double xip = std::atan2(taup, c);
  const double etap = std::asinh(s / std::hypot(taup, c));
  // Gauss-Schreiber convergence and scale (eq. 23-24 of the paper's sphere step).
  const double gamma_gs = std::atan2(s * taup, c * std::hypot(1.0, taup));
  const double cos_phi = std::cos(phi);
  const double k_gs = std::sqrt(kE2m + kE2 * cos_phi * cos_phi) * std::hypot(1.0, tau) / std::hypot(taup, c);
  const SeriesSums sums = clenshaw(kAlpha, xip, etap);
  const Complex zeta = Complex{xip, etap} + sums.sin_sum;
  const Complex dzeta = Complex{1.0, 0.0} + sums.derivative_sum;  // dζ/dζ'
  // The Krüger step rotates directions by −arg(dζ/dζ') relative to the sphere's
  // grid and scales them by |dζ/dζ'|·A/a.
  const double gamma = gamma_gs - std::atan2(dzeta.im, dzeta.re);
  const double k = k0 * k_gs * (kRectifying_m / kA) * std::hypot(dzeta.re, dzeta.im);
  return {lon_sign * k0 * kRectifying_m * zeta.im, lat_sign * k0 * kRectifying_m * zeta.re,
          lat_sign * lon_sign * gamma, k};
}

struct GeoPoint {
  double lat_deg, lam_deg, convergence_rad, scale;
};
GeoPoint tm_reverse(double x_m, double y_m, double k0) {
  const double xi_sign = y_m < 0 ? -1.0 : 1.0;
  const double eta_sign = x_m < 0 ? -1.0 : 1.0;
  const double xi = std::fabs(y_m) / (k0 * kRectifying_m);
  const double eta = std::fabs(x_m) / (k0 * kRectifying_m);
  const SeriesSums sums = clenshaw(kBeta, xi, eta);
  const Complex zetap = Complex{xi, eta} - sums.sin_sum;
  const Complex dzetap = Complex{1.0, 0.0} - sums.derivative_sum;  // dζ'/dζ
  const double xip = zetap.re, etap = zetap.im;
  const double s = std::sinh(etap);
  const double c = std::fmax(0.0, std::cos(xip));
  const double r = std::hypot(s, c);
  double phi, lam, gamma_gs, k_gs;
  if (r != 0.0) {
    lam = std::atan2(s, c);
    const double taup = std::sin(xip) / r;
    const double tau = geodetic_tan(taup);
    phi = std::atan(tau);
    gamma_gs = std::atan2(std::sin(xip) * std::tanh(etap), c);
    k_gs = std::sqrt(kE2m + kE2 / (1.0 + tau * tau)) * std::hypot(1.0, tau) * r;
  } else {
    // The pole: the limit of the expressions above as φ → 90°.
    phi = msg::kPi / 2;
    lam = 0.0;
    gamma_gs = 0.0;
    k_gs = std::sqrt(kE2m) * std::exp(e_atanh_e(1.0));
  }
  // dζ'/dζ is the reciprocal of dζ/dζ': the signs of the forward step invert.
  const double gamma = gamma_gs + std::atan2(dzetap.im, dzetap.re);
  const double k = k0 * k_gs * (kRectifying_m / kA) / std::hypot(dzetap.re, dzetap.im);
  return {xi_sign * rad_to_deg(phi), eta_sign * rad_to_deg(lam), xi_sign * eta_sign * gamma, k};
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

const char* status_text(GeoStatus status) {
  switch (status) {
    case GeoStatus::Ok: return "ok";
    case GeoStatus::NotFinite: return "not a finite number";
    case GeoStatus::LatitudeOutOfRange: return "latitude outside -80..84 degrees (UTM) or -90..90 (forced zone)";
    case GeoStatus::LongitudeOutOfRange: return "longitude outside -180..180 degrees";
    case GeoStatus::BadZone: return "zone not in 1..60";
    case GeoStatus::TooFarFromCentralMeridian: return "more than 30 degrees from the zone's central meridian";
    case GeoStatus::GridOutOfRange: return "easting or northing outside the zone";
    case GeoStatus::NoOrigin: return "local frame has no origin yet";
  }
  return "unknown status";
}

uint8_t utm_standard_zone(double lat_deg, double lon_deg) {
  if (!finite(lat_deg) || !finite(lon_deg)) return 0;
  if (lat_deg < kUtmMinLatitude_deg || lat_deg > kUtmMaxLatitude_deg) return 0;
  if (lon_deg < -180.0 || lon_deg > 180.0) return 0;
  int ilon = static_cast<int>(std::floor(lon_deg));
  if (ilon == 180) ilon = -180;  // 180° E is 180° W: zone 1
  int zone = (ilon + 186) / 6;   // -180..-175 -> 1, ..., 174..179 -> 60
  const int ilat = static_cast<int>(std::floor(lat_deg));
  // Latitude band index: 8° bands from -80 (band C = 0); X (index 19) runs to 84.
  const int band = (ilat + 80) / 8 > 19 ? 19 : (ilat + 80) / 8;
  if (band == 17 && zone == 31 && ilon >= 3) {
    zone = 32;  // band V, 56..64° N: 32V is widened west to 3° E (south-west Norway)
  } else if (band == 19 && ilon >= 0 && ilon < 42) {
    zone = 2 * ((ilon + 183) / 12) + 1;  // band X, Svalbard: 31X 0-9, 33X 9-21, 35X 21-33, 37X 33-42
  }
  return static_cast<uint8_t>(zone);
}

double utm_central_meridian_deg(uint8_t zone) { return 6.0 * zone - 183.0; }

GeoStatus utm_forward(double lat_deg, double lon_deg, Utm& out) {
  if (!finite(lat_deg) || !finite(lon_deg)) return GeoStatus::NotFinite;
  if (lat_deg < kUtmMinLatitude_deg || lat_deg > kUtmMaxLatitude_deg) return GeoStatus::LatitudeOutOfRange;
  if (lon_deg < -180.0 || lon_deg > 180.0) return GeoStatus::LongitudeOutOfRange;
  const Hemisphere h = lat_deg >= 0.0 ? Hemisphere::North : Hemisphere::South;
  return utm_forward_in_zone(lat_deg, lon_deg, utm_standard_zone(lat_deg, lon_deg), h, out);
}

GeoStatus utm_forward_in_zone(double lat_deg, double lon_deg, uint8_t zone, Hemisphere hemisphere,
                              Utm& out) {
  if (!finite(lat_deg) || !finite(lon_deg)) return GeoStatus::NotFinite;
  if (lat_deg < -90.0 || lat_deg > 90.0) return GeoStatus::LatitudeOutOfRange;
  if (lon_deg < -180.0 || lon_deg > 180.0) return GeoStatus::LongitudeOutOfRange;
  if (zone < 1 || zone > 60) return GeoStatus::BadZone;
  const double lam_deg = reduce_deg(lon_deg - utm_central_meridian_deg(zone));
  if (std::fabs(lam_deg) > kMaxCentralMeridianOffset_deg) return GeoStatus::TooFarFromCentralMeridian;
  const TmPoint p = tm_forward(lat_deg, lam_deg, kUtmScaleOnCentralMeridian);
  out.zone = zone;
  out.hemisphere = hemisphere;
  out.easting_m = kUtmFalseEasting_m + p.x_m;
  out.northing_m = (hemisphere == Hemisphere::South ? kUtmFalseNorthingSouth_m : 0.0) + p.y_m;
  out.convergence_rad = p.convergence_rad;
  out.scale = p.scale;
  return GeoStatus::Ok;
}

GeoStatus utm_reverse(uint8_t zone, Hemisphere hemisphere, double easting_m, double northing_m,
                      Geodetic& out) {
  if (!finite(easting_m) || !finite(northing_m)) return GeoStatus::NotFinite;
  if (zone < 1 || zone > 60) return GeoStatus::BadZone;
  const double x_m = easting_m - kUtmFalseEasting_m;
  const double y_m = northing_m - (hemisphere == Hemisphere::South ? kUtmFalseNorthingSouth_m : 0.0);
  // Beyond a quarter meridian the point would be on the far side of a pole.
  const double quadrant_m = kUtmScaleOnCentralMeridian * kRectifying_m * (msg::kPi / 2);
  if (std::fabs(x_m) > kUtmFalseEasting_m || std::fabs(y_m) > quadrant_m) return GeoStatus::GridOutOfRange;
  const GeoPoint g = tm_reverse(x_m, y_m, kUtmScaleOnCentralMeridian);
  out.lat_deg = g.lat_deg;
  out.lon_deg = reduce_deg(utm_central_meridian_deg(zone) + g.lam_deg);
  out.convergence_rad = g.convergence_rad;
  out.scale = g.scale;
  return GeoStatus::Ok;
}

}  // namespace ugv::geo
