#pragma once
// Analytic threat fields for the guidance tests: a sum of isotropic Gaussians
// f(r) = Σ 1/(2πσᵢ²)·exp(−|r − μᵢ|²/(2σᵢ²)) with a restricted level f_r
// (docs/design.md §6), written here from the formula, independent of the PTEM.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "machines/guidance/threat_field.hpp"

namespace ugv::guidance::test {

class GaussianField final : public ThreatField {
 public:
  static constexpr uint8_t kCapacity = 16;

  explicit GaussianField(double restricted_level) : f_r_(restricted_level) {}

  void add(const Eigen::Vector2d& mu_nf_m, double sigma_m) {
    if (count_ < kCapacity) {
      mu_[count_] = mu_nf_m;
      sigma_[count_] = sigma_m;
      ++count_;
    }
  }
  void clear() { count_ = 0; }
  uint8_t count() const { return count_; }

  double value(const Eigen::Vector2d& p) const override {
    double f = 0.0;
    for (uint8_t i = 0; i < count_; ++i) f += term(i, p);
    return f;
  }
  Eigen::Vector2d gradient(const Eigen::Vector2d& p) const override {
    Eigen::Vector2d g(0.0, 0.0);
    for (uint8_t i = 0; i < count_; ++i) g -= (p - mu_[i]) / (sigma_[i] * sigma_[i]) * term(i, p);
    return g;
  }
  double restricted_level() const override { return f_r_; }

  // The restricted radius of one Gaussian: ρ² = 2σ² ln(1/(2πσ² f_r)).
  static double boundary_radius(double sigma_m, double f_r) {
    const double pi = 3.14159265358979323846;
    return std::sqrt(2.0 * sigma_m * sigma_m * std::log(1.0 / (2.0 * pi * sigma_m * sigma_m * f_r)));
  }

 private:
  double term(uint8_t i, const Eigen::Vector2d& p) const {
    const double pi = 3.14159265358979323846;
    const double s2 = sigma_[i] * sigma_[i];
    return std::exp(-(p - mu_[i]).squaredNorm() / (2.0 * s2)) / (2.0 * pi * s2);
  }

  double f_r_;
  Eigen::Vector2d mu_[kCapacity];
  double sigma_[kCapacity] = {};
  uint8_t count_ = 0;
};

// The thesis threshold (Table 7.2) and a σ whose restricted radius is 0.543 m,
// about what the PTEM gives a 0.127 m post with half-width and margin added.
inline constexpr double kFr = 0.01;
inline constexpr double kSigma = 0.15;

}  // namespace ugv::guidance::test
