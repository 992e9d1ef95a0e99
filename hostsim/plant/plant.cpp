#include "hostsim/plant/plant.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <vector>

#include "boards/host/host_board.hpp"
#include "boards/host/socketcan.hpp"
#include "hostsim/scenario/scenario_world.hpp"
#include "hostsim/sensors/uart.hpp"
#include "machines/can/bit_length.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/codec.hpp"
#include "msg/units.hpp"

namespace ugv::hostsim::plant {
namespace {

constexpr int64_t kTickNs = 1'000'000;
constexpr double kDegToRad = msg::kPi / 180.0;
constexpr double kBitrate = 500000.0;
constexpr int64_t kLoadWindowNs = 100'000'000;

// One sensor's bytes on their way into a pty: those sent at the rate of the
// node's end pass, the others are framing errors; what the pty cannot take now
// waits for the next tick.
class Line {
 public:
  explicit Line(Pty& pty) : pty_(pty) {}
  void send(const std::vector<uint8_t>& bytes, const std::vector<uint32_t>* bauds, uint32_t device_baud) {
    if (!bytes.empty()) {
      const uint32_t line_baud = pty_.line_baud();
      for (size_t i = 0; i < bytes.size(); ++i) {
        const uint32_t sent_at = bauds != nullptr ? (*bauds)[i] : device_baud;
        if (sent_at != line_baud) {
          ++framing_errors_;
        } else {
          pending_.push_back(bytes[i]);
        }
      }
    }
    if (pending_.empty()) return;
    const size_t n = pty_.write_some(pending_.data(), pending_.size());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
    bytes_written_ += n;
    backlog_max_ = std::max<uint64_t>(backlog_max_, pending_.size());
  }
  uint64_t framing_errors() const { return framing_errors_; }
  uint64_t bytes_written() const { return bytes_written_; }
  uint64_t backlog_max() const { return backlog_max_; }

