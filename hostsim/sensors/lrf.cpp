#include "hostsim/sensors/lrf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hostsim/sensors/scip.hpp"
#include "msg/units.hpp"

namespace ugv::hostsim::sensors {

namespace {

constexpr int64_t kNever = std::numeric_limits<int64_t>::max();

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

int to_int(std::string_view s) {
  int v = 0;
  for (const char c : s) v = v * 10 + (c - '0');
  return v;
}

// The string characters of a command (C-42-03320B §7): ';' then up to 16 of
// letters, digits, space and . _ + @. Returns the error status, or "" if fine.
std::string check_tag(std::string_view tag) {
  if (tag.empty()) return "";
  if (tag.front() != ';') return "0C";
  if (tag.size() - 1 > 16) return "0G";
  for (const char c : tag.substr(1)) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == ' ' ||
                    c == '.' || c == '_' || c == '+' || c == '@';
    if (!ok) return "0H";
  }
  return "";
}

}  // namespace

Urg04lx::Urg04lx(const LrfParams& p, const world::WorldView& world, world::Rng noise, world::Rng fault)
    : p_(p),
      world_(world),
      world_fast_(dynamic_cast<const world::World*>(&world)),
      noise_(noise),
      fault_rng_(fault),
      uart_(p.baud),
      scip2_(p.boots_in_scip2),
      phase_ns_(std::llround(p.scan_phase_s * 1e9)),
      latency_ns_(std::llround(p.response_latency_s * 1e9)),
      fault_ns_(std::llround(p.fault.at_s * 1e9)) {
  cur_.fill(kCodeNotMeasurable);
  last_.fill(kCodeNotMeasurable);
  for (int s = 0; s <= kMaxStep + 1; ++s) {
    // 100 ms / 1024 = 97656.25 ns: exact in quarter nanoseconds, rounded to the ns.
    step_offset_ns_[static_cast<size_t>(s)] = (static_cast<int64_t>(s) * kRevolutionNs * 4 / kStepsPerRev + 2) / 4;
  }
  for (int s = 0; s <= kMaxStep; ++s) {
    alpha_[static_cast<size_t>(s)] = step_bearing_rad(s);
    cos_alpha_[static_cast<size_t>(s)] = std::cos(step_bearing_rad(s));
    sin_alpha_[static_cast<size_t>(s)] = std::sin(step_bearing_rad(s));
  }
}

double Urg04lx::step_bearing_rad(int step) {
  return -(step - kFrontStep) * 2.0 * msg::kPi / kStepsPerRev;
}

int64_t Urg04lx::rev_start_ns(int64_t rev) const {
  return phase_ns_ + rev * kRevolutionNs;
}

int64_t Urg04lx::step_time_ns(int64_t rev, int step) const {
  return rev_start_ns(rev) + step_offset_ns_[static_cast<size_t>(step)];
}

int64_t Urg04lx::stream_ready_ns() const {
  if (!stream_) return kNever;
  return step_time_ns(stream_->next_rev, stream_->end + 1);
}

void Urg04lx::receive(std::string_view bytes, int64_t t_ns) {
  if (stalled_) return;
  for (const char c : bytes) {
    if (c == '\n' || c == '\r') {
      if (!rx_line_.empty()) pending_.push_back({std::move(rx_line_), t_ns});
      rx_line_.clear();
    } else if (rx_line_.size() < 128) {
      rx_line_ += c;
    }
  }
}

void Urg04lx::poll(int64_t t_ns, std::vector<uint8_t>& out) {
  advance_to(t_ns);
  uart_.deliver(t_ns, out);
}

void Urg04lx::poll(int64_t t_ns, std::vector<uint8_t>& out, std::vector<uint32_t>& bauds) {
  advance_to(t_ns);
  uart_.deliver(t_ns, out, &bauds);
}

