#include "hostsim/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "hostsim/scenario/json_reader.hpp"
#include "hostsim/sensors/nmea_format.hpp"
#include "msg/units.hpp"

namespace ugv::hostsim::scenario {

namespace {

using namespace json_reader;
constexpr double kDeg = msg::kDegToRad;

// Where a key of the vehicle went, for the error of a scenario that still gives it.
std::string moved_to_vehicle(const std::string& vehicle_path) {
  return "is the vehicle's now: " + vehicle_path +
         " in the vehicle file the scenario names with \"vehicle\" (vehicles/SCHEMA.md)";
}

// Bit rates a device's UART may be set to.
uint32_t baud(Reader& r, const char* key, uint32_t def, std::initializer_list<uint32_t> rates) {
  const int64_t v = r.integer(key, def, 1, 10'000'000);
  for (const uint32_t b : rates) {
    if (v == b) return b;
  }
  std::string list;
  for (const uint32_t b : rates) list += (list.empty() ? "" : ", ") + std::to_string(b);
  r.fail(key, "must be one of " + list + ", got " + std::to_string(v));
}

// The scenario's tank: how this run's ground and motors deviate from the
// vehicle as built (the rest of the tank is the vehicle file's).
world::TankParams read_tank(Reader r) {
  world::TankParams t;
  for (const char* key : {"length_m", "width_m", "effective_track_m", "sprocket_radius_m", "top_speed_mps",
                          "stall_duty", "motor_lag_s", "encoder_ticks_per_m", "motor_current_full_a"}) {
    r.moved(key, moved_to_vehicle(std::string("/tank/") + key));
  }
  t.slip_left = r.number("slip_left", t.slip_left, closed_open(0, 1));
  t.slip_right = r.number("slip_right", t.slip_right, closed_open(0, 1));
  t.drift_deg_per_10m = r.number("drift_deg_per_10m", t.drift_deg_per_10m, closed(-90, 90));
  r.done();
  return t;
}

sensors::LrfParams read_lrf(Reader r) {
  sensors::LrfParams p;
  p.baud = baud(r, "baud", p.baud, {19200, 38400, 57600, 115200, 250000, 500000, 750000});
  p.boots_in_scip2 = r.boolean("boots_in_scip2", p.boots_in_scip2);
  p.range_sigma_m = r.number("range_sigma_m", p.range_sigma_m, closed(0, 1));
  p.min_range_m = r.number("min_range_m", p.min_range_m, closed(0, 1));
  p.reliable_range_m = r.number("reliable_range_m", p.reliable_range_m, open_closed(0, 60));
  p.max_range_m = r.number("max_range_m", p.max_range_m, open_closed(0, 60));
  r.moved("mount_forward_m", moved_to_vehicle("/tank/lrf_mount_forward_m"));
  p.scan_phase_s = r.number("scan_phase_s", p.scan_phase_s, closed_open(0, 0.1));
  p.response_latency_s = r.number("response_latency_s", p.response_latency_s, closed(0, 1));
  if (p.reliable_range_m > p.max_range_m) {
    r.fail("reliable_range_m", "must be <= max_range_m (" + number_text(p.max_range_m) + "), got " +
                                   number_text(p.reliable_range_m));
  }
  if (p.min_range_m >= p.reliable_range_m) {
    r.fail("min_range_m", "must be < reliable_range_m (" + number_text(p.reliable_range_m) + "), got " +
                              number_text(p.min_range_m));
  }
  Reader f = r.object("fault");
  const std::string mode = f.choice("mode", "none", {"none", "stall", "garble"});
  p.fault.mode = mode == "stall"    ? sensors::LrfFault::Mode::Stall
                 : mode == "garble" ? sensors::LrfFault::Mode::Garble
                                    : sensors::LrfFault::Mode::None;
  p.fault.at_s = f.number("at_s", p.fault.at_s, non_negative());
  p.fault.garble_probability = f.number("garble_probability", p.fault.garble_probability, closed(0, 1));
  f.done();
  r.done();
  return p;
}

sensors::CompassParams read_compass(Reader r, const Site& site) {
  sensors::CompassParams p;
  p.sentence = r.choice("sentence", "HDT", {"HDT", "HDG"}) == "HDG" ? sensors::CompassParams::Sentence::Hdg
                                                                   : sensors::CompassParams::Sentence::Hdt;
  p.rate_hz = r.number("rate_hz", p.rate_hz, open_closed(0, 400));
  p.baud = baud(r, "baud", p.baud, {4800, 9600, 19200, 38400, 57600, 115200});
  p.noise_sigma_deg = r.number("noise_sigma_deg", p.noise_sigma_deg, closed(0, 90));
  p.current_bias_deg_per_a = r.number("current_bias_deg_per_a", p.current_bias_deg_per_a, closed(-90, 90));
  p.wander_sigma_deg = r.number("wander_sigma_deg", p.wander_sigma_deg, closed(0, 90));
  p.wander_tau_s = r.number("wander_tau_s", p.wander_tau_s, open_closed(0, 1e6));
  p.deviation_deg = r.number("deviation_deg", p.deviation_deg, closed(-180, 180));
  p.latency_s = r.number("latency_s", p.latency_s, closed(0, 1));
  p.decimals = static_cast<int>(r.integer("decimals", p.decimals, 0, 3));
  p.variation_deg = site.declination_deg;
  const size_t bytes = sensors::compass_max_sentence_bytes(p);
  const double max_rate_hz = p.baud / 10.0 / static_cast<double>(bytes);
  if (p.rate_hz > max_rate_hz) {
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "%s sentences of %zu bytes at %s Hz need more than %u baud carries (at most %.1f Hz)",
                  p.sentence == sensors::CompassParams::Sentence::Hdg ? "HDG" : "HDT", bytes,
                  number_text(p.rate_hz).c_str(), p.baud, max_rate_hz);
    r.fail("rate_hz", msg);
  }
  r.done();
  return p;
}

sensors::GpsErrorModel read_error(Reader r, sensors::GpsErrorModel def) {
  def.sigma_m = r.number("sigma_m", def.sigma_m, closed(0, 100));
  def.tau_s = r.number("tau_s", def.tau_s, open_closed(0, 1e6));
  r.done();
  return def;
}

sensors::GpsParams read_gps(Reader r, const Site& site) {
  sensors::GpsParams p;
  const std::string mode = r.choice("mode", "rtk", {"single", "differential", "rtk-float", "rtk"});
  p.mode = mode == "single"         ? sensors::GpsParams::Mode::Single
           : mode == "differential" ? sensors::GpsParams::Mode::Differential
           : mode == "rtk-float"    ? sensors::GpsParams::Mode::RtkFloat
                                    : sensors::GpsParams::Mode::Rtk;
  p.rate_hz = r.number("rate_hz", p.rate_hz, closed(2, 20));
  p.baud = baud(r, "baud", p.baud, {4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800});
  p.talker = r.text("talker", p.talker);
  const auto capital = [](char c) { return c >= 'A' && c <= 'Z'; };
  if (p.talker.size() != 2 || !std::all_of(p.talker.begin(), p.talker.end(), capital)) {
    r.fail("talker", "must be two capital letters, got \"" + p.talker + "\"");
  }
  p.minute_decimals = static_cast<int>(r.integer("minute_decimals", p.minute_decimals, 4, 10));
  p.latency_s = r.number("latency_s", p.latency_s, closed(0, 1));
  r.moved("antenna_forward_m", moved_to_vehicle("/tank/gps_antenna_forward_m"));
  p.speed_sigma_mps = r.number("speed_sigma_mps", p.speed_sigma_mps, closed(0, 10));
  p.hdop = r.number("hdop", p.hdop, closed(0, 99));
  p.satellites = static_cast<int>(r.integer("satellites", p.satellites, 0, 99));
  p.station_id = static_cast<int>(r.integer("station_id", p.station_id, 0, 1023));
  {
    Reader e = r.object("errors");
    p.single = read_error(e.object("single"), p.single);
    p.differential = read_error(e.object("differential"), p.differential);
    p.rtk_float = read_error(e.object("rtk_float"), p.rtk_float);
    p.fixed_static = read_error(e.object("rtk_fixed_static"), p.fixed_static);
    p.fixed_moving = read_error(e.object("rtk_fixed_moving"), p.fixed_moving);
    p.moving_speed_mps = e.number("moving_speed_mps", p.moving_speed_mps, non_negative(10));
    e.done();
  }
  {
    Reader k = r.object("rtk");
    p.drop_turn_rate_deg_s = k.number("drop_turn_rate_deg_s", p.drop_turn_rate_deg_s, open_closed(0, 1000));
    p.drop_to = k.choice("drop_to", "float", {"float", "differential"}) == "differential"
                    ? sensors::GpsSolution::Differential
                    : sensors::GpsSolution::RtkFloat;
    p.recover_min_s = k.number("recover_min_s", p.recover_min_s, closed(0, 600));
    p.recover_max_s = k.number("recover_max_s", p.recover_max_s, closed(0, 600));
    if (p.recover_max_s < p.recover_min_s) {
      k.fail("recover_max_s", "must be >= recover_min_s (" + number_text(p.recover_min_s) + "), got " +
                                  number_text(p.recover_max_s));
    }
    k.done();
  }
  p.altitude_m = site.altitude_m;
  p.geoid_separation_m = site.geoid_separation_m;
  p.variation_deg = site.declination_deg;
  const size_t bytes = sensors::gps_max_epoch_bytes(p);
  const double max_rate_hz = p.baud / 10.0 / static_cast<double>(bytes);
  if (p.rate_hz > max_rate_hz) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "GGA + RMC of %zu bytes at %s Hz need more than %u baud carries (at most %.1f Hz)",
                  bytes, number_text(p.rate_hz).c_str(), p.baud, max_rate_hz);
    r.fail("rate_hz", msg);
  }
  r.done();
  return p;
}

