#pragma once
// The few functions the guidance machines share (what they exchange is in
// msg/messages.hpp). The bearing from a to b is atan2(b.Y − a.Y, b.X − a.X).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include "msg/units.hpp"
#include "msg/messages.hpp"

namespace ugv::guidance {

inline constexpr double kDefaultBaseTickS = 1e-3;

// cos x and sin x; below 0.2 rad (per-step increments and corrections) by
// their series to x^8 and x^9, within 3e-14 of them and far cheaper than the
// library's in software double on a core without FPU; the library's beyond.
inline void cos_sin(double x, double& c, double& s) {
  if (x > -0.2 && x < 0.2) {
    const double x2 = x * x;
    c = 1.0 - x2 * (0.5 - x2 * (1.0 / 24.0 - x2 * (1.0 / 720.0 - x2 * (1.0 / 40320.0))));
    s = x * (1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0 - x2 * (1.0 / 362880.0)))));
  } else {
    c = std::cos(x);
    s = std::sin(x);
  }
}

inline double bearing_rad(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  return std::atan2(to.y() - from.y(), to.x() - from.x());
}

// The unit vector of a heading: cos θ north, sin θ east.
inline Eigen::Vector2d heading_vector(double heading_rad) {
  return Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad));
}

inline bool finite(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

inline double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// A duration in seconds as whole base ticks (rounded; negative or NaN gives 0).
inline uint32_t ticks_from_s(double seconds, double base_tick_s) {
  const double t = seconds / base_tick_s;
  if (!(t > 0.0)) return 0;
  if (t >= 4.0e9) return 4000000000u;
  return static_cast<uint32_t>(t + 0.5);
}

// A stamp is fresh when its age is within the limit. Stamps slightly ahead of the
// clock (an offset estimate between node clocks) count as fresh within the same
// limit; anything further either way is stale.
inline bool fresh(uint32_t now_tick, uint32_t stamp_tick, uint32_t max_age_ticks) {
  const int64_t age = static_cast<int32_t>(now_tick - stamp_tick);
  const int64_t limit = max_age_ticks;
  return age <= limit && age >= -limit;
}

}  // namespace ugv::guidance
