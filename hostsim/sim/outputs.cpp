#include "hostsim/sim/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hostsim/bus/candump.hpp"
#include "hostsim/report/plots.hpp"
#include "machines/guidance/follower.hpp"
#include "runtime/ticklog.hpp"

namespace ugv::hostsim::sim {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798;

const char* guidance_state_name(int state) {
  constexpr int n = static_cast<int>(sizeof guidance::Follower::kStateNames / sizeof guidance::Follower::kStateNames[0]);
  return state >= 0 && state < n ? guidance::Follower::kStateNames[state] : "?";
}

double deg360(double rad) {
  double d = std::fmod(rad * kRadToDeg, 360.0);
  return d < 0 ? d + 360.0 : d;
}

double round_to(double v, double step) { return std::round(v / step) * step; }

// A miss distance rounded, but never to 0 (which means reached).
double round_miss(double v) { return v > 0.0 ? std::max(1e-4, round_to(v, 1e-4)) : 0.0; }

// FNV-1a, 64 bit: a digest for equality, not for security.
struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  template <class T>
  void add(const T& v) {
    add(&v, sizeof v);
  }
};

// Where the records of a serialised tick log begin (after its dictionary and
// the two u32 counters); the whole size if the log is cut short.
size_t ticklog_records_offset(const std::vector<uint8_t>& b) {
  size_t at = 8;  // magic
  auto u8 = [&]() -> size_t { return at < b.size() ? b[at++] : 0; };
  auto str = [&]() { at += u8(); };
  const size_t slots = u8();
  for (size_t i = 0; i < slots; ++i) str();
  const size_t machines = u8();
  for (size_t m = 0; m < machines; ++m) {
    str();
    str();
    const size_t states = u8();
    for (size_t i = 0; i < states; ++i) str();
    const size_t edges = u8();
    for (size_t i = 0; i < edges; ++i) {
      at += 2;
      str();
    }
  }
  at += 8;
  return at < b.size() ? at : b.size();
}

}  // namespace