uint64_t Urg04lx::poll_at(int64_t t_ns, uint32_t receiver_baud, std::vector<uint8_t>& out) {
  advance_to(t_ns);
  return uart_.deliver_at(t_ns, receiver_baud, out);
}

void Urg04lx::advance_to(int64_t t_ns) {
  const int64_t latency_ns = latency_ns_;
  const int64_t fault_ns = fault_ns_;
  while (!stalled_) {
    const int64_t rev_end = rev_start_ns(cur_rev_ + 1);
    const int64_t ready = stream_ready_ns();
    const int64_t cmd = pending_.empty() ? kNever : pending_.front().t_ns + latency_ns;
    const int64_t stall = p_.fault.mode == LrfFault::Mode::Stall ? fault_ns : kNever;
    const int64_t next = std::min({rev_end, ready, cmd, stall});
    if (next > t_ns) break;
    measure_until(next);
    if (next == stall) {
      stalled_ = true;
      uart_.cut(stall);
      stream_.reset();
      pending_.clear();
    } else if (next == ready) {
      send_scan(next);
    } else if (next == rev_end) {
      end_revolution();
    } else {
      const Pending cmd_line = std::move(pending_.front());
      pending_.pop_front();
      execute(cmd_line.line, next);
    }
  }
  if (!stalled_) measure_until(t_ns);
}

void Urg04lx::follow_motion(int64_t t_ns) {
  motion_ = world_fast_->motion_at(t_ns);
  if (!cones_hold(motion_)) aim_cones(motion_.from);
  // The tick's headings are its first one turned by at most |dheading|.
  const double first = motion_.from.heading_rad;
  const double turn = std::abs(motion_.dheading_rad);
  anchor_holds_for_tick_ = std::abs(msg::wrap_pi(first - anchor_heading_rad_)) + turn < kAnchorSpanRad - 1e-9;
  for (Cone& c : cones_) {
    c.tick_offset_rad = msg::wrap_pi(first - c.bearing_rad);
    c.tick_half_width_rad = c.half_width_rad + turn + 1e-9;
  }
}

inline bool Urg04lx::misses_all_tick(int step) const {
  if (!anchor_holds_for_tick_ || casts_all_) return false;
  const double alpha = alpha_[static_cast<size_t>(step)];
  for (const Cone& c : cones_) {
    if (!(std::abs(msg::wrap_pi(c.tick_offset_rad + alpha)) > c.tick_half_width_rad)) return false;
  }
  return true;
}

inline double Urg04lx::follow_anchor(double heading_rad) {
  // Headings are in [0, 2π): the difference to the anchor, the short way round.
  const double d = msg::wrap_pi(heading_rad - anchor_heading_rad_);
  if (d != 0.0 && !(std::abs(d) < kAnchorSpanRad)) {
    move_anchor(heading_rad);
    return 0.0;
  }
  return d;
}

void Urg04lx::move_anchor(double heading_rad) {
  anchor_heading_rad_ = heading_rad;
  anchor_cos_ = std::cos(heading_rad);
  anchor_sin_ = std::sin(heading_rad);
}

inline void Urg04lx::rotate_anchor(double d, double& c, double& s) const {
  if (d == 0.0) {
    c = anchor_cos_;
    s = anchor_sin_;
    return;
  }
  // sin d and 1 − cos d by their series (|d| < 0.01: the next terms are below
  // 1e-22), then the rotation as a small correction of the anchor's pair.
  const double d2 = d * d;
  const double sin_d = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
  const double one_minus_cos_d =
      d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
  c = anchor_cos_ - (anchor_cos_ * one_minus_cos_d + anchor_sin_ * sin_d);
  s = anchor_sin_ - (anchor_sin_ * one_minus_cos_d - anchor_cos_ * sin_d);
}

inline bool Urg04lx::misses_every_cylinder(int step, double heading_rad) const {
  if (casts_all_) return false;
  const double bearing = heading_rad + alpha_[static_cast<size_t>(step)];
  for (const Cone& c : cones_) {
    if (!(std::abs(msg::wrap_pi(bearing - c.bearing_rad)) > c.half_width_rad)) return false;
  }
  return true;
}

