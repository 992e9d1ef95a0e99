#include "machines/mapper/clusters.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/Core>

namespace ugv::mapper {

namespace {
constexpr double kStepRad = 2.0 * 3.14159265358979323846 / kStepsPerRevolution;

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

uint16_t segment_scan(const Scan& scan, const ScanPoints& points, const SegmentConfig& config,
                      Segment* out, uint16_t capacity, uint16_t& dropped) {
  uint16_t n = 0;
  dropped = 0;
  bool open = false;
  Segment cur{0, 0, 0};
  uint16_t prev = 0;
  // sin(dphi)/sin(lambda - dphi) for returns next to each other, the common case.
  const double step_rad = kStepRad * scan.cluster_count;
  const double adjacent_factor =
      step_rad < config.lambda_rad ? std::sin(step_rad) / std::sin(config.lambda_rad - step_rad) : -1.0;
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
      const double dphi = gap * step_rad;
      bool joined = false;
      if (dphi < config.lambda_rad) {
        const double factor = gap == 1 ? adjacent_factor
                                       : std::sin(dphi) / std::sin(config.lambda_rad - dphi);
        const double r_prev_m = scan.range_mm[prev] * 1e-3;
        const double d_max = r_prev_m * factor + 3.0 * config.sigma_r_m;
        // Squared: a square root per return is a large share of a scan's cost on
        // a processor without floating-point hardware.
        const double dx = static_cast<double>(points.x_m[i]) - points.x_m[prev];
        const double dy = static_cast<double>(points.y_m[i]) - points.y_m[prev];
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

FitStatus fit_circle(const ScanPoints& points, uint16_t first, uint16_t last, double sensor_x_m,
                     double sensor_y_m, const FitConfig& config, CircleFit& out) {
  out = CircleFit{};
  uint16_t valid = 0;
  for (uint16_t i = first; i <= last; ++i) valid = static_cast<uint16_t>(valid + (points.is_valid(i) ? 1 : 0));
  const uint16_t cap = config.max_points < 3 ? 3 : config.max_points;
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
  // Work relative to the centroid: the sums of squares stay well conditioned far
  // from the NF origin.
  double mx = 0.0;
  double my = 0.0;
  uint16_t n = 0;
  take = 0;
  for (uint16_t i = first; i <= last; ++i) {
    if (!used(i)) continue;
    mx += points.x_m[i];
    my += points.y_m[i];
    ++n;
  }
  out.points = n;
  if (n < 3) return FitStatus::TooFew;
  mx /= n;
  my /= n;

  // Kasa: minimise sum (u^2 + v^2 + D u + E v + F)^2, linear in (D, E, F).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double spread = 0.0;
  take = 0;
  for (uint16_t i = first; i <= last; ++i) {
    if (!used(i)) continue;
    const double u = points.x_m[i] - mx;
    const double v = points.y_m[i] - my;
    const Eigen::Vector3d row(u, v, 1.0);
    A.noalias() += row * row.transpose();
    b -= row * (u * u + v * v);
    spread += u * u + v * v;
  }
  spread /= n;  // mean square distance from the centroid
  if (!(spread > 1e-12)) return FitStatus::Degenerate;
  const Eigen::LDLT<Eigen::Matrix3d> kasa(A);
  const Eigen::Vector3d d_pivots = kasa.vectorD().cwiseAbs();
  // Collinear points leave one direction of (D, E) unconstrained.
  if (kasa.info() != Eigen::Success || d_pivots.minCoeff() <= 1e-9 * d_pivots.maxCoeff()) {
    return FitStatus::Degenerate;
  }
  const Eigen::Vector3d def = kasa.solve(b);
  double a = -0.5 * def(0);
  double c = -0.5 * def(1);
  const double r2 = a * a + c * c - def(2);
  if (!(r2 > 0.0)) return FitStatus::Degenerate;
  double r = std::sqrt(r2);
  out.kasa_x_m = mx + a;
  out.kasa_y_m = my + c;
  out.kasa_r_m = r;
  // A wall gives a large Kasa circle. Kasa underestimates the radius of a short
  // noisy arc, never overestimates it threefold, so a Kasa radius three times
  // the largest obstacle is a wall without the cost of the geometric fit.
  if (r > 3.0 * config.max_radius_m) return FitStatus::TooLarge;

  // Gauss-Newton on the geometric residuals e_i = |p_i - c| - R.
  auto cost = [&](double ca, double cc, double cr) {
    double s = 0.0;
    take = 0;
    for (uint16_t i = first; i <= last; ++i) {
      if (!used(i)) continue;
      const double e = hypot2(points.x_m[i] - mx - ca, points.y_m[i] - my - cc) - cr;
      s += e * e;
    }
    return s;
  };
  double sse = cost(a, c, r);
  Eigen::Matrix3d JtJ = Eigen::Matrix3d::Identity();
  uint8_t it = 0;
  for (; it < config.iterations; ++it) {
    JtJ.setZero();
    Eigen::Vector3d Jte = Eigen::Vector3d::Zero();
    take = 0;
    for (uint16_t i = first; i <= last; ++i) {
      if (!used(i)) continue;
      const double du = points.x_m[i] - mx - a;
      const double dv = points.y_m[i] - my - c;
      const double dist = hypot2(du, dv);
      if (dist < 1e-12) continue;  // a point on the centre has no direction
      const Eigen::Vector3d J(-du / dist, -dv / dist, -1.0);
      JtJ.noalias() += J * J.transpose();
      Jte += J * (dist - r);
    }
    const Eigen::LDLT<Eigen::Matrix3d> gn(JtJ);
    const Eigen::Vector3d piv = gn.vectorD().cwiseAbs();
    if (gn.info() != Eigen::Success || piv.minCoeff() <= 1e-12 * piv.maxCoeff()) break;
    Eigen::Vector3d step = -gn.solve(Jte);
    // Halve the step until the cost does not rise (a few times at most).
    double next = cost(a + step(0), c + step(1), r + step(2));
    for (int h = 0; h < 8 && next > sse; ++h) {
      step *= 0.5;
      next = cost(a + step(0), c + step(1), r + step(2));
    }
    if (next > sse) break;
    a += step(0);
    c += step(1);
    r += step(2);
    sse = next;
    if (step.norm() < 1e-7) {
      ++it;
      break;
    }
  }
  out.iterations = it;
  if (r < 0.0) r = -r;  // (c, -R) describes the same circle
  out.x_m = mx + a;
  out.y_m = my + c;
  out.r_m = r;
  out.rms_m = std::sqrt(sse / n);
  // Covariance s^2 (J^T J)^-1, the residual scale floored by the sensor noise so
  // a lucky near-perfect fit of few points is not taken as certain.
  const double dof = n > 3 ? static_cast<double>(n - 3) : 1.0;
  double s2 = sse / dof;
  if (s2 < config.sigma_r_m * config.sigma_r_m) s2 = config.sigma_r_m * config.sigma_r_m;
  // 3x3 closed-form inverse (J^T J was checked positive definite above).
  const Eigen::Matrix3d C = JtJ.inverse() * s2;
  out.var_centre_m2 = 0.5 * (C(0, 0) + C(1, 1));
  out.var_radius_m2 = C(2, 2);
  if (!std::isfinite(out.var_centre_m2) || !std::isfinite(out.var_radius_m2) ||
      !std::isfinite(r)) {
    return FitStatus::Degenerate;
  }
  if (r > config.max_radius_m) return FitStatus::TooLarge;
  // The sensor sees the near side of a cylinder: its centre lies beyond the
  // points. A circle bulging away from the sensor is a concave wall or a corner.
  const double to_centre = hypot2(out.x_m - sensor_x_m, out.y_m - sensor_y_m);
  const double to_points = hypot2(mx - sensor_x_m, my - sensor_y_m);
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
  while (i <= seg.last) {
    if (!points.is_valid(i)) {
      ++i;
      continue;
    }
    const double x0 = points.x_m[i];
    const double y0 = points.y_m[i];
    uint16_t j = i;
    uint16_t end = i;
    double sx = 0.0;
    double sy = 0.0;
    uint16_t k = 0;
    for (; j <= seg.last; ++j) {
      if (!points.is_valid(j)) continue;
      if (hypot2(points.x_m[j] - x0, points.y_m[j] - y0) > piece_m) break;
      sx += points.x_m[j];
      sy += points.y_m[j];
      ++k;
      end = j;
    }
    const double cx = sx / k;
    const double cy = sy / k;
    double r = 0.0;
    for (uint16_t m = i; m <= end; ++m) {
      if (!points.is_valid(m)) continue;
      const double d = hypot2(points.x_m[m] - cx, points.y_m[m] - cy);
      if (d > r) r = d;
    }
    if (n < capacity) {
      // A piece is only as well placed as the chunking of the wall into pieces,
      // which changes with the viewpoint: a quarter of a piece.
      const double sd = 0.25 * piece_m;
      out[n++] = make_observation(cx, cy, r, sd * sd, sd * sd, true);
    } else {
      ++dropped;
    }
    i = static_cast<uint16_t>(end + 1u);
  }
  return n;
}

}  // namespace

uint16_t breakpoint_observations(const Scan& scan, const ScanPoints& points,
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
    const double px = points.x_m[i];
    const double py = points.y_m[i];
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