Site read_site(Reader r) {
  Site s;
  s.origin_lat_deg = r.number("origin_lat_deg", s.origin_lat_deg, closed(-80, 84));
  s.origin_lon_deg = r.number("origin_lon_deg", s.origin_lon_deg, closed(-180, 180));
  s.altitude_m = r.number("altitude_m", s.altitude_m, closed(-500, 9000));
  s.geoid_separation_m = r.number("geoid_separation_m", s.geoid_separation_m, closed(-120, 120));
  s.declination_deg = r.number("declination_deg", s.declination_deg, closed(-180, 180));
  s.start_utc = r.text("start_utc", s.start_utc);
  try {
    (void)sensors::nmea::parse_utc_ms(s.start_utc);
  } catch (const std::invalid_argument& e) {
    r.fail("start_utc", e.what());
  }
  r.done();
  return s;
}

world::Vector2d read_point(Reader r) {
  const double x = r.required_number("x_m", any());
  const double y = r.required_number("y_m", any());
  r.done();
  return {x, y};
}

// Nothing may touch the vehicle where it starts.
void check_start(const Scenario& s, const std::string& prefix) {
  const world::Footprint fp{s.tank.length_m, s.tank.width_m};
  for (size_t i = 0; i < s.obstacles.cylinders.size(); ++i) {
    const double c = world::footprint_circle_clearance_m(s.start, fp, s.obstacles.cylinders[i]);
    if (c <= 0.0) {
      throw ScenarioError(prefix + ": /obstacles/" + std::to_string(i) + ": overlaps the vehicle at the start (clearance " +
                          number_text(c) + " m)");
    }
  }
  for (size_t i = 0; i < s.obstacles.walls.size(); ++i) {
    if (world::footprint_segment_clearance_m(s.start, fp, s.obstacles.walls[i]) <= 0.0) {
      throw ScenarioError(prefix + ": /walls/" + std::to_string(i) + ": touches the vehicle at the start");
    }
  }
}

