#include "machines/ptem/ptem.hpp"

#include <cmath>
#include "msg/units.hpp"

namespace ugv::ptem {

namespace {
constexpr double kE = 2.71828182845904523536;
// Far Gaussians are skipped: exp(-60) = 8.8e-27 of a peak cannot move f across
// any sensible f_r, and exp() is the expensive part on a processor without FPU.
constexpr double kMaxExponent = 60.0;
}  // namespace

const char* solve_status_name(SolveStatus s) {
  switch (s) {
    case SolveStatus::Ok: return "ok";
    case SolveStatus::NoSolution: return "no_solution";
    case SolveStatus::BadInput: return "bad_input";
  }
  return "?";
}

double max_boundary_radius_m(double f_r) { return 1.0 / std::sqrt(msg::kPi * kE * f_r); }

double boundary_radius_m(double sigma2_m2, double f_r) {
  const double q = 1.0 / (2.0 * msg::kPi * sigma2_m2 * f_r);  // peak / f_r
  if (!(q > 1.0)) return 0.0;
  return std::sqrt(2.0 * sigma2_m2 * std::log(q));
}

// The boundary of one Gaussian, f(rho) = f_r:
//   1/(2 pi s) exp(-rho^2/(2 s)) = f_r   =>   rho^2 = 2 s ln(1/(2 pi s f_r)).
// With u = 2 pi f_r s (the ratio f_r / peak, 0 < u < 1 for a restricted core)
// this is  -u ln u = pi f_r rho^2 =: k.  -u ln u rises from 0 at u = 0 to its
// maximum 1/e at u = 1/e and falls back to 0 at u = 1, so:
//   k > 1/e   no solution: rho > 1/sqrt(pi e f_r) (max_boundary_radius_m);
//   k < 1/e   two roots, u1 < 1/e < u2.
// The smaller root is taken. It is the sharp Gaussian (peak/f_r = 1/u1 > e) that
// goes to sigma -> 0 as the obstacle shrinks. The larger root is a broad, nearly
// flat Gaussian whose peak is at most e times f_r: its slope at the boundary is
// weak (guidance gets little push out of it), its tails reach far beyond rho and
// raise every neighbour above f_r, and as rho -> 0 it does not shrink at all
// (s -> 1/(2 pi f_r)), i.e. a small obstacle would be a wide flat plateau.
//
// Writing L = ln u (L <= -1 on the smaller branch), -u ln u = k becomes
// L e^L = -k (L = W_-1(-k), Lambert's lower branch), or in logs
//   q(L) = L + ln(-L) - ln k = 0,  q'(L) = 1 + 1/L >= 0 on L <= -1,
// increasing from -inf to q(-1) = -1 - ln k >= 0. The root is bracketed by
// [2 ln k - 1, -1] (q(2 ln k - 1) = ln(1 + 2a) - a - 1 < 0 for a = -ln k >= 1)
// and found by Newton's method kept inside the bracket (bisection when a step
// would leave it; Newton alone stalls at the double root k = 1/e).
SolveStatus solve_sigma2(double rho_m, double f_r, double& sigma2_m2, double hint_sigma2_m2) {
  if (!(rho_m > 0.0) || !(f_r > 0.0) || !std::isfinite(rho_m) || !std::isfinite(f_r)) {
    return SolveStatus::BadInput;
  }
  const double k = msg::kPi * f_r * rho_m * rho_m;
  if (!(k > 0.0) || !std::isfinite(k)) return SolveStatus::BadInput;
  if (k > 1.0 / kE) return SolveStatus::NoSolution;
  const double ln_k = std::log(k);
  double lo = 2.0 * ln_k - 1.0;
  double hi = -1.0;
  // Start from the asymptote of W_-1 for small k, clamped into the bracket.
  // or from a nearby solution (the same obstacle's last one: a step or two).
  double L = hint_sigma2_m2 > 0.0 ? std::log(2.0 * msg::kPi * f_r * hint_sigma2_m2)
                                  : ln_k - std::log(-ln_k < 1.0 ? 1.0 : -ln_k);
  if (!(L > lo && L < hi)) L = 0.5 * (lo + hi);
  for (int i = 0; i < 200; ++i) {
    const double q = L + std::log(-L) - ln_k;
    if (q == 0.0) break;
    if (q < 0.0) {
      lo = L;
    } else {
      hi = L;
    }
    const double slope = 1.0 + 1.0 / L;
    double next = slope > 0.0 ? L - q / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = next - L;
    L = next;
    if (std::fabs(step) <= 1e-15 * std::fabs(L) || hi - lo <= 1e-15 * std::fabs(L)) break;
  }
  sigma2_m2 = std::exp(L) / (2.0 * msg::kPi * f_r);
  return SolveStatus::Ok;
}

AddStatus Ptem::add(const Eigen::Vector2d& mu_nf_m, double rho_m) {
  if (!std::isfinite(mu_nf_m.x()) || !std::isfinite(mu_nf_m.y())) return AddStatus::BadInput;
  double s = 0.0;
  // The map is rebuilt from the tracks every scan, mostly with the radii it
  // had: the slot's last Gaussian is reused when its radius is the same, and
  // starts the solver when it is not (clear() leaves the slots as they were).
  const bool had = count_ < filled_;
  const Gaussian& last = g_[count_ < kCapacity ? count_ : kCapacity - 1];
  SolveStatus solved = SolveStatus::Ok;
  if (had && last.rho_m == rho_m && std::isfinite(rho_m)) {
    s = last.sigma2_m2;
  } else {
    solved = solve_sigma2(rho_m, f_r_, s, had ? last.sigma2_m2 : 0.0);
  }
  switch (solved) {
    case SolveStatus::Ok: break;
    case SolveStatus::NoSolution: return AddStatus::NoSolution;
    case SolveStatus::BadInput: return AddStatus::BadInput;
  }
  if (count_ == kCapacity) return AddStatus::Full;
  Gaussian& g = g_[count_++];
  if (count_ > filled_) filled_ = count_;
  g.mu_x_m = mu_nf_m.x();
  g.mu_y_m = mu_nf_m.y();
  g.sigma2_m2 = s;
  g.rho_m = rho_m;
  g.peak = 1.0 / (2.0 * msg::kPi * s);
  g.inv_two_s = 1.0 / (2.0 * s);
  return AddStatus::Ok;
}

double Ptem::value_and_gradient(const Eigen::Vector2d& p, Eigen::Vector2d& grad) const {
  double f = 0.0;
  double gx = 0.0;
  double gy = 0.0;
  for (uint8_t i = 0; i < count_; ++i) {
    const Gaussian& g = g_[i];
    const double dx = p.x() - g.mu_x_m;
    const double dy = p.y() - g.mu_y_m;
    const double e = (dx * dx + dy * dy) * g.inv_two_s;
    if (e > kMaxExponent) continue;
    const double fi = g.peak * std::exp(-e);
    f += fi;
    // d/dr exp(-|r - mu|^2 / (2 s)) = -(r - mu)/s * exp(...)
    const double w = -2.0 * g.inv_two_s * fi;
    gx += w * dx;
    gy += w * dy;
  }
  grad = Eigen::Vector2d(gx, gy);
  return f;
}

double Ptem::value(const Eigen::Vector2d& p) const {
  double f = 0.0;
  for (uint8_t i = 0; i < count_; ++i) {
    const Gaussian& g = g_[i];
    const double dx = p.x() - g.mu_x_m;
    const double dy = p.y() - g.mu_y_m;
    const double e = (dx * dx + dy * dy) * g.inv_two_s;
    if (e > kMaxExponent) continue;
    f += g.peak * std::exp(-e);
  }
  return f;
}

Eigen::Vector2d Ptem::gradient(const Eigen::Vector2d& p) const {
  Eigen::Vector2d g;
  value_and_gradient(p, g);
  return g;
}

}  // namespace ugv::ptem
