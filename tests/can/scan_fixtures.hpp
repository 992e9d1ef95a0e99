#pragma once
// Laser scans for the CAN tests: a room seen by an URG-04LX, computed by ray casting
// (the geometry of docs/design.md §4), with deterministic noise and the sensor's error
// codes where a beam has no echo.
#include <cmath>
#include <cstdint>

#include "machines/can/scan_codec.hpp"

namespace ugv::can::test {

// A 6 m × 4 m room (X north 0…6, Y east 0…4), the vehicle at (1.5, 2.0) heading 30°,
// a 0.127 m cylinder at (3.0, 2.6), steps 44…725 (682 ranges). Beams longer than
// 5600 mm, and one in 40 at random, come back as error codes (1…19).
inline void room_scan(LaserScan& scan, uint32_t seed = 1) {
  scan.first_step = 44;
  scan.last_step = 725;
  scan.cluster = 1;
  scan.count = range_count(44, 725, 1);
  scan.start_time_us = 1000000u;
  const double pi = 3.141592653589793;
  const double xv = 1.5, yv = 2.0, theta = 30.0 * pi / 180.0;
  const double cx = 3.0, cy = 2.6, cr = 0.127;
  uint32_t x = seed;
  for (uint16_t i = 0; i < scan.count; ++i) {
    const int step = scan.first_step + i;
    const double alpha = -(step - 384) * 2.0 * pi / 1024.0;
    const double dx = std::cos(theta + alpha), dy = std::sin(theta + alpha);
    double r = 1e9;
    // Walls X = 0, X = 6, Y = 0, Y = 4.
    if (dx > 1e-12) r = std::fmin(r, (6.0 - xv) / dx);
    if (dx < -1e-12) r = std::fmin(r, (0.0 - xv) / dx);
    if (dy > 1e-12) r = std::fmin(r, (4.0 - yv) / dy);
    if (dy < -1e-12) r = std::fmin(r, (0.0 - yv) / dy);
    // Cylinder: |p + t d − c| = cr.
    const double px = xv - cx, py = yv - cy;
    const double b = px * dx + py * dy, c = px * px + py * py - cr * cr;
    const double disc = b * b - c;
    if (disc >= 0) {
      const double t = -b - std::sqrt(disc);
      if (t > 0) r = std::fmin(r, t);
    }
    x = x * 1664525u + 1013904223u;
    const int noise_mm = static_cast<int>((x >> 16) % 21) - 10;  // ±10 mm
    int mm = static_cast<int>(r * 1000.0 + 0.5) + noise_mm;
    x = x * 1664525u + 1013904223u;
    if (mm > 5600 || (x >> 24) % 40 == 0) mm = 1 + static_cast<int>((x >> 8) % 19);
    scan.range_mm[i] = static_cast<uint16_t>(mm);
  }
}

}  // namespace ugv::can::test
