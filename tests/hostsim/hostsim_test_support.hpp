#pragma once
// Scripted worlds and a small independent SCIP reply decoder for the hostsim
// sensor tests.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "hostsim/sensors/uart.hpp"
#include "hostsim/world/world.hpp"

namespace ugv::hostsim::test {

// Drives the world through four phases of 1.5 s in turn (the duties of each):
// sets the next phase's duties when one begins, at tick `ms`.
inline void drive_in_phases(world::World& w, int64_t ms, const world::PwmDuties (&phases)[4]) {
  if (ms % 1500 == 0) w.set_duties(phases[(ms / 1500) % 4]);
}

// A vehicle moving at constant speed and turn rate from a start pose (or any
// scripted state), among fixed obstacles.
class ScriptedWorld final : public world::WorldView {
 public:
  msg::Pose start;
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
  double motor_current_a = 0.0;
  world::Obstacles obstacles;
  std::function<world::VehicleState(int64_t)> script;  // overrides the above when set

  world::VehicleState state_at(int64_t t_ns) const override {
    if (script) return script(t_ns);
    const double t = static_cast<double>(t_ns) * 1e-9;
    world::VehicleState s;
    s.pose = start;
    s.pose.heading_rad = start.heading_rad + yaw_rate_radps * t;
    if (yaw_rate_radps == 0.0) {
      s.pose.x_m += speed_mps * t * std::cos(start.heading_rad);
      s.pose.y_m += speed_mps * t * std::sin(start.heading_rad);
    } else {
      const double r = speed_mps / yaw_rate_radps;
      s.pose.x_m += r * (std::sin(s.pose.heading_rad) - std::sin(start.heading_rad));
      s.pose.y_m -= r * (std::cos(s.pose.heading_rad) - std::cos(start.heading_rad));
    }
    s.speed_mps = speed_mps;
    s.yaw_rate_radps = yaw_rate_radps;
    s.motor_current_a = motor_current_a;
    return s;
  }
  std::optional<double> cast_m(const world::Vector2d& o, const world::Vector2d& dir,
                               double max_range_m) const override {
    return obstacles.cast_m(o, dir, max_range_m);
  }
};

// Polls a device every millisecond from t_from to t_to, recording each byte
// with the time it arrived.
struct Capture {
  std::string bytes;
  std::vector<int64_t> times_ns;
};
inline void run_device(sensors::SerialDevice& d, int64_t from_ns, int64_t to_ns, Capture& cap,
                       int64_t step_ns = 1'000'000) {
  std::vector<uint8_t> out;
  for (int64_t t = from_ns; t <= to_ns; t += step_ns) {
    out.clear();
    d.poll(t, out);
    cap.bytes.append(out.begin(), out.end());
    cap.times_ns.insert(cap.times_ns.end(), out.size(), t);
  }
}

// --- SCIP, decoded independently of hostsim/sensors/scip ---------------------
inline char scip_sum(std::string_view s) {
  unsigned total = 0;
  for (const char c : s) total += static_cast<unsigned char>(c);
  return static_cast<char>((total & 0x3F) + 0x30);
}

struct ScipReply {
  std::string echo;
  std::string status;          // two characters (one in SCIP 1.1 framing)
  bool status_sum_ok = false;
  std::vector<std::string> lines;  // after the status line, sums included
  bool lines_sum_ok = true;        // every line's last character is its sum
  size_t end_offset = 0;           // offset just past the empty line in the stream
};

// Splits a byte stream into replies, each ending with an empty line.
inline std::vector<ScipReply> parse_scip(const std::string& stream) {
  std::vector<ScipReply> out;
  size_t pos = 0;
  while (pos < stream.size()) {
    const size_t end = stream.find("\n\n", pos);
    if (end == std::string::npos) break;
    std::vector<std::string> lines;
    size_t p = pos;
    while (p <= end) {
      const size_t lf = stream.find('\n', p);
      lines.push_back(stream.substr(p, lf - p));
      p = lf + 1;
    }
    ScipReply r;
    r.echo = lines.size() > 0 ? lines[0] : "";
    if (lines.size() > 1) {
      const std::string& st = lines[1];
      if (st.size() == 3) {
        r.status = st.substr(0, 2);
        r.status_sum_ok = scip_sum(r.status) == st[2];
      } else {
        r.status = st;
      }
    }
    for (size_t i = 2; i < lines.size(); ++i) {
      const std::string& l = lines[i];
      r.lines.push_back(l);
      if (l.size() < 2 || scip_sum(std::string_view(l).substr(0, l.size() - 1)) != l.back()) {
        // VV/PP/II lines: "text;" + sum, the ';' not summed.
        const size_t semi = l.rfind(';');
        if (semi == std::string::npos || semi + 2 != l.size() || scip_sum(l.substr(0, semi)) != l.back()) {
          r.lines_sum_ok = false;
        }
      }
    }
    r.end_offset = end + 2;
    out.push_back(r);
    pos = end + 2;
  }
  return out;
}

inline std::vector<uint32_t> scip_decode_values(const std::vector<std::string>& lines, size_t first_line, int chars) {
  std::string joined;
  for (size_t i = first_line; i < lines.size(); ++i) joined += lines[i].substr(0, lines[i].size() - 1);
  std::vector<uint32_t> v;
  for (size_t i = 0; i + static_cast<size_t>(chars) <= joined.size(); i += static_cast<size_t>(chars)) {
    uint32_t x = 0;
    for (int k = 0; k < chars; ++k) x = (x << 6) | static_cast<uint32_t>(joined[i + static_cast<size_t>(k)] - 0x30);
    v.push_back(x);
  }
  return v;
}

}  // namespace ugv::hostsim::test