// Inlined into measure_until: it runs for every step, mostly to the first return.
[[gnu::always_inline]] inline uint32_t Urg04lx::measure(int step, int64_t t_ns) {
  if (step < kFirstStep || step > kLastStep || t_ns < 0) return kCodeNotMeasurable;
  if (world_fast_ == nullptr) return measure_in_view(step, t_ns);
  if (!motion_.covers(t_ns)) follow_motion(t_ns);
  if (reach_ == Reach::None) return kCodeNoReturn;
  if (reach_ == Reach::Some && misses_all_tick(step)) return kCodeNoReturn;
  if (reach_ == Reach::Unsure) {
    const msg::Pose pose = motion_.pose_at(t_ns);
    if (all_out_of_reach(pose.x_m, pose.y_m)) return kCodeNoReturn;
  }
  const double heading = motion_.heading_at(t_ns);
  const double d = follow_anchor(heading);
  if (misses_every_cylinder(step, heading)) return kCodeNoReturn;
  return cast_in_motion(step, t_ns, d);
}

uint32_t Urg04lx::measure_in_view(int step, int64_t t_ns) {
  const msg::Pose pose = world_.state_at(t_ns).pose;
  double ch, sh;
  heading_trig(pose.heading_rad, ch, sh);
  return range_along(step, pose, ch, sh);
}

uint32_t Urg04lx::cast_in_motion(int step, int64_t t_ns, double d) {
  double ch, sh;
  rotate_anchor(d, ch, sh);
  return range_along(step, motion_.pose_at(t_ns), ch, sh);
}

void Urg04lx::measure_until(int64_t t_ns) {
  while (next_step_ <= kMaxStep) {
    const int64_t ts = step_time_ns(cur_rev_, next_step_);
    if (ts > t_ns) break;
    if (!laser_on_) cur_laser_all_on_ = false;
    cur_[static_cast<size_t>(next_step_)] = laser_on_ ? measure(next_step_, ts) : kCodeNotMeasurable;
    ++next_step_;
  }
}

uint32_t Urg04lx::range_along(int step, const msg::Pose& pose, double ch, double sh) {
  // The world bearing θ + α as a rotation of the step's fixed (cos α, sin α).
  const auto i = static_cast<size_t>(step);
  const world::Vector2d dir{ch * cos_alpha_[i] - sh * sin_alpha_[i], sh * cos_alpha_[i] + ch * sin_alpha_[i]};
  const world::Vector2d origin{pose.x_m + p_.mount_forward_m * ch, pose.y_m + p_.mount_forward_m * sh};
  const std::optional<double> hit =
      world_fast_ != nullptr ? world_fast_->cast_m(origin, dir, p_.max_range_m) : world_.cast_m(origin, dir, p_.max_range_m);
  if (!hit) return kCodeNoReturn;
  const double r = *hit;
  if (r < p_.min_range_m) return kCodeNotMeasurable;
  if (r > p_.reliable_range_m) {
    const double p_drop = (r - p_.reliable_range_m) / (p_.max_range_m - p_.reliable_range_m);
    if (noise_.chance(p_drop)) return kCodeNoReturn;
  }
  const long mm = std::lround((r + noise_.normal(0.0, p_.range_sigma_m)) * 1000.0);
  if (mm < std::lround(p_.min_range_m * 1000.0) || mm < 20) return kCodeNotMeasurable;
  return static_cast<uint32_t>(mm);
}

bool Urg04lx::all_out_of_reach(double x_m, double y_m) const {
  const world::Obstacles& o = world_fast_->obstacles();
  if (!o.walls.empty()) return false;
  for (const world::Circle& c : o.cylinders) {
    // The mount is within |mount_forward_m| of the pose, and a ray meets a
    // circle no nearer than its centre's distance less its radius.
    const double reach = p_.max_range_m + c.radius_m + std::abs(p_.mount_forward_m) + 1e-6;
    const double dx = c.centre_m.x() - x_m, dy = c.centre_m.y() - y_m;
    if (dx * dx + dy * dy <= reach * reach) return false;
  }
  return true;
}