nlohmann::json summary_json(const SimResult& r) {
  using nlohmann::json;
  json j;
  j["scenario"] = r.scenario;
  if (!r.vehicle.empty()) j["vehicle"] = r.vehicle;
  j["seed"] = r.seed;
  j["success"] = r.success;
  j["outcome"] = r.outcome;
  j["final_guidance"] = r.final_guidance;
  json wps = json::array();
  for (const WaypointReached& w : r.waypoints_reached) {
    wps.push_back({{"index", w.index}, {"x_m", w.x_m}, {"y_m", w.y_m}, {"t_s", round_to(w.t_s, 1e-3)}});
  }
  j["waypoints_reached"] = wps;
  j["waypoint_count"] = r.waypoint_count;
  // The truth beside the master's belief above (hostsim/sim/truth.hpp).
  j["believed_success"] = r.believed_success;
  j["proximity_m"] = r.proximity_m;
  json truth = json::array();
  int truly_reached = 0;
  double worst_miss = 0.0;
  for (const TrueWaypoint& w : r.true_waypoints) {
    truly_reached += w.t_s ? 1 : 0;
    worst_miss = std::max(worst_miss, w.miss_m.value_or(0.0));
    truth.push_back({{"index", w.index},
                     {"x_m", w.x_m},
                     {"y_m", w.y_m},
                     {"t_s", w.t_s ? json(round_to(*w.t_s, 1e-3)) : json(nullptr)},
                     {"miss_m", w.miss_m ? json(round_miss(*w.miss_m)) : json(nullptr)}});
  }
  j["true_waypoints"] = truth;
  j["true_waypoints_reached"] = truly_reached;
  j["worst_miss_m"] = round_miss(worst_miss);
  j["collision"] = r.collision;
  if (r.collision_t_s) j["collision_t_s"] = *r.collision_t_s;
  // null without obstacles: nothing to come near.
  j["min_clearance_m"] = std::isfinite(r.min_clearance_m) ? json(round_to(r.min_clearance_m, 1e-4)) : json(nullptr);
  j["path_length_m"] = round_to(r.path_length_m, 1e-4);
  j["mission_time_s"] = round_to(r.mission_time_s, 1e-3);
  j["final_position_m"] = {round_to(r.final_x_m, 1e-4), round_to(r.final_y_m, 1e-4)};
  j["pose_error"] = {{"mean_m", round_to(r.pose_error_mean_m, 1e-4)},
                     {"max_m", round_to(r.pose_error_max_m, 1e-4)},
                     {"heading_mean_deg", round_to(r.heading_error_mean_deg, 1e-3)},
                     {"heading_max_deg", round_to(r.heading_error_max_deg, 1e-3)}};
  json obs = json::array();
  for (const ObstacleResult& o : r.obstacles) {
    json e{{"truth", {{"x_m", o.x_m}, {"y_m", o.y_m}, {"r_m", o.r_m}}}, {"mapped", o.mapped}};
    if (o.mapped) {
      e["mapped_centre_m"] = {round_to(o.mapped_x_m, 1e-4), round_to(o.mapped_y_m, 1e-4)};
      e["mapped_radius_m"] = round_to(o.mapped_r_m, 1e-4);
      e["centre_error_m"] = round_to(o.centre_error_m, 1e-4);
      e["radius_error_m"] = round_to(o.radius_error_m, 1e-4);
      e["hits"] = o.hits;
      e["relative_error_mean_m"] = round_to(o.relative_error_mean_m, 1e-4);
      e["relative_error_max_m"] = round_to(o.relative_error_max_m, 1e-4);
      e["relative_samples"] = o.relative_samples;
    }
    obs.push_back(e);
  }
  j["obstacles"] = obs;
  j["bus_load"] = {{"mean", round_to(r.bus_load_mean, 1e-4)},
                   {"peak", round_to(r.bus_load_peak, 1e-4)},
                   {"frames", r.bus_frames},
                   {"bitrate", 500000}};
  json slots = json::object();
  for (const SlotResult& s : r.slots) {
    slots[s.node].push_back({{"slot", s.slot},
                             {"period_ms", s.period_ticks},
                             {"runs", s.runs},
                             {"max_us", s.max_us},
                             {"mean_us", round_to(s.mean_us, 1e-3)},
                             {"overruns", s.overruns},
                             {"slips", s.slips}});
  }
  j["slots"] = slots;
  j["slot_times_measured_on"] = "host";
  j["sim_speed"] = round_to(r.sim_speed, 1e-2);
  j["wall_s"] = round_to(r.wall_s, 1e-3);
  json counters = json::object();
  for (const auto& [name, value] : r.counters) counters[name] = value;
  j["counters"] = counters;
  return j;
}

