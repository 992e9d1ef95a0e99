#pragma once
// What the guidance machines exchange, and the few functions they share.
//
// Frames and signs (docs/design.md §4): NF X = true north, Y = east; heading θ is
// measured from X towards Y (clockwise seen from above); the bearing from a to b
// is atan2(b.Y − a.Y, b.X − a.X). Every time stamp is a base tick of the master
// node's clock (1 kHz by default); stamps taken on other nodes are converted to
// it where they arrive, so an age is always one unsigned subtraction.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace ugv::guidance {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDefaultBaseTickS = 1e-3;

// The vehicle's pose as dead reckoning publishes it.
struct Pose {
  Eigen::Vector2d p_nf_m{0.0, 0.0};
  double heading_rad = 0.0;
  double speed_mps = 0.0;
  uint32_t stamp_tick = 0;  // when the pose was valid
  bool valid = false;       // false until the first pose, or when dead reckoning lost it
};

// The waypoint manager's view of the mission.
struct WaypointStatus {
  Eigen::Vector2d current_nf_m{0.0, 0.0};  // the waypoint being pursued (the last one once done)
  uint8_t index = 0;                       // of current_nf_m in the list
  uint8_t count = 0;                       // waypoints in the list
  uint16_t generation = 0;                 // +1 for every list that takes effect
  bool active = false;                     // a mission is loaded and not finished
  bool stop = false;                       // the vehicle is inside the last waypoint's circle
};

// The virtual target the follower pursues.
struct VtStatus {
  Eigen::Vector2d p_nf_m{0.0, 0.0};
  bool active = false;   // moving, waiting or leashed: there is something to pursue
  bool waiting = false;  // parked on a waypoint until the vehicle reaches its circle
};

// Guidance's output, consumed by the tank controller in the control slot.
struct GuidanceCommand {
  double heading_rad = 0.0;  // NF, (−π, π]
  double speed_mps = 0.0;    // ≥ 0
  uint32_t stamp_tick = 0;   // the release that computed it (its age tells a dead nav slot)
  bool stop = false;         // the mission is finished: the controller must hold the vehicle
  bool valid = false;        // false until guidance has produced a command
};

// Wraps an angle to (−π, π]. NaN stays NaN (callers test for finiteness).
inline double wrap_pi(double angle_rad) {
  // Within a turn of the range (sums and differences of wrapped angles) one
  // step is exact to a rounding and costs an addition; remainder() is a loop in
  // software on a processor without FPU.
  if (angle_rad > kPi) {
    if (angle_rad <= 3.0 * kPi) return angle_rad - 2.0 * kPi;
  } else if (angle_rad <= -kPi) {
    if (angle_rad > -3.0 * kPi) return angle_rad + 2.0 * kPi;
  } else {
    return angle_rad;  // NaN too
  }
  double a = std::remainder(angle_rad, 2.0 * kPi);  // [−π, π]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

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