bool Urg04lx::cones_hold(const world::TickMotion& m) const {
  // The tick's poses lie on the segment between its ends, so within the slack
  // if both ends are.
  const auto near = [&](double x, double y) {
    const double dx = x - cone_x_m_, dy = y - cone_y_m_;
    return dx * dx + dy * dy <= kConeSlackM * kConeSlackM;
  };
  return cones_valid_ && near(m.from.x_m, m.from.y_m) && near(m.from.x_m + m.dx_m, m.from.y_m + m.dy_m);
}

void Urg04lx::aim_cones(const msg::Pose& at) {
  cones_valid_ = true;
  cone_x_m_ = at.x_m;
  cone_y_m_ = at.y_m;
  const world::Obstacles& o = world_fast_->obstacles();
  casts_all_ = !o.walls.empty();
  cones_.clear();
  // A pose within the slack of here, the mount within |mount_forward_m| of the
  // pose: a ray from there that meets a circle passes from here within its
  // radius plus both. Small margins keep rounding on the safe side.
  const double wander = kConeSlackM + std::abs(p_.mount_forward_m);
  bool some_in = casts_all_, all_out = !casts_all_;
  for (const world::Circle& c : o.cylinders) {
    const double dx = c.centre_m.x() - at.x_m, dy = c.centre_m.y() - at.y_m;
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double reach = p_.max_range_m + c.radius_m + std::abs(p_.mount_forward_m) + 1e-6;
    if (dist + kConeSlackM < reach - 1e-9) some_in = true;
    if (!(dist - kConeSlackM > reach + 1e-9)) all_out = false;
    const double radius = c.radius_m + wander + 1e-6;
    if (dist - radius > p_.max_range_m + 1e-6) {
      cones_.push_back({0.0, -1.0});
    } else if (dist <= radius) {
      cones_.push_back({0.0, 4.0});
    } else {
      cones_.push_back({std::atan2(dy, dx), std::asin(radius / dist) + 1e-6});
    }
  }
  reach_ = some_in ? Reach::Some : all_out ? Reach::None : Reach::Unsure;
}

void Urg04lx::heading_trig(double heading_rad, double& c, double& s) {
  rotate_anchor(follow_anchor(heading_rad), c, s);
}

void Urg04lx::end_revolution() {
  measure_until(rev_start_ns(cur_rev_ + 1) - 1);
  last_ = cur_;
  last_rev_ = cur_rev_;
  last_laser_all_on_ = cur_laser_all_on_;
  ++cur_rev_;
  next_step_ = 0;
  cur_laser_all_on_ = true;
  cur_.fill(kCodeNotMeasurable);
  const int64_t t = rev_start_ns(cur_rev_);
  while (!pending_gd_.empty() && last_laser_all_on_) {
    const std::string line = std::move(pending_gd_.front());
    pending_gd_.pop_front();
    const bool three = line[1] == 'D';
    const int start = to_int(std::string_view(line).substr(2, 4));
    const int end = to_int(std::string_view(line).substr(6, 4));
    const int cluster = std::max(1, to_int(std::string_view(line).substr(10, 2)));
    reply_.clear();
    reply_ += scip::reply_head(line, "00");
    reply_ += timestamp_line(rev_start_ns(*last_rev_));
    append_range_block(reply_, last_, start, end, cluster, three);
    reply_ += '\n';
    send(reply_, t);
  }
}