std::string human_summary(const SimResult& r) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%s (seed %llu): %s — %s after %.1f s\n", r.scenario.c_str(),
                static_cast<unsigned long long>(r.seed), r.success ? "SUCCESS" : "FAILED", r.outcome.c_str(),
                r.mission_time_s);
  o << line;
  o << "  waypoints reached " << r.waypoints_reached.size() << "/" << r.waypoint_count << ":";
  for (const WaypointReached& w : r.waypoints_reached) {
    std::snprintf(line, sizeof line, " %d@%.1fs", w.index + 1, w.t_s);
    o << line;
  }
  o << '\n';
  int truly_reached = 0;
  for (const TrueWaypoint& w : r.true_waypoints) truly_reached += w.t_s ? 1 : 0;
  std::snprintf(line, sizeof line, "  truly reached (the true vehicle within %.2f m) %d/%d:", r.proximity_m,
                truly_reached, r.waypoint_count);
  o << line;
  for (const TrueWaypoint& w : r.true_waypoints) {
    if (w.t_s) {
      std::snprintf(line, sizeof line, " %d@%.1fs", w.index + 1, *w.t_s);
    } else if (!w.miss_m) {
      std::snprintf(line, sizeof line, " %d not attempted", w.index + 1);
    } else if (*w.miss_m == 0.0) {
      std::snprintf(line, sizeof line, " %d out of order", w.index + 1);
    } else {
      std::snprintf(line, sizeof line, " %d missed by %.3f m", w.index + 1, std::max(0.001, *w.miss_m));
    }
    o << line;
  }
  if (r.believed_success != r.success) {
    o << (r.believed_success ? "; the master believed every waypoint reached" : "; the master did not believe so");
  }
  o << '\n';
  if (std::isfinite(r.min_clearance_m)) {
    std::snprintf(line, sizeof line, "  path %.2f m, min clearance %.3f m%s\n", r.path_length_m, r.min_clearance_m,
                  r.collision ? " (COLLISION)" : "");
  } else {
    std::snprintf(line, sizeof line, "  path %.2f m, no obstacles\n", r.path_length_m);
  }
  o << line;
  std::snprintf(line, sizeof line, "  pose error mean %.3f m, max %.3f m; heading error mean %.2f deg, max %.2f deg\n",
                r.pose_error_mean_m, r.pose_error_max_m, r.heading_error_mean_deg, r.heading_error_max_deg);
  o << line;
  for (size_t i = 0; i < r.obstacles.size(); ++i) {
    const ObstacleResult& ob = r.obstacles[i];
    if (ob.mapped && ob.relative_samples == 0) {
      // A plant sees the master's map only through its telemetry: no view from the vehicle.
      std::snprintf(line, sizeof line,
                    "  obstacle %zu at (%.2f, %.2f) r %.3f: mapped at (%.3f, %.3f) r %.3f — centre off %.3f m, "
                    "radius off %+.3f m\n",
                    i + 1, ob.x_m, ob.y_m, ob.r_m, ob.mapped_x_m, ob.mapped_y_m, ob.mapped_r_m, ob.centre_error_m,
                    ob.radius_error_m);
    } else if (ob.mapped) {
      std::snprintf(line, sizeof line,
                    "  obstacle %zu at (%.2f, %.2f) r %.3f: mapped at (%.3f, %.3f) r %.3f — centre off %.3f m "
                    "(seen from the vehicle: mean %.3f, max %.3f m), radius off %+.3f m\n",
                    i + 1, ob.x_m, ob.y_m, ob.r_m, ob.mapped_x_m, ob.mapped_y_m, ob.mapped_r_m, ob.centre_error_m,
                    ob.relative_error_mean_m, ob.relative_error_max_m, ob.radius_error_m);
    } else {
      std::snprintf(line, sizeof line, "  obstacle %zu at (%.2f, %.2f) r %.3f: not mapped\n", i + 1, ob.x_m,
                    ob.y_m, ob.r_m);
    }
    o << line;
  }
  std::snprintf(line, sizeof line, "  bus load mean %.1f %%, peak %.1f %% (100 ms windows); %.0fx real time\n",
                100 * r.bus_load_mean, 100 * r.bus_load_peak, r.sim_speed);
  o << line;
  return o.str();
}

