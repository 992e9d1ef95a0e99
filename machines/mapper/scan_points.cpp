#include "machines/mapper/scan_points.hpp"

#include <cmath>

#include "machines/guidance/types.hpp"
#include "msg/units.hpp"

namespace ugv::mapper {

using pose_history::Lookup;
using msg::Pose;

namespace {
constexpr double kStepRad = msg::kTwoPi / msg::kStepsPerRevolution;
// Time in 1/64 us: a step lasts 100 ms / 1024 = 6250/64 us, so every return's
// time (at a whole or half step) is a whole number of these.
constexpr int64_t kUnitsPerUs = 64;
constexpr int64_t kUnitsPerHalfStep = 3125;

// Cosines and sines in Q30 (1.0 is 2^30), positions in Q16 micrometres.
constexpr double kQ30 = 1073741824.0;
constexpr double kQ16Um = 65536.0 * 1e6;  // per metre
constexpr int64_t kHalfQ30 = int64_t{1} << 29;

int32_t to_q30(double v) { return static_cast<int32_t>(v * kQ30 + (v < 0.0 ? -0.5 : 0.5)); }
int64_t to_q16_um(double m) { return static_cast<int64_t>(m * kQ16Um + (m < 0.0 ? -0.5 : 0.5)); }

// (c, s) <- (c, s) rotated by the angle whose cosine and sine are (dc, ds), Q30.
inline void rotate(int32_t& c, int32_t& s, int32_t dc, int32_t ds) {
  const int64_t c2 = static_cast<int64_t>(c) * dc - static_cast<int64_t>(s) * ds;
  const int64_t s2 = static_cast<int64_t>(s) * dc + static_cast<int64_t>(c) * ds;
  c = static_cast<int32_t>((c2 + kHalfQ30) >> 30);
  s = static_cast<int32_t>((s2 + kHalfQ30) >> 30);
}

// a * q, q in Q30, rounded.
inline int32_t mul_q30(int32_t a, int32_t q) {
  return static_cast<int32_t>((static_cast<int64_t>(a) * q + kHalfQ30) >> 30);
}

}  // namespace

TransformStatus scan_coverage(const msg::Scan& scan, const pose_history::PoseHistory& history) {
  if (!msg::scan_header_valid(scan)) return TransformStatus::BadScan;
  // Whole microseconds around the exact (fractional) first and last times.
  const double first_off = msg::step_time_offset_us(msg::return_step(scan, 0));
  const double last_off = msg::step_time_offset_us(msg::return_step(scan, static_cast<uint16_t>(scan.count - 1u)));
  const uint32_t first = scan.start_us + static_cast<uint32_t>(first_off);
  const uint32_t last = scan.start_us + static_cast<uint32_t>(std::ceil(last_off));
  switch (history.covers(first, last)) {
    case Lookup::Ok:
    case Lookup::Gap: return TransformStatus::Ok;
    case Lookup::Empty: return TransformStatus::NoPose;
    case Lookup::TooOld: return TransformStatus::TooOld;
    case Lookup::InFuture: return TransformStatus::InFuture;
  }
  return TransformStatus::BadScan;
}

// The returns are evenly spaced in bearing (alpha_i = alpha_0 + i d_alpha) and
// in time, and the pose is linear in time between two history entries, so
// inside one pose interval both the heading theta_i and the world bearing
// phi_i = theta_i + alpha_i advance by a constant angle per return, and the
// position by a constant step. Their cosines and sines are rotated by that
// angle from one return to the next, in Q30 integers; where the next pose
// interval starts (about ten times a scan) the rotation is corrected by the
// difference between the exact heading there and the one it has reached (a
// small angle: a series, not the library), so the library's cos and sin are
// called once a scan. Each point is then two 32x32->64 multiplications. The
// rounding of the Q30 rotations (~1e-9 a return) moves a point at 4 m by
// under 3 um over a scan.
TransformStatus transform_scan(const msg::Scan& scan, const pose_history::PoseHistory& history,
                               const TransformConfig& config, ScanPoints& out) {
  out.count = 0;
  out.valid = 0;
  out.out_of_range = 0;
  out.pose_gaps = 0;
  for (uint32_t& w : out.valid_bits) w = 0;
  const TransformStatus coverage = scan_coverage(scan, history);
  if (coverage != TransformStatus::Ok) return coverage;
  out.count = scan.count;

  const double mx = config.mount_x_fwd_m;
  const double my = config.mount_y_right_m;
  const bool mounted_off_centre = mx != 0.0 || my != 0.0;
  const uint16_t middle = static_cast<uint16_t>(scan.count / 2u);
  msg::Pose mid{};
  if (history.at(msg::return_time_us(scan, middle), mid) != Lookup::Ok) {
    // The middle fell into a gap: take the first return's pose.
    history.at(scan.start_us + static_cast<uint32_t>(msg::step_time_offset_us(msg::return_step(scan, 0))), mid);
  }
  out.sensor_x_m = mid.x_m;
  out.sensor_y_m = mid.y_m;
  out.sensor_heading_rad = mid.heading_rad;
  if (mounted_off_centre) {
    const double c = std::cos(mid.heading_rad);
    const double s = std::sin(mid.heading_rad);
    out.sensor_x_m += c * mx - s * my;
    out.sensor_y_m += s * mx + c * my;
  }

  const uint16_t cluster = scan.cluster_count;
  const int32_t h0 = 2 * scan.first_step + cluster - 1;  // twice the step of return 0
  const double alpha0 = msg::step_bearing_rad(0.5 * h0);
  const double d_alpha = -kStepRad * cluster;
  const int64_t d_t = 2 * kUnitsPerHalfStep * cluster;  // between returns, 1/64 us
  const bool one_pose = config.timing == PoseTiming::ScanMiddle || history.size() < 2;
  int32_t cda = 0, sda = 0;  // the bearing's step, Q30
  {
    double c = 0.0, s = 0.0;
    guidance::cos_sin(d_alpha, c, s);
    cda = to_q30(c);
    sda = to_q30(s);
  }
  const int32_t mx_um = static_cast<int32_t>(std::lround(mx * 1e6));
  const int32_t my_um = static_cast<int32_t>(std::lround(my * 1e6));
  // The mount turned by the middle heading: the sensor's offset from the middle
  // pose, which the points' origin includes.
  const int32_t origin_mount_x_um = static_cast<int32_t>(std::lround((out.sensor_x_m - mid.x_m) * 1e6));
  const int32_t origin_mount_y_um = static_cast<int32_t>(std::lround((out.sensor_y_m - mid.y_m) * 1e6));

  // Pose interval [k, k + 1] of the history, and the time of the current return
  // after entry k.
  uint16_t k = one_pose ? 0 : history.locate(scan.start_us + static_cast<uint32_t>(msg::step_time_offset_us(0.5 * h0)));
  if (!one_pose && k + 1u >= history.size()) k = static_cast<uint16_t>(history.size() - 2u);
  auto span_of = [&](uint16_t j) {
    return static_cast<int64_t>(history.entry(static_cast<uint16_t>(j + 1u)).t_us - history.entry(j).t_us) *
           kUnitsPerUs;
  };
  int64_t tk = one_pose ? 0
                        : static_cast<int64_t>(static_cast<int32_t>(scan.start_us - history.entry(k).t_us)) *
                                  kUnitsPerUs +
                              static_cast<int64_t>(h0) * kUnitsPerHalfStep;
  int64_t span = one_pose ? 1 : span_of(k);

  bool seeded = false;
  bool started = false;
  int32_t cp = 0, sp = 0, ct = 0, st = 0;          // phi_i and theta_i, Q30
  int32_t cdp = 0, sdp = 0, cdt = 0, sdt = 0;      // their increments per return
  int64_t px = 0, py = 0, dpx = 0, dpy = 0;        // the pose point - sensor, Q16 um
  double theta_seed = 0.0, d_theta = 0.0;          // what (ct, st) stands for
  uint16_t i_seed = 0;

  const int64_t max_span = static_cast<int64_t>(history.max_interval_us()) * kUnitsPerUs;
  bool gap = !one_pose && span > max_span;
  for (uint16_t i = 0; i < scan.count; ++i, tk += d_t) {
    if (!one_pose) {
      // Step into the interval holding this return (the last one stays open
      // at its far end: the coverage check bounds how far, < 1 us).
      while (k + 2u < history.size() && tk >= span) {
        tk -= span;
        ++k;
        span = span_of(k);
        gap = span > max_span;
        seeded = false;
      }
    }
    const uint16_t r_mm = scan.range_mm[i];
    if (r_mm < msg::kMinValidRangeMm || r_mm > config.max_range_mm) {
      ++out.out_of_range;
    } else if (gap) {
      ++out.pose_gaps;
    } else {
      // An interval is seeded at its first return that is placed: in open
      // ground most of a scan is error codes, and their intervals cost nothing.
      if (!seeded) {
        // Where the rotation has brought the heading by this return.
        const double reached = theta_seed + (i - i_seed) * d_theta;
        double theta = mid.heading_rad;
        double u0 = 0.0;
        double ax = mid.x_m, ay = mid.y_m, dx = 0.0, dy = 0.0;
        d_theta = 0.0;
        if (!one_pose) {
          const pose_history::PoseRecord& a = history.entry(k);
          const pose_history::PoseRecord& b = history.entry(static_cast<uint16_t>(k + 1u));
          u0 = static_cast<double>(tk) / static_cast<double>(span);
          ax = a.x_m;
          ay = a.y_m;
          dx = static_cast<double>(b.x_m) - a.x_m;
          dy = static_cast<double>(b.y_m) - a.y_m;
          // Shortest arc between the two headings, as PoseHistory::at.
          const double turn = msg::wrap_pi(static_cast<double>(b.heading_rad) - a.heading_rad);
          theta = a.heading_rad + turn * u0;
          d_theta = turn * (static_cast<double>(d_t) / static_cast<double>(span));
        }
        double c = 0.0, s = 0.0;
        if (!started) {
          const double phi = theta + alpha0 + i * d_alpha;
          cp = to_q30(std::cos(phi));
          sp = to_q30(std::sin(phi));
          ct = to_q30(std::cos(theta));
          st = to_q30(std::sin(theta));
          started = true;
        } else {
          guidance::cos_sin(msg::wrap_pi(theta - reached), c, s);
          const int32_t cq = to_q30(c), sq = to_q30(s);
          rotate(cp, sp, cq, sq);
          rotate(ct, st, cq, sq);
        }
        theta_seed = theta;
        i_seed = i;
        guidance::cos_sin(d_theta, c, s);
        cdt = to_q30(c);
        sdt = to_q30(s);
        cdp = cda;
        sdp = sda;
        rotate(cdp, sdp, cdt, sdt);
        const double du = one_pose ? 0.0 : static_cast<double>(d_t) / static_cast<double>(span);
        px = to_q16_um(ax + u0 * dx - mid.x_m);
        py = to_q16_um(ay + u0 * dy - mid.y_m);
        dpx = to_q16_um(dx * du);
        dpy = to_q16_um(dy * du);
        seeded = true;
      }
      // The LRF relative to the origin: the pose point's offset from the middle
      // pose, plus the mount turned by theta_i, minus the mount turned by the
      // middle heading (which the origin holds).
      int32_t lx, ly;
      if (one_pose) {
        lx = 0;
        ly = 0;
      } else {
        lx = static_cast<int32_t>(px >> 16) - origin_mount_x_um;
        ly = static_cast<int32_t>(py >> 16) - origin_mount_y_um;
        if (mounted_off_centre) {
          lx += mul_q30(mx_um, ct) - mul_q30(my_um, st);
          ly += mul_q30(mx_um, st) + mul_q30(my_um, ct);
        }
      }
      const int32_t r_um = static_cast<int32_t>(r_mm) * 1000;
      out.x_um[i] = lx + mul_q30(r_um, cp);
      out.y_um[i] = ly + mul_q30(r_um, sp);
      out.valid_bits[i >> 5] |= 1u << (i & 31u);
      ++out.valid;
    }
    if (!started) continue;
    rotate(cp, sp, cdp, sdp);
    if (!one_pose) {
      px += dpx;
      py += dpy;
      if (mounted_off_centre) rotate(ct, st, cdt, sdt);
    }
  }
  return TransformStatus::Ok;
}

}  // namespace ugv::mapper