void Urg04lx::send_scan(int64_t t_ns) {
  Stream& st = *stream_;
  if (!uart_.idle(t_ns)) {
    ++scans_skipped_;
    st.next_rev += 1;
    return;
  }
  ++st.sent;
  ++scans_sent_;
  const int remaining = st.total == 0 ? 0 : st.total - st.sent;
  char nn[4];
  std::snprintf(nn, sizeof nn, "%02d", remaining);
  const std::string echo = st.echo_head + nn + st.tag;
  // The current revolution holds the requested steps: they were measured by now.
  reply_.clear();
  reply_ += scip::reply_head(echo, "99");
  reply_ += timestamp_line(rev_start_ns(st.next_rev));
  append_range_block(reply_, cur_, st.start, st.end, st.cluster, st.three_chars);
  reply_ += '\n';
  send(reply_, t_ns);
  if (st.total != 0 && st.sent >= st.total) {
    stream_.reset();
    laser_on_ = false;  // the sensor switches its laser off after the last scan
    return;
  }
  st.next_rev += st.interval + 1;
}

namespace {

// The lines of scip::append_data_block written from p on: the values of steps
// start, start + cluster, .. end in kChars characters of 6 bits each, 64
// characters to a line, then its sum and LF. Returns the end.
template <int kChars, class Value>
char* write_data_lines(char* p, int start, int end, int cluster, const Value& value_at) {
  unsigned total = 0;  // of the line so far
  size_t chars = 0;
  const auto end_line = [&] {
    *p++ = static_cast<char>((total & 0x3F) + 0x30);
    *p++ = '\n';
    total = 0;
    chars = 0;
  };
  for (int s = start; s <= end; s += cluster) {
    const uint32_t v = value_at(s);
    char group[kChars];
    for (int i = 0; i < kChars; ++i) group[i] = static_cast<char>(((v >> (6 * (kChars - 1 - i))) & 0x3F) + 0x30);
    if (chars + kChars < scip::kBlockChars) {  // the group ends inside the line
      for (int i = 0; i < kChars; ++i) {
        p[i] = group[i];
        total += static_cast<uint8_t>(group[i]);
      }
      p += kChars;
      chars += kChars;
      continue;
    }
    for (int i = 0; i < kChars; ++i) {
      *p++ = group[i];
      total += static_cast<uint8_t>(group[i]);
      if (++chars == scip::kBlockChars) end_line();
    }
  }
  if (chars > 0) end_line();
  return p;
}

}  // namespace

void Urg04lx::append_range_block(std::string& out, const std::array<uint32_t, kMaxStep + 1>& values, int start,
                                 int end, int cluster, bool three_chars) {
  const int chars = three_chars ? 3 : 2;
  const uint32_t cap = three_chars ? (1u << 18) - 1 : (1u << 12) - 1;
  // A cluster reports its smallest range, errors excluded; all errors: the first code.
  const auto reported = [&](int s) {
    uint32_t best = values[static_cast<size_t>(s)];
    if (cluster > 1) {
      bool have_range = false;
      for (int i = s; i < std::min(s + cluster, end + 1); ++i) {
        const uint32_t v = values[static_cast<size_t>(i)];
        if (v >= 20 && (!have_range || v < best)) {
          best = v;
          have_range = true;
        }
      }
      if (!have_range) best = values[static_cast<size_t>(s)];
    }
    return std::min(best, cap);
  };
  const auto data_chars = static_cast<size_t>(((end - start) / cluster + 1) * chars);
  const size_t lines = (data_chars + scip::kBlockChars - 1) / scip::kBlockChars;
  const size_t at = out.size();
  out.resize(at + data_chars + 2 * lines);
  char* const first = out.data() + at;
  char* const last = three_chars ? write_data_lines<3>(first, start, end, cluster, reported)
                                 : write_data_lines<2>(first, start, end, cluster, reported);
  out.resize(at + static_cast<size_t>(last - first));
}

std::string Urg04lx::timestamp_line(int64_t t_ns) const {
  const int64_t ms = (t_ns - timer_zero_ns_) / 1'000'000;
  return scip::line(scip::encode(static_cast<uint32_t>(ms & 0xFFFFFF), 4));
}