void put_vehicle(Scenario& s, Vehicle v, const std::string& prefix) {
  const VehicleTank& t = v.tank;
  s.tank.length_m = t.length_m;
  s.tank.width_m = t.width_m;
  s.tank.effective_track_m = t.effective_track_m;
  s.tank.sprocket_radius_m = t.sprocket_radius_m;
  s.tank.top_speed_mps = t.top_speed_mps;
  s.tank.stall_duty = t.stall_duty;
  s.tank.motor_lag_s = t.motor_lag_s;
  s.tank.encoder_ticks_per_m = t.encoder_ticks_per_m;
  s.tank.motor_current_full_a = t.motor_current_full_a;
  s.lrf.mount_forward_m = t.lrf_mount_forward_m;
  s.gps.antenna_forward_m = t.gps_antenna_forward_m;
  s.vehicle = std::move(v);
  check_start(s, prefix);
}

}  // namespace

void use_vehicle(Scenario& s, Vehicle v) {
  put_vehicle(s, std::move(v), "scenario " + s.name);
  s.vehicle_replaced = true;
}

Scenario parse_scenario(std::string_view json_text, const std::string& label,
                        const std::filesystem::path& vehicle_dir) {
  const std::string prefix = "scenario " + label;
  const json root = parse_document(json_text, prefix);
  Reader r(root, "", prefix);
  Scenario s;
  s.description = r.text("description", "");
  const std::string vehicle = r.text("vehicle", kDefaultVehicle);
  s.seed = r.unsigned_integer("seed", s.seed);
  s.time_limit_s = r.number("time_limit_s", s.time_limit_s, open_closed(0, 86400));

  {
    Reader st = r.object("start");
    s.start.x_m = st.number("x_m", 0.0, any());
    s.start.y_m = st.number("y_m", 0.0, any());
    s.start.heading_rad = st.number("heading_deg", 0.0, closed_open(0, 360)) * kDeg;
    st.done();
  }
  {
    Reader m = r.object("mission");
    const json& wps = m.array("waypoints");
    if (wps.empty()) m.fail("waypoints", "needs at least one waypoint");
    for (size_t i = 0; i < wps.size(); ++i) {
      const world::Vector2d p = read_point(element(wps, i, m, "waypoints"));
      s.mission.waypoints.push_back({p.x(), p.y()});
    }
    s.mission.proximity_m = m.number("proximity_m", s.mission.proximity_m, open_closed(0, 10));
    s.mission.vt_proximity_m = m.number("vt_proximity_m", s.mission.vt_proximity_m, open_closed(0, 10));
    m.done();
  }
  {
    const json& obs = r.array("obstacles");
    for (size_t i = 0; i < obs.size(); ++i) {
      Reader o = element(obs, i, r, "obstacles");
      const double x = o.required_number("x_m", any());
      const double y = o.required_number("y_m", any());
      const double radius = o.required_number("radius_m", positive());
      o.done();
      s.obstacles.cylinders.push_back({{x, y}, radius});
    }
    const json& walls = r.array("walls");
    for (size_t i = 0; i < walls.size(); ++i) {
      Reader w = element(walls, i, r, "walls");
      const world::Vector2d a = read_point(w.object("from"));
      const world::Vector2d b = read_point(w.object("to"));
      w.done();
      if ((b - a).norm() == 0.0) w.fail_here("a wall needs two different ends");
      s.obstacles.walls.push_back({a, b});
    }
  }
  {
    Reader p = r.object("ptem");
    s.ptem.source = p.choice("source", "mapped", {"mapped", "prefed"}) == "prefed" ? Ptem::Source::Prefed
                                                                                 : Ptem::Source::Mapped;
    p.moved("threshold", moved_to_vehicle("/master/mapper/restricted_level"));
    const json& pre = p.array("prefed");
    for (size_t i = 0; i < pre.size(); ++i) {
      Reader o = element(pre, i, p, "prefed");
      PrefedObstacle po{o.required_number("x_m", any()), o.required_number("y_m", any()),
                        o.required_number("radius_m", positive()), o.optional_number("sigma_m", positive())};
      o.done();
      s.ptem.prefed.push_back(po);
    }
    if (s.ptem.source == Ptem::Source::Prefed && s.ptem.prefed.empty()) {
      p.fail("prefed", "needs at least one obstacle when source is \"prefed\"");
    }
    if (s.ptem.source == Ptem::Source::Mapped && !s.ptem.prefed.empty()) {
      p.fail("prefed", "is given but source is \"mapped\" (set source to \"prefed\" or remove it)");
    }
    p.done();
  }
  s.tank = read_tank(r.object("tank"));
  s.site = read_site(r.object("site"));
  s.lrf = read_lrf(r.object("lrf"));
  s.compass = read_compass(r.object("compass"), s.site);
  s.gps = read_gps(r.object("gps"), s.site);
  s.gps.start_utc_ms = sensors::nmea::parse_utc_ms(s.site.start_utc);
  r.done();

  Vehicle v;
  try {
    v = find_vehicle(vehicle, vehicle_dir);
  } catch (const ScenarioError& e) {
    throw ScenarioError(prefix + ": /vehicle: " + e.what());
  }
  put_vehicle(s, std::move(v), prefix);
  return s;
}

Scenario load_scenario(const std::filesystem::path& file, const std::filesystem::path& vehicle_dir) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError("scenario file not found: " + file.string());
  std::ostringstream text;
  text << in.rdbuf();
  Scenario s = parse_scenario(text.str(), file.filename().string(), vehicle_dir);
  s.name = file.stem().string();
  return s;
}

std::filesystem::path resolve_scenario(const std::string& name_or_path, const std::filesystem::path& scenarios_dir) {
  const std::filesystem::path given(name_or_path);
  if (std::filesystem::is_regular_file(given)) return given;
  const std::filesystem::path named = scenarios_dir / (name_or_path + ".json");
  if (name_or_path.find('/') == std::string::npos && std::filesystem::is_regular_file(named)) return named;
  std::vector<std::string> known;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(scenarios_dir, ec)) {
    if (e.path().extension() == ".json") known.push_back(e.path().stem().string());
  }
  std::sort(known.begin(), known.end());
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  throw ScenarioError("scenario file not found: " + name_or_path + " (nor " + named.string() + "; known: " +
                      (list.empty() ? "none" : list) + ")");
}

}  // namespace ugv::hostsim::scenario
