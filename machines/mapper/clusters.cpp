#include "machines/mapper/clusters.hpp"

#include <cmath>

#include <Eigen/LU>
#include <Eigen/Core>
#include "msg/units.hpp"

namespace ugv::mapper {

namespace {
constexpr double kStepRad = msg::kTwoPi / msg::kStepsPerRevolution;

double hypot2(double x, double y) { return std::sqrt(x * x + y * y); }
}  // namespace

const char* fit_status_name(FitStatus s) {
  switch (s) {
    case FitStatus::Ok: return "ok";
    case FitStatus::TooFew: return "too_few";
    case FitStatus::Degenerate: return "degenerate";
    case FitStatus::TooLarge: return "too_large";
    case FitStatus::Concave: return "concave";
    case FitStatus::PoorFit: return "poor_fit";
  }
  return "?";
}

uint16_t segment_scan(const msg::Scan& scan, const ScanPoints& points, const SegmentConfig& config,
                      Segment* out, uint16_t capacity, uint16_t& dropped) {
  uint16_t n = 0;
  dropped = 0;
  bool open = false;
  Segment cur{0, 0, 0};
  uint16_t prev = 0;
  // The threshold in integers: D_max = r_prev * factor + 3 sigma_r, the factor
  // sin(dphi)/sin(lambda - dphi) in Q16, computed once a scan for neighbours and
  // on demand (then kept) for returns further apart. D_max is capped at 10 m,
  // more than any two returns can be apart, so its square stays in int64.
  const double step_rad = kStepRad * scan.cluster_count;
  constexpr uint16_t kGaps = 64;
  int32_t factor_q16[kGaps + 1] = {};  // 0: not computed yet
  auto factor_of = [&](uint16_t gap) -> int32_t {
    if (gap <= kGaps && factor_q16[gap] != 0) return factor_q16[gap];
    const double dphi = gap * step_rad;
    double f = std::sin(dphi) / std::sin(config.lambda_rad - dphi);
    if (f > 1000.0) f = 1000.0;
    const int32_t q = static_cast<int32_t>(f * 65536.0) + 1;  // never 0
    if (gap <= kGaps) factor_q16[gap] = q;
    return q;
  };
  const int64_t noise_um = static_cast<int64_t>(3.0 * config.sigma_r_m * 1e6 + 0.5);
  constexpr int64_t kMaxDistanceUm = 10000000;
  auto close = [&]() {
    if (!open) return;
    open = false;
    if (cur.points < config.min_points) return;
    if (n < capacity) {
      out[n++] = cur;
    } else {
      ++dropped;
    }
  };
  for (uint16_t i = 0; i < points.count; ++i) {
    if (!points.is_valid(i)) continue;
    if (open) {
      const uint16_t gap = static_cast<uint16_t>(i - prev);
      bool joined = false;
      if (gap * step_rad < config.lambda_rad) {
        int64_t d_max = ((static_cast<int64_t>(scan.range_mm[prev]) * 1000 * factor_of(gap)) >> 16) + noise_um;
        if (d_max > kMaxDistanceUm) d_max = kMaxDistanceUm;
        const int64_t dx = static_cast<int64_t>(points.x_um[i]) - points.x_um[prev];
        const int64_t dy = static_cast<int64_t>(points.y_um[i]) - points.y_um[prev];
        joined = dx * dx + dy * dy <= d_max * d_max;
      }
      if (joined) {
        cur.last = i;
        ++cur.points;
      } else {
        close();
      }
    }
    if (!open) {
      open = true;
      cur = Segment{i, i, 1};
    }
    prev = i;
  }
  close();
  return n;
}

// The hyperaccurate algebraic fit of Al-Sharadqah & Chernov (2009, "Error
// analysis for circle fitting algorithms"), from the points' moments.
//
// A circle is A z + B x + C y + D = 0 with z = x^2 + y^2. With the points
// centred on their centroid and M the mean of Z Z^T, Z = (z, x, y, 1), the fit
// takes the eigenvector of M A = eta N A of the smallest eta >= 0, where the
// constraint matrix of the "hyper" fit is (Mz the mean z)
//   N = [[8 Mz, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [2, 0, 0, 0]].
// Expanding det(M - eta N) along its last row gives (our derivation)
//   -det = 4 eta^4 + A2 eta^2 + A1 eta + A0,
//   A2 = 4 Cxy - 3 Mz^2 - Mzz,  A1 = Vz Mz + 4 Cxy Mz - Mxz^2 - Myz^2,
//   A0 = Mxz^2 Myy + Myz^2 Mxx - 2 Mxz Myz Mxy - Vz Cxy,
// with Cxy = Mxx Myy - Mxy^2 and Vz = Mzz - Mz^2, whose root nearest 0 Newton
// finds from eta = 0. Rows 2-4 of (M - eta N) A = 0 then give the centre
//   Xc = (Mxz (Myy - eta) - Myz Mxy) / 2 Det,  Yc = (Myz (Mxx - eta) - Mxz Mxy) / 2 Det,
//   Det = eta^2 - eta Mz + Cxy,  R^2 = Xc^2 + Yc^2 + Mz - 2 eta.
// eta = 0 is Kasa's fit (kept for comparison). Unlike Kasa, the fit has no
// essential bias: on the short arc of a cylinder's near side its centre and
// radius are as good as a geometric fit's, and it costs one pass over the
// points (a few integer products each) instead of a pass per Gauss-Newton
// iteration with a square root and divisions per point.
//
// The residual and the covariance come from the same moments: with
// w_i = d_i^2 - R^2 = z_i - 2 Xc x_i - 2 Yc y_i + K, K = Xc^2 + Yc^2 - R^2,
//   mean w^2 = Mzz + 4 Xc^2 Mxx + 4 Yc^2 Myy + 8 Xc Yc Mxy - 4 Xc Mxz - 4 Yc Myz + 2 K Mz + K^2,
// and the geometric residual d_i - R = w_i / (d_i + R) ~ w_i / 2R; the
// Jacobian of d_i - R in (Xc, Yc, R), (-(x_i - Xc)/d_i, -(y_i - Yc)/d_i, -1) with
// d_i ~ R, sums to
//   J^T J / n = [[(Mxx + Xc^2)/R^2, (Mxy + Xc Yc)/R^2, -Xc/R],
//                [(Mxy + Xc Yc)/R^2, (Myy + Yc^2)/R^2, -Yc/R], [-Xc/R, -Yc/R, 1]].
FitStatus fit_circle(const ScanPoints& points, uint16_t first, uint16_t last, double sensor_x_m,
                     double sensor_y_m, const FitConfig& config, CircleFit& out) {
  out = CircleFit{};
  uint16_t valid = 0;
  for (uint16_t i = first; i <= last; ++i) valid = static_cast<uint16_t>(valid + (points.is_valid(i) ? 1 : 0));
  // At most 1024 points, for the integer moments below.
  const uint16_t cap = config.max_points < 3 ? 3 : (config.max_points > 1024 ? 1024 : config.max_points);
  const uint16_t stride = static_cast<uint16_t>(valid > cap ? (valid + cap - 1u) / cap : 1u);
  out.stride = stride;
  // The points the fit uses: every stride-th valid one in [first, last].
  uint16_t take = 0;
  auto used = [&](uint16_t i) {
    if (!points.is_valid(i)) return false;
    const bool use = take == 0;
    take = static_cast<uint16_t>(take + 1u == stride ? 0u : take + 1u);
    return use;
  };
  int64_t sx = 0;
  int64_t sy = 0;
  int32_t x_lo = INT32_MAX, x_hi = INT32_MIN, y_lo = INT32_MAX, y_hi = INT32_MIN;
  uint16_t n = 0;
  take = 0;
  for (uint16_t i = first; i <= last; ++i) {
    if (!used(i)) continue;
    const int32_t x = points.x_um[i];
    const int32_t y = points.y_um[i];
    sx += x;
    sy += y;
    if (x < x_lo) x_lo = x;
    if (x > x_hi) x_hi = x;
    if (y < y_lo) y_lo = y;
    if (y > y_hi) y_hi = y;
    ++n;
  }
  out.points = n;
  if (n < 3) return FitStatus::TooFew;
  // The centroid to the micrometre: the moments are taken about it (the
  // rounding leaves the data off-centre by under 0.5 um, nothing to the fit).
  const int32_t cx_um = static_cast<int32_t>(sx >= 0 ? (sx + n / 2) / n : -((-sx + n / 2) / n));
  const int32_t cy_um = static_cast<int32_t>(sy >= 0 ? (sy + n / 2) / n : -((-sy + n / 2) / n));

  // The moments in integers: the points about the centroid in units of 2^shift
  // um, the smallest that keeps every coordinate under 2^15 (a 0.127 m
  // cylinder: 4 um), so that x^2 + y^2 < 2^31, x z fits int64 and z^2 does
  // after dropping its 10 lowest bits (it keeps 50 significant bits where the
  // fit needs them); the sums of at most 1024 points fit too. A multiplication and an addition
  // or two per moment, where software double takes ~100 instructions for each.
  int64_t extent = 0;
  for (const int64_t e : {static_cast<int64_t>(x_hi) - cx_um, static_cast<int64_t>(cx_um) - x_lo,
                          static_cast<int64_t>(y_hi) - cy_um, static_cast<int64_t>(cy_um) - y_lo}) {
    if (e > extent) extent = e;
  }
  uint8_t shift = 0;
  while ((extent >> shift) >= 32767 && shift < 30) ++shift;
  const int32_t half = shift == 0 ? 0 : int32_t{1} << (shift - 1);
  int64_t sxx = 0, syy = 0, sxy = 0, sxz = 0, syz = 0;
  uint64_t szz = 0;
  take = 0;
  for (uint16_t i = first; i <= last; ++i) {
    if (!used(i)) continue;
    const int32_t x = (points.x_um[i] - cx_um + half) >> shift;
    const int32_t y = (points.y_um[i] - cy_um + half) >> shift;
    const int32_t xx = x * x;
    const int32_t yy = y * y;
    const int32_t z = xx + yy;
    sxx += xx;
    syy += yy;
    sxy += x * y;
    sxz += static_cast<int64_t>(x) * z;
    syz += static_cast<int64_t>(y) * z;
    szz += (static_cast<uint64_t>(static_cast<uint32_t>(z)) * static_cast<uint32_t>(z)) >> 10;
  }
  const double unit_m = static_cast<double>(int64_t{1} << shift) * 1e-6;
  const double u2 = unit_m * unit_m;
  const double inv_n = 1.0 / n;
  const double mxx = static_cast<double>(sxx) * u2 * inv_n;
  const double myy = static_cast<double>(syy) * u2 * inv_n;
  const double mxy = static_cast<double>(sxy) * u2 * inv_n;
  const double mxz = static_cast<double>(sxz) * (u2 * unit_m) * inv_n;
  const double myz = static_cast<double>(syz) * (u2 * unit_m) * inv_n;
  const double mzz = static_cast<double>(szz) * 1024.0 * (u2 * u2) * inv_n;
  const double mz = mxx + myy;  // mean square distance from the centroid
  if (!(mz > 1e-12)) return FitStatus::Degenerate;
  const double cov = mxx * myy - mxy * mxy;
  // Collinear points leave the centre unconstrained along the line.
  if (!(cov > 1e-9 * mz * mz)) return FitStatus::Degenerate;
  const double var_z = mzz - mz * mz;
  const double cx_m = cx_um * 1e-6;  // the centroid relative to the points' origin
  const double cy_m = cy_um * 1e-6;

  const double kasa_x = (mxz * myy - myz * mxy) / (2.0 * cov);
  const double kasa_y = (myz * mxx - mxz * mxy) / (2.0 * cov);
  const double kasa_r = std::sqrt(kasa_x * kasa_x + kasa_y * kasa_y + mz);
  out.kasa_x_m = points.sensor_x_m + cx_m + kasa_x;
  out.kasa_y_m = points.sensor_y_m + cy_m + kasa_y;
  out.kasa_r_m = kasa_r;
  // A wall gives a large circle. Kasa underestimates the radius of a short
  // noisy arc, never overestimates it threefold, so a Kasa radius three times
  // the largest obstacle is a wall already.
  if (kasa_r > 3.0 * config.max_radius_m) return FitStatus::TooLarge;

  const double a2 = 4.0 * cov - 3.0 * mz * mz - mzz;
  const double a1 = var_z * mz + 4.0 * cov * mz - mxz * mxz - myz * myz;
  const double a0 = mxz * mxz * myy + myz * myz * mxx - 2.0 * mxz * myz * mxy - var_z * cov;
  double eta = 0.0;
  double q = a0;
  uint8_t it = 0;
  for (; it < config.iterations; ++it) {
    const double dq = a1 + eta * (2.0 * a2 + 16.0 * eta * eta);
    const double next = eta - q / dq;
    if (next == eta || !std::isfinite(next)) break;
    const double q_next = a0 + next * (a1 + next * (a2 + 4.0 * next * next));
    if (std::fabs(q_next) >= std::fabs(q)) break;
    eta = next;
    q = q_next;
  }
  out.iterations = it;
  const double det = eta * eta - eta * mz + cov;
  const double xc = (mxz * (myy - eta) - myz * mxy) / (2.0 * det);
  const double yc = (myz * (mxx - eta) - mxz * mxy) / (2.0 * det);
  const double r2 = xc * xc + yc * yc + mz - 2.0 * eta;
  if (!(r2 > 0.0) || !std::isfinite(r2)) return FitStatus::Degenerate;
  const double r = std::sqrt(r2);
  out.x_m = points.sensor_x_m + cx_m + xc;
  out.y_m = points.sensor_y_m + cy_m + yc;
  out.r_m = r;

  const double k = xc * xc + yc * yc - r2;
  double mean_w2 = mzz + 4.0 * xc * xc * mxx + 4.0 * yc * yc * myy + 8.0 * xc * yc * mxy -
                   4.0 * xc * mxz - 4.0 * yc * myz + 2.0 * k * mz + k * k;
  if (mean_w2 < 0.0) mean_w2 = 0.0;  // rounding of a perfect fit
  const double sse = n * mean_w2 / (4.0 * r2);
  out.rms_m = std::sqrt(sse / n);
  // Covariance s^2 (J^T J)^-1, the residual scale floored by the sensor noise so
  // a lucky near-perfect fit of few points is not taken as certain.
  const double dof = n > 3 ? static_cast<double>(n - 3) : 1.0;
  double s2 = sse / dof;
  if (s2 < config.sigma_r_m * config.sigma_r_m) s2 = config.sigma_r_m * config.sigma_r_m;
  Eigen::Matrix3d jtj;
  jtj << (mxx + xc * xc) / r2, (mxy + xc * yc) / r2, -xc / r,
         (mxy + xc * yc) / r2, (myy + yc * yc) / r2, -yc / r,
         -xc / r, -yc / r, 1.0;
  jtj *= n;
  const Eigen::Matrix3d C = jtj.inverse() * s2;
  out.var_centre_m2 = 0.5 * (C(0, 0) + C(1, 1));
  out.var_radius_m2 = C(2, 2);
  if (!std::isfinite(out.var_centre_m2) || !std::isfinite(out.var_radius_m2) ||
      !(out.var_centre_m2 > 0.0) || !(out.var_radius_m2 > 0.0)) {
    return FitStatus::Degenerate;
  }
  if (r > config.max_radius_m) return FitStatus::TooLarge;
  // The sensor sees the near side of a cylinder: its centre lies beyond the
  // points. A circle bulging away from the sensor is a concave wall or a corner.
  const double to_centre = hypot2(out.x_m - sensor_x_m, out.y_m - sensor_y_m);
  const double to_points =
      hypot2(points.sensor_x_m + cx_m - sensor_x_m, points.sensor_y_m + cy_m - sensor_y_m);
  if (to_centre <= to_points) return FitStatus::Concave;
  if (out.rms_m > config.max_rms_m) return FitStatus::PoorFit;
  return FitStatus::Ok;
}

namespace {

// A wall: consecutive pieces no longer than piece_m, each the circle around its
// points' centroid that encloses them.
uint16_t wall_pieces(const ScanPoints& points, const Segment& seg, double piece_m,
                     Observation* out, uint16_t capacity, uint16_t& dropped) {
  uint16_t n = 0;
  uint16_t i = seg.first;
  const int64_t piece_um = static_cast<int64_t>(piece_m * 1e6);
  const int64_t piece2 = piece_um * piece_um;
  while (i <= seg.last) {
    if (!points.is_valid(i)) {
      ++i;
      continue;
    }
    const int32_t x0 = points.x_um[i];
    const int32_t y0 = points.y_um[i];
    uint16_t end = i;
    int64_t sx = 0;
    int64_t sy = 0;
    int32_t k = 0;
    for (uint16_t j = i; j <= seg.last; ++j) {
      if (!points.is_valid(j)) continue;
      const int64_t dx = static_cast<int64_t>(points.x_um[j]) - x0;
      const int64_t dy = static_cast<int64_t>(points.y_um[j]) - y0;
      if (dx * dx + dy * dy > piece2) break;
      sx += points.x_um[j];
      sy += points.y_um[j];
      ++k;
      end = j;
    }
    const int32_t cx = static_cast<int32_t>(sx / k);
    const int32_t cy = static_cast<int32_t>(sy / k);
    int64_t r2 = 0;
    for (uint16_t m = i; m <= end; ++m) {
      if (!points.is_valid(m)) continue;
      const int64_t dx = static_cast<int64_t>(points.x_um[m]) - cx;
      const int64_t dy = static_cast<int64_t>(points.y_um[m]) - cy;
      if (dx * dx + dy * dy > r2) r2 = dx * dx + dy * dy;
    }
    if (n < capacity) {
      // A piece is only as well placed as the chunking of the wall into pieces,
      // which changes with the viewpoint: a quarter of a piece.
      const double sd = 0.25 * piece_m;
      out[n++] = make_observation(points.sensor_x_m + cx * 1e-6, points.sensor_y_m + cy * 1e-6,
                                  std::sqrt(static_cast<double>(r2)) * 1e-6, sd * sd, sd * sd, true);
    } else {
      ++dropped;
    }
    i = static_cast<uint16_t>(end + 1u);
  }
  return n;
}

}  // namespace

uint16_t breakpoint_observations(const msg::Scan& scan, const ScanPoints& points,
                                 const ClusterConfig& config, Observation* out,
                                 uint16_t capacity, ClusterStats& stats) {
  stats = ClusterStats{};
  // 227 = the most segments of 3 returns a 682-return scan can hold.
  static constexpr uint16_t kMaxSegments = 96;
  Segment segments[kMaxSegments];
  const uint16_t ns =
      segment_scan(scan, points, config.segment, segments, kMaxSegments, stats.segments_dropped);
  stats.segments = ns;
  uint16_t n = 0;
  for (uint16_t s = 0; s < ns; ++s) {
    CircleFit fit;
    const FitStatus status = fit_circle(points, segments[s].first, segments[s].last,
                                        points.sensor_x_m, points.sensor_y_m, config.fit, fit);
    if (status == FitStatus::Ok) {
      ++stats.circles;
      if (n < capacity) {
        out[n++] = make_observation(fit.x_m, fit.y_m, fit.r_m, fit.var_centre_m2,
                                    fit.var_radius_m2, false);
      } else {
        ++stats.observations_dropped;
      }
    } else {
      ++stats.walls;
      n = static_cast<uint16_t>(n + wall_pieces(points, segments[s], config.wall_piece_m, out + n,
                                                static_cast<uint16_t>(capacity - n),
                                                stats.observations_dropped));
    }
  }
  return n;
}

void grow_circle(GrowingCircle& c, double px_m, double py_m) {
  ++c.points;
  const double dx = px_m - c.x_m;
  const double dy = py_m - c.y_m;
  const double d = hypot2(dx, dy);
  if (d <= c.r_m) return;  // already enclosed
  // Q: the point of the old circle farthest from P; the next circle has QP as its
  // diameter, so it touches the old one at Q and passes through P.
  const double qx = c.x_m - c.r_m * dx / d;
  const double qy = c.y_m - c.r_m * dy / d;
  c.x_m = 0.5 * (qx + px_m);
  c.y_m = 0.5 * (qy + py_m);
  c.r_m = 0.5 * (d + c.r_m);
}

void enclose_circles(GrowingCircle& a, const GrowingCircle& b) {
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  const double d = hypot2(dx, dy);
  const uint16_t points = static_cast<uint16_t>(a.points + b.points);
  if (d + b.r_m <= a.r_m) {
    a.points = points;
    return;  // b inside a
  }
  if (d + a.r_m <= b.r_m) {
    a = b;
    a.points = points;
    return;  // a inside b
  }
  // The diameter runs from a's far side to b's far side along the centre line.
  const double r = 0.5 * (d + a.r_m + b.r_m);
  a.x_m += (r - a.r_m) * dx / d;
  a.y_m += (r - a.r_m) * dy / d;
  a.r_m = r;
  a.points = points;
}

uint16_t growing_circles(const ScanPoints& points, const GrowingConfig& config,
                         GrowingCircle* out, uint16_t capacity, uint16_t& forced) {
  uint16_t n = 0;
  forced = 0;
  if (capacity == 0) return 0;
  for (uint16_t i = 0; i < points.count; ++i) {
    if (!points.is_valid(i)) continue;
    const double px = points.x_m(i);
    const double py = points.y_m(i);
    uint16_t best = UINT16_MAX;
    double best_gap = 0.0;
    for (uint16_t k = 0; k < n; ++k) {
      const double gap = hypot2(px - out[k].x_m, py - out[k].y_m) - out[k].r_m;
      if (best == UINT16_MAX || gap < best_gap) {
        best = k;
        best_gap = gap;
      }
    }
    if (best != UINT16_MAX && best_gap <= config.gate_m) {
      grow_circle(out[best], px, py);
    } else if (n < capacity) {
      out[n++] = GrowingCircle{px, py, config.initial_radius_m, 1};
    } else {
      ++forced;
      grow_circle(out[best], px, py);
    }
  }
  // The thesis's rule that clusters are further apart than C_r and never
  // overlap: join such pairs into the circle enclosing both, until none is left
  // (each join removes a circle, so at most n - 1 joins).
  bool joined = true;
  while (joined) {
    joined = false;
    for (uint16_t a = 0; a < n && !joined; ++a) {
      for (uint16_t b = static_cast<uint16_t>(a + 1u); b < n && !joined; ++b) {
        const double d = hypot2(out[b].x_m - out[a].x_m, out[b].y_m - out[a].y_m);
        if (d - out[a].r_m - out[b].r_m > config.gate_m) continue;
        enclose_circles(out[a], out[b]);
        out[b] = out[n - 1u];
        --n;
        joined = true;
      }
    }
  }
  return n;
}

}  // namespace ugv::mapper
