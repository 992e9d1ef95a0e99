#pragma once
// A scan (msg::Scan) -> navigation-frame points, each return with the pose of its own time.
//
// For return i at range r and body bearing alpha (positive right), measured at
// t_i (scan.hpp), with the vehicle at p_v(t_i), heading theta(t_i) (from X/north
// towards Y/east) and the LRF mounted at m = (x forward, y right) on the body:
//
//   p_NF = p_v + R(theta) (m + r (cos alpha, sin alpha)),
//   R(theta) = [[cos theta, -sin theta], [sin theta, cos theta]]
//
// so with m = 0: X = Xv + r cos(theta + alpha), Y = Yv + r sin(theta + alpha)
// (docs/design.md §4). The thesis prints the transpose of R (its eq. 5.3-5.4), which
// agrees only at theta = 0.
//
// Each return gets the pose of its own exact time (interpolated in the pose
// history, linear in position, shortest arc in heading); see transform_scan for
// how that is done without four trigonometric calls per return.
//
// The points are kept relative to the LRF at the scan's middle return, in whole
// micrometres: the transform and the segmentation then run in integer
// arithmetic, which a Cortex-M3 without FPU does in a cycle where a software
// double takes tens (transform_scan says how). int32 micrometres reach 2.1 km.
//
// RAM: ScanPoints is 5560 bytes (682 int32 pairs, validity bits, the sensor pose).
#include <cstdint>

#include "msg/scan.hpp"
#include "machines/pose_history/pose_history.hpp"

namespace ugv::mapper {

enum class PoseTiming : uint8_t {
  PerReturn,   // the pose at each return's own time (the right thing)
  ScanMiddle,  // one pose per scan, at its middle return (for comparison only)
};

struct TransformConfig {
  double mount_x_fwd_m = 0.0;    // LRF position on the body, forward of the pose point
  double mount_y_right_m = 0.0;  // and to the right of it
  uint16_t max_range_mm = 3800;  // longer ranges are dropped (URG-04LX: 3.82 m measured)
  PoseTiming timing = PoseTiming::PerReturn;
};

enum class TransformStatus : uint8_t {
  Ok,
  BadScan,   // header inconsistent
  NoPose,    // the history is empty
  TooOld,    // the scan's first return is older than the history
  InFuture,  // the scan's last return is newer than the newest pose
};

struct ScanPoints {
  // NF north and east of return i minus the sensor's position (sensor_x_m,
  // sensor_y_m), micrometres.
  int32_t x_um[msg::kMaxReturns];
  int32_t y_um[msg::kMaxReturns];
  uint32_t valid_bits[(msg::kMaxReturns + 31) / 32];
  uint16_t count = 0;         // returns (valid or not), as in the scan
  uint16_t valid = 0;         // returns placed
  uint16_t out_of_range = 0;  // error codes and beyond max_range_mm
  uint16_t pose_gaps = 0;     // valid ranges whose time fell into a pose-history gap
  // The LRF at the scan's middle return: where the scan was seen from (the
  // field-of-view test of the tracks) and the origin of the points.
  double sensor_x_m = 0.0;
  double sensor_y_m = 0.0;
  double sensor_heading_rad = 0.0;

  bool is_valid(uint16_t i) const { return (valid_bits[i >> 5] >> (i & 31u)) & 1u; }
  // Return i in NF, metres.
  double x_m(uint16_t i) const { return sensor_x_m + x_um[i] * 1e-6; }
  double y_m(uint16_t i) const { return sensor_y_m + y_um[i] * 1e-6; }
};

// Whether the history can place every return of the scan (Ok), or why not.
TransformStatus scan_coverage(const msg::Scan& scan, const pose_history::PoseHistory& history);

TransformStatus transform_scan(const msg::Scan& scan, const pose_history::PoseHistory& history,
                               const TransformConfig& config, ScanPoints& out);

}  // namespace ugv::mapper
