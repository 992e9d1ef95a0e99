#pragma once
// One laser scan as the mapper takes it (the laser's message): what the CAN
// receiver assembles from the scan frames (docs/design.md §8), already on the master's clock.
//
// Geometry of the Hokuyo URG-04LX (docs/design.md §4): 1024 steps per revolution, the
// front is step 384, steps 44..725 are measurable; the sensor counts angles
// counter-clockwise, ours are positive to the right, so the bearing of step s is
// alpha(s) = -(s - 384) * 2 pi / 1024 (step 44 is +119.5 deg, to the right).
// The mirror turns once per 100 ms, so step s is measured at
//   t(s) = start_us + s * 100 ms / 1024,
// where start_us is the time the mirror passed step 0.
//
// With SCIP's cluster count c > 1 each return is the minimum of c adjacent
// steps; it is placed at the centre of its group (step first + i c + (c-1)/2),
// in angle and in time.
//
// RAM: 1376 bytes (682 ranges as uint16 millimetres, the sensor's own unit).
#include <cstdint>

#include "msg/units.hpp"

namespace ugv::msg {

inline constexpr uint16_t kStepsPerRevolution = 1024;
inline constexpr uint16_t kFrontStep = 384;
inline constexpr uint16_t kFirstMeasurableStep = 44;
inline constexpr uint16_t kLastMeasurableStep = 725;
inline constexpr uint16_t kMaxReturns = kLastMeasurableStep - kFirstMeasurableStep + 1;  // 682
inline constexpr uint32_t kRevolutionUs = 100000;
// Ranges below 20 mm are the URG-04LX's error codes (no echo, too bright, ...).
inline constexpr uint16_t kMinValidRangeMm = 20;

struct Scan {
  uint32_t start_us = 0;      // master clock time of step 0
  uint32_t seq = 0;           // scan counter (next scans and losses)
  uint16_t first_step = kFirstMeasurableStep;
  uint16_t last_step = kLastMeasurableStep;
  uint8_t cluster_count = 1;  // steps per return (SCIP cluster count), >= 1
  uint16_t count = 0;         // returns in range_mm
  uint16_t range_mm[kMaxReturns] = {};
};

// The number of returns a scan with these parameters carries.
constexpr uint16_t expected_returns(uint16_t first_step, uint16_t last_step, uint8_t cluster) {
  return cluster == 0 || last_step < first_step
             ? 0
             : static_cast<uint16_t>((last_step - first_step + cluster) / cluster);
}

// Whether the header is consistent (steps measurable, count matches the steps).
constexpr bool scan_header_valid(const Scan& s) {
  return s.cluster_count >= 1 && s.first_step >= kFirstMeasurableStep &&
         s.last_step <= kLastMeasurableStep && s.first_step <= s.last_step &&
         s.count == expected_returns(s.first_step, s.last_step, s.cluster_count) &&
         s.count <= kMaxReturns;
}

// The (possibly half-integer) step at the centre of return i.
constexpr double return_step(const Scan& s, uint16_t i) {
  return s.first_step + static_cast<double>(i) * s.cluster_count + (s.cluster_count - 1) * 0.5;
}

// Bearing of a step in the body frame (positive to the right), radians.
constexpr double step_bearing_rad(double step) {
  return -(step - kFrontStep) * (kTwoPi / kStepsPerRevolution);
}

// Offset of a step's measurement from start_us, microseconds (97.65625 us a step).
constexpr double step_time_offset_us(double step) {
  return step * (static_cast<double>(kRevolutionUs) / kStepsPerRevolution);
}

// Master-clock time of return i, rounded to the microsecond (the half-microsecond
// rounding moves a point by at most 3 um at 4 m when turning at 90 deg/s).
constexpr uint32_t return_time_us(const Scan& s, uint16_t i) {
  return s.start_us + static_cast<uint32_t>(step_time_offset_us(return_step(s, i)) + 0.5);
}

}  // namespace ugv::msg