 private:
  Pty& pty_;
  std::vector<uint8_t> pending_;
  uint64_t framing_errors_ = 0;
  uint64_t bytes_written_ = 0;
  uint64_t backlog_max_ = 0;
};

struct TrackReport {
  double x_m = 0, y_m = 0, r_m = 0;
  int hits = 0;
};

// What the master tells about itself in its telemetry.
struct MasterView {
  bool pose_known = false;
  double x_m = 0, y_m = 0, heading_rad = 0;
  double vt_x_m = 0, vt_y_m = 0;
  double cmd_heading_rad = 0, cmd_speed_mps = 0;
  int waypoint_index = 0;
  bool target_known = false;
  bool stop = false;
  int guidance_mode = 3;
  std::map<int, TrackReport> tracks;
};

const char* mode_name(int mode) {
  static const char* names[] = {"pursue", "contour", "escape", "stopped"};
  return mode >= 0 && mode < 4 ? names[mode] : "unknown";
}

int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sleep_ms(int ms) {
  timespec ts{0, ms * 1000000L};
  nanosleep(&ts, nullptr);
}

}  // namespace

// Fields of SimResult a plant cannot know stay at their defaults: slot
// statistics (each node prints its own table when it stops), tick logs, laser
// hits and restricted contours (inside the master), the map's error seen from
// the vehicle (relative_error_*: needs the master's pose at every sample).
// Pose errors and obstacle errors come from the master's telemetry: its pose
// once a second against the truth at that instant, its tracks as last reported.
// The master's belief: a waypoint is reached when the master reports it (the
// index it runs to moves on, or the stop flag after the last); its time is the
// instant of the true vehicle's closest approach before that report. Success is
// the truth's (sim::WaypointJudge, on every 1 ms step of the world).
sim::SimResult run_plant(const scenario::Scenario& scenario_in, const PlantOptions& o) {
  scenario::Scenario s = scenario_in;
  if (o.time_limit_s) s.time_limit_s = *o.time_limit_s;
  if (!(o.time_scale > 0) || !std::isfinite(o.time_scale)) throw std::runtime_error("time scale must be > 0");
  auto say = [&o](const std::string& line) {
    if (o.say) o.say(line);
  };

  boards::host::SocketCan can(o.can_interface);  // unfiltered: the plant watches the whole bus
  Pty gps_pty("GPS", o.gps_link);
  Pty lrf_pty("LRF", o.lrf_link);
  Pty compass_pty("compass", o.compass_link);
  say("GPS on " + gps_pty.device() + (gps_pty.link_path().empty() ? "" : " (" + gps_pty.slave_path() + ")") +
      ", " + std::to_string(s.gps.baud) + " baud");
  say("LRF on " + lrf_pty.device() + (lrf_pty.link_path().empty() ? "" : " (" + lrf_pty.slave_path() + ")") +
      ", " + std::to_string(s.lrf.baud) + " baud at power-on");
  say("compass on " + compass_pty.device() +
      (compass_pty.link_path().empty() ? "" : " (" + compass_pty.slave_path() + ")") + ", " +
      std::to_string(s.compass.baud) + " baud");

  sim::SimResult result;
  result.scenario = s.name;
  result.seed = s.seed;
  result.waypoint_count = static_cast<int>(s.mission.waypoints.size());

  auto stopping = [&o] { return o.stop != nullptr && o.stop->load(); };
  can::CanFrame f;
  int64_t stamp_ns = 0;
  if (o.wait_for_nodes) {
    bool heard[3] = {false, false, false};
    const char* names[3] = {"master", "compass", "gps_lrf"};
    auto missing = [&] {
      std::string m;
      for (int i = 0; i < 3; ++i) {
        if (!heard[i]) m += std::string(m.empty() ? "" : ", ") + names[i];
      }
      return m;
    };
    say("waiting for the heartbeats of " + missing() + " on " + o.can_interface);
    auto last_say = std::chrono::steady_clock::now();
    while (!(heard[0] && heard[1] && heard[2])) {
      if (stopping()) {
        result.outcome = "stopped before the nodes were heard";
        return result;
      }
      while (can.receive(f, stamp_ns)) {
        if (f.id >= can::id::master_heartbeat && f.id <= can::id::gps_lrf_heartbeat) {
          heard[f.id - can::id::master_heartbeat] = true;
        }
      }
      if (std::chrono::steady_clock::now() - last_say > std::chrono::seconds(5)) {
        last_say = std::chrono::steady_clock::now();
        say("still waiting for " + missing());
      }
      sleep_ms(1);
    }
    say("heard master, compass and gps_lrf: the world starts");
  }

  scenario::ScenarioWorld w(s);
  Line gps_line(gps_pty), lrf_line(lrf_pty), compass_line(compass_pty);
  sensors::UartTx lrf_command_line(s.lrf.baud);
  MasterView master;
  world::PwmDuties duties{};
  int64_t last_pwm_ns = -1;
  uint8_t pwm_seq = 0;
  bool have_pwm_seq = false;
  uint64_t pwm_frames = 0, pwm_lost = 0, pwm_watchdog_stops = 0, command_framing_errors = 0;
  bool pwm_timed_out = true;
  uint8_t encoder_seq = 0;
  uint64_t encoder_frames = 0, encoder_backpressure = 0;
  bool encoder_pending = false;
  can::CanFrame encoder_frame{};
  std::vector<uint64_t> window_bits;
  uint64_t total_bits = 0;
  double pose_err_sum = 0, heading_err_sum = 0;
  int pose_err_n = 0;
  const size_t n_wp = s.mission.waypoints.size();
  std::vector<double> wp_closest_m(n_wp, 1e9), wp_closest_t_s(n_wp, 0.0);
  result.proximity_m = s.mission.proximity_m;
  sim::WaypointJudge judge(s.mission.waypoints, s.mission.proximity_m);
  size_t next_wp = 0;
  double prev_x = s.start.x_m, prev_y = s.start.y_m;

  const double scale = o.time_scale;
  boards::host::Pacer pacer(static_cast<double>(kTickNs) / scale);
  // Frames queued before the world began belong to no world time.
  while (can.receive(f, stamp_ns)) {
  }
  pacer.start();
  const int64_t epoch_ns = pacer.start_realtime_ns();
  if (o.on_start) o.on_start(epoch_ns);
  const auto wall_start = std::chrono::steady_clock::now();
  const uint64_t limit_ticks = static_cast<uint64_t>(std::llround(s.time_limit_s * 1000.0));
  const uint64_t sample_every =
      std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(o.sample_period_s * 1000.0)));
  const int64_t pwm_timeout_ns = static_cast<int64_t>(o.pwm_timeout_s * 1e9);
  std::vector<uint8_t> bytes;
  std::vector<uint32_t> bauds;
  std::string outcome;
  uint64_t k = 0;

  auto reach_waypoints_up_to = [&](size_t index) {
    for (; next_wp < index && next_wp < n_wp; ++next_wp) {
      // One the reports skipped was never the current one: its time is the report's.
      if (wp_closest_m[next_wp] > 1e8) {
        const msg::Pose& p = w.world.tank().pose();
        wp_closest_m[next_wp] = std::hypot(p.x_m - s.mission.waypoints[next_wp].x_m, p.y_m - s.mission.waypoints[next_wp].y_m);
        wp_closest_t_s[next_wp] = static_cast<double>(w.world.ticks()) * 1e-3;
      }
      const auto& wp = s.mission.waypoints[next_wp];
      result.waypoints_reached.push_back({static_cast<int>(next_wp), wp.x_m, wp.y_m, wp_closest_t_s[next_wp]});
      result.counters.emplace_back("plant.waypoint_" + std::to_string(next_wp + 1) + "_closest_mm",
                                   static_cast<uint64_t>(std::llround(wp_closest_m[next_wp] * 1000.0)));
    }
  };

  auto on_frame = [&](const can::CanFrame& fr, int64_t world_ns) {
    const uint64_t bits = can::bus_bits(fr);
    const size_t window = static_cast<size_t>(world_ns / kLoadWindowNs);
    if (window_bits.size() <= window) window_bits.resize(window + 1, 0);
    window_bits[window] += bits;
    total_bits += bits;
    result.can_log.push_back({world_ns, fr});
    switch (fr.id) {
      case can::id::plant_pwm: {
        can::PlantPwm pwm;
        if (!can::decode(fr, pwm).frame_ok()) break;
        const auto seq = static_cast<uint8_t>(pwm.seq);
        if (have_pwm_seq) pwm_lost += static_cast<uint8_t>(seq - pwm_seq - 1);
        pwm_seq = seq;
        have_pwm_seq = true;
        duties.right_forward = pwm.right_forward;
        duties.right_back = pwm.right_back;
        duties.left_forward = pwm.left_forward;
        duties.left_back = pwm.left_back;
        last_pwm_ns = world_ns;
        ++pwm_frames;
        break;
      }
      case can::id::telemetry_pose: {
        can::TelemetryPose pose;
        can::decode(fr, pose);
        master.x_m = pose.x_m;
        master.y_m = pose.y_m;
        master.heading_rad = pose.heading_deg * kDegToRad;
        master.pose_known = true;
        const msg::Pose& p = w.world.tank().pose();
        pose_err_sum += std::hypot(master.x_m - p.x_m, master.y_m - p.y_m);
        heading_err_sum += std::abs(std::remainder(master.heading_rad - p.heading_rad, 2 * msg::kPi)) / kDegToRad;
        result.pose_error_max_m = std::max(result.pose_error_max_m, std::hypot(master.x_m - p.x_m, master.y_m - p.y_m));
        result.heading_error_max_deg = std::max(
            result.heading_error_max_deg, std::abs(std::remainder(master.heading_rad - p.heading_rad, 2 * msg::kPi)) / kDegToRad);
        ++pose_err_n;
        break;
      }
      case can::id::telemetry_target: {
        can::TelemetryTarget target;
        can::decode(fr, target);
        master.vt_x_m = target.vt_x_m;
        master.vt_y_m = target.vt_y_m;
        master.waypoint_index = target.waypoint_index;
        master.stop = target.stop;
        master.guidance_mode = target.guidance_mode;
        master.target_known = true;
        reach_waypoints_up_to(master.stop ? n_wp : static_cast<size_t>(master.waypoint_index));
        break;
      }
      case can::id::telemetry_command: {
        can::TelemetryCommand command;
        can::decode(fr, command);
        master.cmd_heading_rad = command.cmd_heading_deg * kDegToRad;
        master.cmd_speed_mps = command.cmd_speed_mps;
        break;
      }
      case can::id::telemetry_track: {
        can::TelemetryTrack track;
        can::decode(fr, track);
        TrackReport& t = master.tracks[static_cast<int>(track.track_id)];
        t.x_m = track.centre_x_m;
        t.y_m = track.centre_y_m;
        t.r_m = track.radius_m;
        t.hits = static_cast<int>(track.hits);
        break;
      }
      default:
        break;
    }
  };

  for (; k < limit_ticks; ++k) {
    if (stopping()) {
      outcome = "stopped";
      break;
    }
    pacer.wait_for(k);
    const int64_t t = static_cast<int64_t>(k) * kTickNs;
    // 1. the bus, up to now
    while (can.receive(f, stamp_ns)) {
      if (o.on_frame) o.on_frame(f, stamp_ns);
      const int64_t world_ns = std::clamp<int64_t>(
          static_cast<int64_t>(static_cast<double>(stamp_ns - epoch_ns) * scale), 0, t);
      on_frame(f, world_ns);
    }
    // 2. the motors: the newest duties, none from a silent master
    const bool timed_out = last_pwm_ns < 0 || t - last_pwm_ns > pwm_timeout_ns;
    if (timed_out && !pwm_timed_out && last_pwm_ns >= 0) ++pwm_watchdog_stops;
    pwm_timed_out = timed_out;
    w.world.set_duties(timed_out ? world::PwmDuties{} : duties);
    // 3. the sensor lines
    bytes.clear();
    w.compass.poll(t, bytes);
    compass_line.send(bytes, nullptr, w.compass.baud());
    bytes.clear();
    w.gps.poll(t, bytes);
    gps_line.send(bytes, nullptr, w.gps.baud());
    bytes.clear();
    bauds.clear();
    w.lrf.poll(t, bytes, bauds);
    lrf_line.send(bytes, &bauds, w.lrf.baud());
    // 4. what the node sent the LRF, at its UART's rate
    {
      uint8_t buf[256];
      std::string cmd;
      size_t n;
      while ((n = lrf_pty.read_some(buf, sizeof buf)) > 0) cmd.append(reinterpret_cast<char*>(buf), n);
      if (!cmd.empty()) {
        const uint32_t node_baud = lrf_pty.line_baud();
        if (node_baud != 0 && node_baud != lrf_command_line.baud()) lrf_command_line.set_baud(node_baud);
        lrf_command_line.send(cmd, t);
      }
      bytes.clear();
      bauds.clear();
      lrf_command_line.deliver(t + kTickNs, bytes, &bauds);
      std::string got;
      command_framing_errors += sensors::take_at_baud(bytes, bauds, w.lrf.baud(), got);
      if (!got.empty()) w.lrf.receive(got, t + kTickNs);
    }
    // 5. the world
    w.world.step();
    // 6. the encoders, latched every 10 ms
    if ((k + 1) % 10 == 0) {
      encoder_frame = can::make_frame(can::message(can::id::plant_encoders));
      can::encode(can::PlantEncoders{.left_count = w.world.tank().encoder_left(),
                                     .right_count = w.world.tank().encoder_right(),
                                     .seq = encoder_seq++},
                  encoder_frame);
      encoder_pending = true;
    }
    if (encoder_pending) {
      if (can.try_send(encoder_frame)) {
        if (o.on_frame) o.on_frame(encoder_frame, realtime_ns());
        on_frame(encoder_frame, w.world.time_ns());  // the bus carries the plant's frames too
        encoder_pending = false;
        ++encoder_frames;
      } else {
        ++encoder_backpressure;
      }
    }

    const msg::Pose& p = w.world.tank().pose();
    const double now_s = static_cast<double>(k + 1) * 1e-3;
    result.path_length_m += std::hypot(p.x_m - prev_x, p.y_m - prev_y);
    prev_x = p.x_m;
    prev_y = p.y_m;
    // The closest approach to the waypoint the master runs to (a mission may
    // pass a later waypoint's place before, as the thesis's returns to its start).
    if (next_wp < n_wp) {
      const double d = std::hypot(p.x_m - s.mission.waypoints[next_wp].x_m, p.y_m - s.mission.waypoints[next_wp].y_m);
      if (d < wp_closest_m[next_wp]) {
        wp_closest_m[next_wp] = d;
        wp_closest_t_s[next_wp] = now_s;
      }
    }
    judge.observe(now_s, p.x_m, p.y_m, master.stop ? static_cast<int>(n_wp) : master.waypoint_index);
    const world::VehicleState vs = w.world.state_at(w.world.time_ns());
    if (k % sample_every == 0) {
      sim::Sample sm{};
      sm.t_s = now_s;
      sm.x_m = p.x_m;
      sm.y_m = p.y_m;
      sm.heading_rad = std::remainder(p.heading_rad, 2 * msg::kPi);
      sm.speed_mps = vs.speed_mps;
      sm.est_x_m = master.pose_known ? master.x_m : p.x_m;
      sm.est_y_m = master.pose_known ? master.y_m : p.y_m;
      sm.est_heading_rad = master.pose_known ? master.heading_rad : sm.heading_rad;
      sm.vt_x_m = master.target_known ? master.vt_x_m : s.start.x_m;
      sm.vt_y_m = master.target_known ? master.vt_y_m : s.start.y_m;
      sm.cmd_heading_rad = master.cmd_heading_rad;
      sm.cmd_speed_mps = master.cmd_speed_mps;
      sm.clearance_m = w.world.clearance_m();
      sm.waypoint_index = master.waypoint_index;
      sm.guidance_mode = master.guidance_mode;
      result.samples.push_back(sm);
    }
    if (k % 5000 == 4999) {
      char line[200];
      std::snprintf(line, sizeof line, "t %.0f s: at (%.2f, %.2f) %.2f m/s, waypoint %zu/%zu, %s", now_s, p.x_m,
                    p.y_m, vs.speed_mps, std::min(next_wp + 1, n_wp), n_wp,
                    pwm_timed_out ? "no duties from the master" : mode_name(master.guidance_mode));
      say(line);
    }
    if (w.world.collided()) {
      result.collision = true;
      result.collision_t_s = now_s;
      outcome = "collision";
      ++k;
      break;
    }
    if (master.stop && next_wp >= n_wp && std::abs(vs.speed_mps) < 1e-3) {
      outcome = "mission complete";
      ++k;
      break;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  const bool all_reached = static_cast<int>(result.waypoints_reached.size()) == result.waypoint_count;
  if (outcome.empty()) outcome = "time limit";
  if (outcome == "mission complete" && !judge.all_reached()) outcome = "waypoint missed";
  result.outcome = outcome;
  result.true_waypoints = judge.waypoints();
  result.believed_success = all_reached && !result.collision &&
                            (outcome == "mission complete" || outcome == "waypoint missed");
  result.success = judge.all_reached() && !result.collision;
  result.mission_time_s = static_cast<double>(k) * 1e-3;
  result.wall_s = wall;
  result.sim_speed = wall > 0 ? result.mission_time_s / wall : 0.0;
  result.min_clearance_m = w.world.min_clearance_m();
  result.final_x_m = w.world.tank().pose().x_m;
  result.final_y_m = w.world.tank().pose().y_m;
  if (pose_err_n > 0) {
    result.pose_error_mean_m = pose_err_sum / pose_err_n;
    result.heading_error_mean_deg = heading_err_sum / pose_err_n;
  }
  for (const world::Circle& c : s.obstacles.cylinders) {
    sim::ObstacleResult ob;
    ob.x_m = c.centre_m.x();
    ob.y_m = c.centre_m.y();
    ob.r_m = c.radius_m;
    double best = 1.0;
    for (const auto& [id, t] : master.tracks) {
      const double d = std::hypot(t.x_m - ob.x_m, t.y_m - ob.y_m);
      if (d < best) {
        best = d;
        ob.mapped = true;
        ob.mapped_x_m = t.x_m;
        ob.mapped_y_m = t.y_m;
        ob.mapped_r_m = t.r_m;
        ob.centre_error_m = d;
        ob.radius_error_m = t.r_m - c.radius_m;
        ob.hits = t.hits;
      }
    }
    result.obstacles.push_back(ob);
  }
  const double world_s = static_cast<double>(k) * 1e-3;
  result.bus_load_mean = world_s > 0 ? static_cast<double>(total_bits) / (kBitrate * world_s) : 0.0;
  for (uint64_t b : window_bits) {
    result.bus_load_peak = std::max(result.bus_load_peak, static_cast<double>(b) / (kBitrate * 0.1));
  }
  result.bus_frames = result.can_log.size();
  result.final_guidance = mode_name(master.guidance_mode);
  const boards::host::SocketCanCounters& cc = can.counters();
  result.counters.insert(
      result.counters.end(),
      {{"plant.pwm_frames", pwm_frames},
       {"plant.pwm_lost", pwm_lost},
       {"plant.pwm_watchdog_stops", pwm_watchdog_stops},
       {"plant.encoder_frames", encoder_frames},
       {"plant.encoder_backpressure", encoder_backpressure},
       {"plant.gps_bytes", gps_line.bytes_written()},
       {"plant.gps_framing_errors", gps_line.framing_errors()},
       {"plant.compass_bytes", compass_line.bytes_written()},
       {"plant.compass_framing_errors", compass_line.framing_errors()},
       {"plant.lrf_bytes", lrf_line.bytes_written()},
       {"plant.lrf_framing_errors", lrf_line.framing_errors()},
       {"plant.lrf_command_framing_errors", command_framing_errors},
       {"plant.pty_backlog_max_bytes", std::max({gps_line.backlog_max(), lrf_line.backlog_max(), compass_line.backlog_max()})},
       {"plant.late_ticks", pacer.late_ticks()},
       {"plant.max_lateness_us", pacer.max_lateness_us()},
       {"lrf.scans_sent", w.lrf.scans_sent()},
       {"lrf.scans_skipped", w.lrf.scans_skipped()},
       {"can.received", cc.received},
       {"can.rx_dropped", cc.rx_dropped},
       {"can.error_frames", cc.error_frames},
       {"can.tx_backpressure", cc.tx_backpressure}});
  return result;
}

}  // namespace ugv::hostsim::plant