std::string Urg04lx::info_line(const std::string& text) {
  // VV/PP/II: "KEY:value;" then the sum of "KEY:value" (the ';' is not summed).
  return text + ';' + scip::sum(text) + '\n';
}

void Urg04lx::send(std::string_view text, int64_t t_ns) {
  if (p_.fault.mode == LrfFault::Mode::Garble && t_ns >= fault_ns_) {
    garbled_.assign(text);
    for (char& c : garbled_) {
      if (fault_rng_.chance(p_.fault.garble_probability)) {
        c = static_cast<char>(static_cast<uint8_t>(c) ^ (1u << (fault_rng_.next_u64() % 8)));
        ++bytes_garbled_;
      }
    }
    uart_.send(garbled_, t_ns);
    return;
  }
  uart_.send(text, t_ns);
}

void Urg04lx::execute(const std::string& line, int64_t t_ns) {
  if (!scip2_) {
    if (line == "SCIP2.0") {
      scip2_ = true;
      send("SCIP2.0\n0\n\n", t_ns);  // SCIP 1.1 framing: status without a sum
    }
    return;
  }
  const auto reply = [&](std::string_view status) { send(scip::reply_head(line, status) + "\n", t_ns); };
  if (line.size() < 2) return reply("0E");
  const std::string_view cmd = std::string_view(line).substr(0, 2);
  const std::string_view rest = std::string_view(line).substr(2);

  // Commands without parameters: the rest is only the string characters.
  const auto simple = [&](std::string_view r) {
    const std::string err = check_tag(r);
    if (!err.empty()) reply(err);
    return err.empty();
  };

  if (cmd == "VV") {
    if (!simple(rest)) return;
    send(scip::reply_head(line, "00") + info_line("VEND:Hokuyo Automatic Co.,Ltd.") +
             info_line("PROD:SOKUIKI Sensor URG-04LX") + info_line("FIRM:3.3.00(simulated)") +
             info_line("PROT:SCIP 2.0") + info_line("SERI:H0000000") + "\n",
         t_ns);
  } else if (cmd == "PP") {
    if (!simple(rest)) return;
    send(scip::reply_head(line, "00") + info_line("MODL:URG-04LX(Hokuyo Automatic Co.,Ltd.)") +
             info_line("DMIN:20") + info_line("DMAX:5600") + info_line("ARES:1024") + info_line("AMIN:44") +
             info_line("AMAX:725") + info_line("AFRT:384") + info_line("SCAN:600") + "\n",
         t_ns);
  } else if (cmd == "II") {
    if (!simple(rest)) return;
    char time_hex[16];
    std::snprintf(time_hex, sizeof time_hex, "%06llX",
                  static_cast<unsigned long long>(((t_ns - timer_zero_ns_) / 1'000'000) & 0xFFFFFF));
    send(scip::reply_head(line, "00") + info_line("MODL:URG-04LX(Hokuyo Automatic Co.,Ltd.)") +
             info_line(std::string("LASR:") + (laser_on_ ? "ON" : "OFF")) + info_line("SCSP:Initial(600[rpm])") +
             info_line(std::string("MESM:") + (stream_ ? "Measuring by Normal Mode" : "IDLE")) +
             info_line("SBPS:" + std::to_string(uart_.baud()) + "[bps]") + info_line(std::string("TIME:") + time_hex) +
             info_line("STAT:Sensor works well.") + "\n",
         t_ns);
  } else if (cmd == "BM") {
    if (!simple(rest)) return;
    reply(laser_on_ ? "02" : "00");
    laser_on_ = true;
  } else if (cmd == "QT") {
    if (!simple(rest)) return;
    stream_.reset();
    pending_gd_.clear();
    laser_on_ = false;
    reply("00");
  } else if (cmd == "RS") {
    if (!simple(rest)) return;
    stream_.reset();
    pending_gd_.clear();
    laser_on_ = false;
    time_adjust_ = false;
    timer_zero_ns_ = t_ns;
    reply("00");
    uart_.set_baud(p_.baud);
  } else if (cmd == "SS") {
    const std::string_view rate = rest.substr(0, std::min<size_t>(6, rest.size()));
    if (rate.size() < 6) return reply("0C");
    if (!simple(rest.substr(6))) return;
    if (!all_digits(rate)) return reply("01");
    const int bps = to_int(rate);
    // The rates of C-42-03320B §8.7; 38400 is there for other models, the
    // URG-04LX's RS-232 does not have it ("04": not compatible with the model).
    static constexpr int kRates[] = {19200, 38400, 57600, 115200, 250000, 500000, 750000};
    if (std::find(std::begin(kRates), std::end(kRates), bps) == std::end(kRates)) return reply("02");
    if (bps == 38400) return reply("04");
    if (static_cast<uint32_t>(bps) == uart_.baud()) return reply("03");
    reply("00");
    uart_.set_baud(static_cast<uint32_t>(bps));  // after the reply, at the old rate
  } else if (cmd == "TM") {
    if (rest.empty()) return reply("0C");
    if (!simple(rest.substr(1))) return;
    switch (rest[0]) {
      case '0':
        reply(time_adjust_ ? "02" : "00");
        time_adjust_ = true;
        break;
      case '1':
        if (!time_adjust_) return reply("01");
        send(scip::reply_head(line, "00") + timestamp_line(t_ns) + "\n", t_ns);
        break;
      case '2':
        reply(time_adjust_ ? "00" : "03");
        time_adjust_ = false;
        break;
      default:
        reply("01");
    }
  } else if (cmd == "MD" || cmd == "MS" || cmd == "GD" || cmd == "GS") {
    const bool continuous = cmd[0] == 'M';
    const size_t need = continuous ? 13 : 10;
    if (rest.size() < need) return reply("0C");
    if (!simple(rest.substr(need))) return;
    const std::string_view s_start = rest.substr(0, 4), s_end = rest.substr(4, 4), s_cluster = rest.substr(8, 2);
    if (!all_digits(s_start)) return reply("01");
    if (!all_digits(s_end)) return reply("02");
    if (!all_digits(s_cluster)) return reply("03");
    const int start = to_int(s_start), end = to_int(s_end);
    if (end > kMaxStep) return reply("04");
    if (start > end) return reply("05");
    const int cluster = std::max(1, to_int(s_cluster));
    if (!continuous) {
      if (!laser_on_) return reply("10");
      // The latest revolution measured entirely with the laser on; if there is
      // none yet, the reply waits for the one in progress.
      if (last_rev_ && last_laser_all_on_) {
        reply_.clear();
    reply_ += scip::reply_head(line, "00");
    reply_ += timestamp_line(rev_start_ns(*last_rev_));
        append_range_block(reply_, last_, start, end, cluster, cmd[1] == 'D');
        reply_ += '\n';
        send(reply_, t_ns);
      } else {
        pending_gd_.push_back(line);
      }
      return;
    }
    const std::string_view s_interval = rest.substr(10, 1), s_scans = rest.substr(11, 2);
    if (!all_digits(s_interval)) return reply("06");
    if (!all_digits(s_scans)) return reply("07");
    reply("00");
    laser_on_ = true;
    Stream st{cmd[1] == 'D', start, end, cluster, to_int(s_interval), to_int(s_scans), 0,
              std::string(line.substr(0, 2 + 11)), std::string(rest.substr(need)), 0};
    // The first scan is measured after the command: its first step follows the reply.
    int64_t rev = cur_rev_;
    while (step_time_ns(rev, start) < t_ns) ++rev;
    st.next_rev = rev;
    stream_ = st;
  } else {
    reply("0E");
  }
}

}  // namespace ugv::hostsim::sensors
