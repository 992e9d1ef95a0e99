#pragma once
// PTEM: the probabilistic threat exposure map of docs/design.md §6 (thesis eq. 5.5,
// isotropic), the field guidance descends:
//
//   f(r) = sum_i 1/(2 pi s_i) * exp(-|r - mu_i|^2 / (2 s_i)),   s_i = sigma_i^2
//
// with restricted area f >= f_r. Each obstacle's s_i is solved so that its own
// Gaussian alone crosses f_r at rho_i = obstacle radius + vehicle half-width +
// margin (the vehicle is a point to guidance, so the obstacle is grown by the
// vehicle's half-width). Overlapping Gaussians add: two obstacles closer than
// about 2*sqrt(rho^2 + 2 s ln 2) merge into one restricted area, which is what
// keeps the vehicle out of gaps narrower than itself.
//
// Value and gradient are analytic. RAM: 48 bytes per Gaussian, 1.5 KiB for 32.
#include <cstdint>

#include <Eigen/Core>

#include "machines/guidance/threat_field.hpp"

namespace ugv::ptem {

enum class SolveStatus : uint8_t {
  Ok,
  NoSolution,  // rho > 1/sqrt(pi e f_r): no single Gaussian reaches f_r that far out
  BadInput,    // rho <= 0, f_r <= 0 or not finite
};

const char* solve_status_name(SolveStatus s);

// The largest boundary radius one Gaussian can have at level f_r: 1/sqrt(pi e f_r).
double max_boundary_radius_m(double f_r);

// Solves rho^2 = 2 s ln(1/(2 pi s f_r)) for the smaller root s = sigma^2.
// hint_sigma2_m2 > 0: a nearby solution to start from.
SolveStatus solve_sigma2(double rho_m, double f_r, double& sigma2_m2, double hint_sigma2_m2 = 0.0);

// The forward relation: where one Gaussian of variance s crosses f_r (0 when its
// peak 1/(2 pi s) is below f_r).
double boundary_radius_m(double sigma2_m2, double f_r);

struct Gaussian {
  double mu_x_m;
  double mu_y_m;
  double sigma2_m2;
  double rho_m;        // the boundary radius asked for
  double peak;         // 1/(2 pi s)
  double inv_two_s;    // 1/(2 s)
};

enum class AddStatus : uint8_t { Ok, NoSolution, BadInput, Full };

class Ptem final : public guidance::ThreatField {
 public:
  static constexpr uint8_t kCapacity = 32;

  explicit Ptem(double restricted_level = 0.05) : f_r_(restricted_level) {}

  void clear() { count_ = 0; }
  // A Gaussian whose own boundary is at rho_m around mu (refused, not clamped,
  // when rho_m has no solution: the caller decides what a too-large obstacle is).
  AddStatus add(const Eigen::Vector2d& mu_nf_m, double rho_m);

  double value(const Eigen::Vector2d& p_nf_m) const override;
  Eigen::Vector2d gradient(const Eigen::Vector2d& p_nf_m) const override;
  double restricted_level() const override { return f_r_; }
  // Both at once (one exp per Gaussian).
  double value_and_gradient(const Eigen::Vector2d& p_nf_m, Eigen::Vector2d& grad) const;

  uint8_t size() const { return count_; }
  const Gaussian& gaussian(uint8_t i) const { return g_[i]; }
  double max_boundary_radius() const { return max_boundary_radius_m(f_r_); }

 private:
  Gaussian g_[kCapacity] = {};
  double f_r_;
  uint8_t count_ = 0;
  uint8_t filled_ = 0;  // slots written since construction
};

}  // namespace ugv::ptem
