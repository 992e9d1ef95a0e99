#pragma once
// The constants and the one angle convention every component shares.
//
// Angles are radians, wrapped to (−π, π]; headings are measured from NF X (true
// north) towards Y (east), i.e. clockwise seen from above (docs/design.md §4).
// Time on a node is its base tick (1 kHz): kTickUs microseconds each.
#include <cmath>
#include <cstdint>

namespace ugv::msg {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

// Microseconds per base tick: every node's scheduler and the clock it puts on
// the bus (the boards run SysTick at 1 kHz).
inline constexpr uint32_t kTickUs = 1000;

// Wraps an angle to (−π, π]. NaN stays NaN (callers test for finiteness).
inline double wrap_pi(double angle_rad) {
  // Within a turn of the range (sums and differences of wrapped angles) one
  // step is exact to a rounding and costs an addition; remainder() is a loop in
  // software on a processor without FPU.
  if (angle_rad > kPi) {
    if (angle_rad <= 3.0 * kPi) return angle_rad - kTwoPi;
  } else if (angle_rad <= -kPi) {
    if (angle_rad > -3.0 * kPi) return angle_rad + kTwoPi;
  } else {
    return angle_rad;  // NaN too
  }
  double a = std::remainder(angle_rad, kTwoPi);  // [−π, π]
  if (a <= -kPi) a += kTwoPi;
  return a;
}

// The base tick of a clock time `us` (this node's clock = tick · tick_us modulo
// 2^32), seen at tick `now_tick`: by the age, so that both wraps are harmless.
constexpr uint32_t tick_of_local_us(uint32_t now_tick, uint32_t us, uint32_t tick_us = kTickUs) {
  const int32_t age_us = static_cast<int32_t>(now_tick * tick_us - us);
  const int32_t half = static_cast<int32_t>(tick_us / 2);
  const int32_t ticks = age_us >= 0 ? (age_us + half) / static_cast<int32_t>(tick_us)
                                    : -((-age_us + half) / static_cast<int32_t>(tick_us));
  return now_tick - static_cast<uint32_t>(ticks);
}

}  // namespace ugv::msg
