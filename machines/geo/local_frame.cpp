#include "machines/geo/local_frame.hpp"

#include <cmath>

namespace ugv::geo {

GeoStatus LocalFrame::set_origin(double lat_deg, double lon_deg) {
  Utm u;
  const GeoStatus status = utm_forward(lat_deg, lon_deg, u);
  if (status != GeoStatus::Ok) return status;
  origin_ = u;
  cos_gamma_ = std::cos(u.convergence_rad);
  sin_gamma_ = std::sin(u.convergence_rad);
  has_origin_ = true;
  lat0_deg_ = lat_deg;
  lon0_deg_ = lon_deg;
  // Central differences over h = 0.001 deg (~110 m): the truncation error of
  // the first derivatives is h²/6 of the third (~1e-7 m at kNearDeg), the
  // rounding of the grid coordinates (~1e-10 m) over h² stays under 1e-8 m.
  near_ok_ = false;
  constexpr double h = 0.001;
  // Each sample at (lat0 + i h, lon0 + j h), i, j in {-1, 0, 1}, is added into
  // the differences as it comes (the samples are not kept: this runs on the
  // node's stack).
  Eigen::Vector2d d_p = Eigen::Vector2d::Zero(), d_l = Eigen::Vector2d::Zero();
  Eigen::Vector2d d_pp = Eigen::Vector2d::Zero(), d_ll = Eigen::Vector2d::Zero();
  Eigen::Vector2d d_pl = Eigen::Vector2d::Zero();
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      if (i != 0 && j != 0) {
        Eigen::Vector2d f;
        if (to_nf(lat_deg + i * h, lon_deg + j * h, f) != GeoStatus::Ok) return GeoStatus::Ok;
        d_pl += (i * j) * f;
      } else if (i != 0 || j != 0) {
        Eigen::Vector2d f;
        if (to_nf(lat_deg + i * h, lon_deg + j * h, f) != GeoStatus::Ok) return GeoStatus::Ok;
        if (i != 0) {
          d_p += i * f;
          d_pp += f;
        } else {
          d_l += j * f;
          d_ll += f;
        }
      }  // the origin itself maps to (0, 0)
    }
  }
  d_p /= 2.0 * h;
  d_l /= 2.0 * h;
  d_pp /= h * h;
  d_ll /= h * h;
  d_pl /= 4.0 * h * h;
  x_p_ = d_p.x();
  y_p_ = d_p.y();
  x_l_ = d_l.x();
  y_l_ = d_l.y();
  x_pp_ = d_pp.x();
  y_pp_ = d_pp.y();
  x_ll_ = d_ll.x();
  y_ll_ = d_ll.y();
  x_pl_ = d_pl.x();
  y_pl_ = d_pl.y();
  near_ok_ = true;
  return GeoStatus::Ok;
}

GeoStatus LocalFrame::to_nf_near(double lat_deg, double lon_deg, Eigen::Vector2d& p_nf_m) const {
  if (!has_origin_) return GeoStatus::NoOrigin;
  const double p = lat_deg - lat0_deg_;
  const double l = lon_deg - lon0_deg_;
  if (!near_ok_ || !(p > -kNearDeg && p < kNearDeg && l > -kNearDeg && l < kNearDeg)) {
    return to_nf(lat_deg, lon_deg, p_nf_m);
  }
  const double pp = 0.5 * p * p;
  const double pl = p * l;
  const double ll = 0.5 * l * l;
  p_nf_m = Eigen::Vector2d(x_p_ * p + x_l_ * l + x_pp_ * pp + x_pl_ * pl + x_ll_ * ll,
                           y_p_ * p + y_l_ * l + y_pp_ * pp + y_pl_ * pl + y_ll_ * ll);
  return GeoStatus::Ok;
}

Eigen::Vector2d LocalFrame::nf_from_grid_offset(double d_easting_m, double d_northing_m) const {
  // Derivation in the header: X = (ΔN cos γ − ΔE sin γ)/k, Y = (ΔE cos γ + ΔN sin γ)/k.
  const double inv_k = 1.0 / origin_.scale;
  return Eigen::Vector2d((d_northing_m * cos_gamma_ - d_easting_m * sin_gamma_) * inv_k,
                         (d_easting_m * cos_gamma_ + d_northing_m * sin_gamma_) * inv_k);
}

void LocalFrame::grid_offset_from_nf(const Eigen::Vector2d& p_nf_m, double& d_easting_m,
                                     double& d_northing_m) const {
  const double k = origin_.scale;
  d_northing_m = k * (p_nf_m.x() * cos_gamma_ + p_nf_m.y() * sin_gamma_);
  d_easting_m = k * (-p_nf_m.x() * sin_gamma_ + p_nf_m.y() * cos_gamma_);
}

GeoStatus LocalFrame::to_nf(double lat_deg, double lon_deg, Eigen::Vector2d& p_nf_m) const {
  if (!has_origin_) return GeoStatus::NoOrigin;
  Utm u;
  const GeoStatus status = utm_forward_in_zone(lat_deg, lon_deg, origin_.zone, origin_.hemisphere, u);
  if (status != GeoStatus::Ok) return status;
  p_nf_m = nf_from_grid_offset(u.easting_m - origin_.easting_m, u.northing_m - origin_.northing_m);
  return GeoStatus::Ok;
}

GeoStatus LocalFrame::to_geodetic(const Eigen::Vector2d& p_nf_m, double& lat_deg, double& lon_deg) const {
  if (!has_origin_) return GeoStatus::NoOrigin;
  if (!std::isfinite(p_nf_m.x()) || !std::isfinite(p_nf_m.y())) return GeoStatus::NotFinite;
  double de_m = 0.0, dn_m = 0.0;
  grid_offset_from_nf(p_nf_m, de_m, dn_m);
  Geodetic g;
  const GeoStatus status =
      utm_reverse(origin_.zone, origin_.hemisphere, origin_.easting_m + de_m, origin_.northing_m + dn_m, g);
  if (status != GeoStatus::Ok) return status;
  lat_deg = g.lat_deg;
  lon_deg = g.lon_deg;
  return GeoStatus::Ok;
}

}  // namespace ugv::geo
