#pragma once
// Test-side world for the mapper: an analytic vehicle trajectory, cylinders, a
// fixed-seed normal generator of our own (std::normal_distribution differs
// between libraries), and URG-04LX-like scans made by exact ray-circle
// intersection at each return's own time. Written from the geometry, not from
// the mapper's code: a ray leaves the sensor towards world bearing
// heading + alpha (both clockwise from north), i.e. direction (cos, sin) in
// (north, east); the sensor sits at forward * mount_x + right * mount_y, with
// forward = (cos h, sin h) and right = (-sin h, cos h) (facing north, right is
// east).
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "msg/scan.hpp"
#include "machines/pose_history/pose_history.hpp"
#include "msg/units.hpp"

namespace ugv::mapper::test {
inline constexpr double kDeg = msg::kPi / 180.0;

struct TruePose {
  double x_m;
  double y_m;
  double heading_rad;
  double speed_mps = 0.0;
};
using Trajectory = std::function<TruePose(double t_s)>;

struct Circle {
  double x_m;
  double y_m;
  double r_m;
};

// splitmix64 + Box-Muller: the same numbers on every machine.
class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed) {}
  uint64_t next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return ((next() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }  // (0, 1)
  double normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = uniform();
    const double u2 = uniform();
    const double m = std::sqrt(-2.0 * std::log(u1));
    spare_ = m * std::sin(2.0 * msg::kPi * u2);
    have_spare_ = true;
    return m * std::cos(2.0 * msg::kPi * u2);
  }

 private:
  uint64_t s_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

// Dead reckoning's output, sampled from the true trajectory every period_us.
inline void fill_history(pose_history::PoseHistory& h, const Trajectory& traj, uint32_t from_us,
                         uint32_t to_us, uint32_t period_us = 10000) {
  for (uint32_t t = from_us; static_cast<int32_t>(t - to_us) <= 0; t += period_us) {
    const TruePose p = traj(t * 1e-6);
    pose_history::PoseRecord q;
    q.t_us = t;
    q.x_m = static_cast<float>(p.x_m);
    q.y_m = static_cast<float>(p.y_m);
    q.heading_rad = static_cast<float>(msg::wrap_pi(p.heading_rad));
    q.speed_mps = static_cast<float>(p.speed_mps);
    h.push(q);
  }
}

inline double return_step_of(const msg::Scan& s, uint16_t i) {
  return s.first_step + i * static_cast<double>(s.cluster_count) + (s.cluster_count - 1) * 0.5;
}
// Bearing of step s, positive to the right: the sensor counts counter-clockwise
// from step 384 at 1024 steps a turn.
inline double bearing_of_step(double step) { return (384.0 - step) * 2.0 * msg::kPi / 1024.0; }
// Exact time of a step after the scan's start (100 ms a revolution).
inline double step_time_s(const msg::Scan& s, double step) {
  return s.start_us * 1e-6 + step * 0.1 / 1024.0;
}

struct SensorPose {
  double x_m;
  double y_m;
  double heading_rad;
};

inline SensorPose sensor_pose(const TruePose& v, double mount_x_fwd_m, double mount_y_right_m) {
  const double fx = std::cos(v.heading_rad);
  const double fy = std::sin(v.heading_rad);
  const double rx = -std::sin(v.heading_rad);
  const double ry = std::cos(v.heading_rad);
  return SensorPose{v.x_m + mount_x_fwd_m * fx + mount_y_right_m * rx,
                    v.y_m + mount_x_fwd_m * fy + mount_y_right_m * ry, v.heading_rad};
}

// Distance along the ray (x, y) + t (cos b, sin b) to the first crossing of the
// circle's outline, or -1.
inline double ray_to_circle(double x, double y, double bearing, const Circle& c, bool from_inside) {
  const double dx = std::cos(bearing);
  const double dy = std::sin(bearing);
  const double ox = x - c.x_m;
  const double oy = y - c.y_m;
  const double b = dx * ox + dy * oy;
  const double q = ox * ox + oy * oy - c.r_m * c.r_m;
  const double disc = b * b - q;
  if (disc < 0.0) return -1.0;
  const double t = from_inside ? -b + std::sqrt(disc) : -b - std::sqrt(disc);
  return t > 0.0 ? t : -1.0;
}

struct ScanWorld {
  std::vector<Circle> cylinders;           // seen from outside
  std::vector<Circle> rings;               // seen from inside (a round room)
  double mount_x_fwd_m = 0.0;
  double mount_y_right_m = 0.0;
  double noise_m = 0.0;
  double max_echo_m = 4.0;                 // beyond: no echo (error code 0)
};

// A full 682-return scan starting at start_us; with truth_x/y (if given) the
// exact world point of each return (NaN where there is none).
inline void synth_scan(msg::Scan& scan, uint32_t start_us, const Trajectory& traj, const ScanWorld& w,
                       Rng* rng, std::vector<double>* truth_x = nullptr,
                       std::vector<double>* truth_y = nullptr, uint8_t cluster = 1) {
  scan = msg::Scan{};
  scan.start_us = start_us;
  scan.first_step = msg::kFirstMeasurableStep;
  scan.last_step = msg::kLastMeasurableStep;
  scan.cluster_count = cluster;
  scan.count = msg::expected_returns(scan.first_step, scan.last_step, cluster);
  if (truth_x != nullptr) truth_x->assign(scan.count, NAN);
  if (truth_y != nullptr) truth_y->assign(scan.count, NAN);
  for (uint16_t i = 0; i < scan.count; ++i) {
    const double step = return_step_of(scan, i);
    const SensorPose sp =
        sensor_pose(traj(step_time_s(scan, step)), w.mount_x_fwd_m, w.mount_y_right_m);
    const double bearing = sp.heading_rad + bearing_of_step(step);
    double best = -1.0;
    for (const Circle& c : w.cylinders) {
      const double t = ray_to_circle(sp.x_m, sp.y_m, bearing, c, false);
      if (t > 0.0 && (best < 0.0 || t < best)) best = t;
    }
    for (const Circle& c : w.rings) {
      const double t = ray_to_circle(sp.x_m, sp.y_m, bearing, c, true);
      if (t > 0.0 && (best < 0.0 || t < best)) best = t;
    }
    if (best < 0.0 || best > w.max_echo_m) {
      scan.range_mm[i] = 0;
      continue;
    }
    if (truth_x != nullptr) (*truth_x)[i] = sp.x_m + best * std::cos(bearing);
    if (truth_y != nullptr) (*truth_y)[i] = sp.y_m + best * std::sin(bearing);
    const double r = best + (rng != nullptr ? w.noise_m * rng->normal() : 0.0);
    const long mm = std::lround(r * 1000.0);
    scan.range_mm[i] = static_cast<uint16_t>(mm < 0 ? 0 : (mm > 65535 ? 65535 : mm));
  }
}

}  // namespace ugv::mapper::test