void write_outputs(const SimResult& r, const scenario::Scenario& s, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  auto open = [](const std::filesystem::path& p, std::ios::openmode mode = std::ios::out) {
    std::ofstream f(p, mode);
    if (!f) throw std::runtime_error("cannot write " + p.string());
    return f;
  };
  {
    std::ofstream f = open(dir / "summary.json");
    f << summary_json(r).dump(2) << '\n';
    if (!f) throw std::runtime_error("cannot write " + (dir / "summary.json").string());
  }
  if (!r.can_log_file.empty()) {
    // Written during the run; a copy if that was elsewhere.
    const std::filesystem::path target = dir / "can.log";
    if (!std::filesystem::equivalent(r.can_log_file, target, ec)) {
      std::filesystem::copy_file(r.can_log_file, target, std::filesystem::copy_options::overwrite_existing, ec);
      if (ec) throw std::runtime_error("cannot write " + target.string() + ": " + ec.message());
    }
  } else {
    bus::CandumpWriter w((dir / "can.log").string(), "can0");
    for (const CanLogLine& l : r.can_log) w.write(l.t_ns, l.frame);
    w.flush();
  }
  {
    // Every sample of the run, for plotting or analysis elsewhere.
    std::ofstream f = open(dir / "samples.csv");
    f << "t_s,x_m,y_m,heading_deg,speed_mps,est_x_m,est_y_m,est_heading_deg,vt_x_m,vt_y_m,"
         "cmd_heading_deg,cmd_speed_mps,clearance_m,waypoint,guidance\n";
    char line[320];
    for (const Sample& sm : r.samples) {
      std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.2f,%.4f,%.4f,%.4f,%.2f,%.4f,%.4f,%.2f,%.4f,%.4f,%d,%s\n",
                    sm.t_s, sm.x_m, sm.y_m, deg360(sm.heading_rad), sm.speed_mps, sm.est_x_m, sm.est_y_m,
                    deg360(sm.est_heading_rad), sm.vt_x_m, sm.vt_y_m, deg360(sm.cmd_heading_rad),
                    sm.cmd_speed_mps, sm.clearance_m, sm.waypoint_index, guidance_state_name(sm.guidance_mode));
      f << line;
    }
    if (!f) throw std::runtime_error("cannot write " + (dir / "samples.csv").string());
  }
  for (const auto& [node, bytes] : r.ticklogs) {
    const auto p = dir / (node + ".ticklog");
    std::ofstream f = open(p, std::ios::out | std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error("cannot write " + p.string());
  }

  report::TrajectoryPlot plot;
  plot.title = s.name + " (seed " + std::to_string(r.seed) + "): " + (r.success ? "success" : r.outcome);
  for (size_t i = 0; i < s.obstacles.cylinders.size(); ++i) {
    const auto& c = s.obstacles.cylinders[i];
    plot.obstacles.push_back({c.centre_m.x(), c.centre_m.y(), c.radius_m, "obstacle " + std::to_string(i + 1)});
  }
  for (const ObstacleResult& o : r.obstacles) {
    if (o.mapped) plot.mapped_obstacles.push_back({o.mapped_x_m, o.mapped_y_m, o.mapped_r_m, ""});
  }
  for (const auto& line : r.restricted_contours) {
    std::vector<report::Point> pts;
    for (const auto& [x, y] : line) pts.push_back({x, y});
    plot.restricted_contours.push_back(std::move(pts));
  }
  for (const auto& [x, y] : r.laser_hits) plot.laser_hits.push_back({x, y});
  for (const Sample& sm : r.samples) {
    plot.vehicle_path.push_back({sm.x_m, sm.y_m});
    plot.vt_path.push_back({sm.vt_x_m, sm.vt_y_m});
  }
  for (const auto& wp : s.mission.waypoints) plot.waypoints.push_back({wp.x_m, wp.y_m});
  plot.waypoint_proximity_m = s.mission.proximity_m;
  plot.start = {s.start.x_m, s.start.y_m};
  if (r.collision && !r.samples.empty()) plot.collision = report::Point{r.final_x_m, r.final_y_m};
  report::write_trajectory_svg_file(dir / "trajectory.svg", plot);

  report::Series cmd_h{"commanded", {}, {}, true}, act_h{"actual (true)", {}, {}, false};
  report::Series cmd_v{"commanded", {}, {}, true}, act_v{"actual (true)", {}, {}, false};
  for (const Sample& sm : r.samples) {
    cmd_h.t_s.push_back(sm.t_s);
    cmd_h.value.push_back(deg360(sm.cmd_heading_rad));
    act_h.t_s.push_back(sm.t_s);
    act_h.value.push_back(deg360(sm.heading_rad));
    cmd_v.t_s.push_back(sm.t_s);
    cmd_v.value.push_back(sm.cmd_speed_mps);
    act_v.t_s.push_back(sm.t_s);
    act_v.value.push_back(sm.speed_mps);
  }
  std::vector<report::TimePlot> panels;
  panels.push_back({"heading", "heading [deg, clockwise from north]", {cmd_h, act_h}, true});
  panels.push_back({"speed", "speed [m/s]", {cmd_v, act_v}, false});
  report::write_time_plots_svg_file(dir / "heading.svg", s.name + ": commanded vs actual", panels);
}

std::string behaviour_digest(const SimResult& r) {
  Fnv h;
  for (const auto& [node, bytes] : r.ticklogs) {
    h.add(node.data(), node.size());
    // The dictionary whole, then each record but its 2 duration bytes (host
    // measurements). Layout: runtime/ticklog.hpp.
    const size_t records_at = ticklog_records_offset(bytes);
    h.add(bytes.data(), records_at);
    for (size_t at = records_at; at + rt::kTickRecordBytes <= bytes.size(); at += rt::kTickRecordBytes) {
      h.add(bytes.data() + at, 4);      // tick
      h.add(bytes.data() + at + 6, 3);  // slot, machine, edge
    }
  }
  for (const CanLogLine& l : r.can_log) {
    h.add(l.t_ns);
    h.add(l.frame.id);
    h.add(l.frame.dlc);
    h.add(l.frame.data, 8);
  }
  h.add(r.final_x_m);
  h.add(r.final_y_m);
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h.h));
  return out;
}

}  // namespace ugv::hostsim::sim
