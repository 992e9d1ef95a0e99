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

#include "hostsim/sensors/nmea_format.hpp"
#include "msg/units.hpp"

namespace ugv::hostsim::scenario {

namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = msg::kDegToRad;

// Shortest text that reads back as the same double ("-1", "0.127", "1e-09").
std::string number_text(double v) {
  char buf[40];
  if (v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string value_text(const json& j) {
  if (j.is_number()) return number_text(j.get<double>());
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return std::string(j.type_name()) + " " + s;
}

// A closed or open interval; ±inf for no bound.
struct Limits {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;

  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const {
    if (hi == kInf) return std::string("must be ") + (lo_open ? "> " : ">= ") + number_text(lo);
    if (lo == -kInf) return std::string("must be ") + (hi_open ? "< " : "<= ") + number_text(hi);
    return std::string("must be in ") + (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) +
           (hi_open ? ")" : "]");
  }
};
Limits closed(double lo, double hi) { return {lo, hi, false, false}; }
Limits open_closed(double lo, double hi) { return {lo, hi, true, false}; }
Limits closed_open(double lo, double hi) { return {lo, hi, false, true}; }
Limits positive(double hi = kInf) { return {0.0, hi, true, false}; }
Limits non_negative(double hi = kInf) { return {0.0, hi, false, false}; }
Limits any() { return {}; }

// One JSON object being read: every key read is remembered, and done()
// rejects the others.
class Reader {
 public:
  Reader(const json& j, std::string path, const std::string& label) : j_(j), path_(std::move(path)), label_(label) {
    if (!j.is_object()) fail_here("must be an object, got " + value_text(j));
  }

  [[noreturn]] void fail(std::string_view key, const std::string& message) const {
    throw ScenarioError("scenario " + label_ + ": " + path_ + "/" + std::string(key) + ": " + message);
  }
  [[noreturn]] void fail_here(const std::string& message) const {
    throw ScenarioError("scenario " + label_ + ": " + (path_.empty() ? "/" : path_) + ": " + message);
  }
  const std::string& path() const { return path_; }
  const std::string& label() const { return label_; }
  bool has(const char* key) {
    known_.insert(key);
    return j_.contains(key);
  }

  double number(const char* key, double def, Limits lim) {
    if (!has(key)) return def;
    return checked_number(key, lim);
  }
  double required_number(const char* key, Limits lim) {
    if (!has(key)) fail(key, "is required (a number)");
    return checked_number(key, lim);
  }
  std::optional<double> optional_number(const char* key, Limits lim) {
    if (!has(key)) return std::nullopt;
    return checked_number(key, lim);
  }
  int64_t integer(const char* key, int64_t def, int64_t lo, int64_t hi) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>())) {
      fail(key, "must be a whole number, got " + value_text(v));
    }
    const double d = v.get<double>();
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi)) {
      fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + value_text(v));
    }
    return v.is_number_integer() ? v.get<int64_t>() : static_cast<int64_t>(d);
  }
  uint64_t unsigned_integer(const char* key, uint64_t def) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (v.is_number_unsigned()) return v.get<uint64_t>();
    if (v.is_number_integer()) fail(key, "must be >= 0, got " + value_text(v));
    fail(key, "must be a whole number from 0 to 18446744073709551615, got " + value_text(v));
  }
  bool boolean(const char* key, bool def) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_boolean()) fail(key, "must be true or false, got " + value_text(v));
    return v.get<bool>();
  }
  std::string text(const char* key, const std::string& def) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_string()) fail(key, "must be a string, got " + value_text(v));
    return v.get<std::string>();
  }
  std::string choice(const char* key, const std::string& def, std::initializer_list<const char*> options) {
    const std::string v = text(key, def);
    for (const char* o : options) {
      if (v == o) return v;
    }
    std::string list;
    for (const char* o : options) list += std::string(list.empty() ? "" : ", ") + "\"" + o + "\"";
    fail(key, "must be one of " + list + ", got \"" + v + "\"");
  }
  // A nested object (absent: an empty one, so its defaults apply).
  Reader object(const char* key) {
    static const json kEmpty = json::object();
    return Reader(has(key) ? j_.at(key) : kEmpty, path_ + "/" + key, label_);
  }
  // A nested array, empty when absent.
  const json& array(const char* key) {
    static const json kEmpty = json::array();
    if (!has(key)) return kEmpty;
    const json& v = j_.at(key);
    if (!v.is_array()) fail(key, "must be an array, got " + value_text(v));
    return v;
  }
  void done() const {
    for (const auto& item : j_.items()) {
      if (known_.count(item.key()) == 0) {
        std::string list;
        for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
        fail(item.key(), "unknown key (known here: " + list + ")");
      }
    }
  }

 private:
  double checked_number(const char* key, Limits lim) {
    const json& v = j_.at(key);
    if (!v.is_number()) fail(key, "must be a number, got " + value_text(v));
    const double d = v.get<double>();
    if (!lim.contains(d)) fail(key, lim.describe() + ", got " + value_text(v));
    return d;
  }

  const json& j_;
  std::string path_;
  const std::string& label_;
  std::set<std::string> known_;
};

Reader element(const json& array, size_t i, const Reader& parent, const char* key) {
  return Reader(array.at(i), parent.path() + "/" + key + "/" + std::to_string(i), parent.label());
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

world::TankParams read_tank(Reader r) {
  world::TankParams t;
  t.length_m = r.number("length_m", t.length_m, open_closed(0, 5));
  t.width_m = r.number("width_m", t.width_m, open_closed(0, 5));
  t.effective_track_m = r.number("effective_track_m", t.effective_track_m, open_closed(0, 10));
  t.sprocket_radius_m = r.number("sprocket_radius_m", t.sprocket_radius_m, open_closed(0, 1));
  t.top_speed_mps = r.number("top_speed_mps", t.top_speed_mps, open_closed(0, 10));
  t.stall_duty = r.number("stall_duty", t.stall_duty, closed_open(0, 1));
  t.motor_lag_s = r.number("motor_lag_s", t.motor_lag_s, closed(0, 10));
  t.slip_left = r.number("slip_left", t.slip_left, closed_open(0, 1));
  t.slip_right = r.number("slip_right", t.slip_right, closed_open(0, 1));
  t.drift_deg_per_10m = r.number("drift_deg_per_10m", t.drift_deg_per_10m, closed(-90, 90));
  t.encoder_ticks_per_m = r.number("encoder_ticks_per_m", t.encoder_ticks_per_m, open_closed(0, 1e7));
  t.motor_current_full_a = r.number("motor_current_full_a", t.motor_current_full_a, closed(0, 100));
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
  p.mount_forward_m = r.number("mount_forward_m", p.mount_forward_m, closed(-5, 5));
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
  p.antenna_forward_m = r.number("antenna_forward_m", p.antenna_forward_m, closed(-5, 5));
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

}  // namespace

Scenario parse_scenario(std::string_view json_text, const std::string& label) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw ScenarioError("scenario " + label + ": not valid JSON: " + e.what());
  }
  Reader r(root, "", label);
  Scenario s;
  s.description = r.text("description", "");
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
    s.ptem.threshold = p.number("threshold", s.ptem.threshold, open_closed(0, 100));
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

  // Whole-scenario checks.
  const world::Footprint fp{s.tank.length_m, s.tank.width_m};
  for (size_t i = 0; i < s.obstacles.cylinders.size(); ++i) {
    const double c = world::footprint_circle_clearance_m(s.start, fp, s.obstacles.cylinders[i]);
    if (c <= 0.0) {
      throw ScenarioError("scenario " + label + ": /obstacles/" + std::to_string(i) +
                          ": overlaps the vehicle at the start (clearance " + number_text(c) + " m)");
    }
  }
  for (size_t i = 0; i < s.obstacles.walls.size(); ++i) {
    if (world::footprint_segment_clearance_m(s.start, fp, s.obstacles.walls[i]) <= 0.0) {
      throw ScenarioError("scenario " + label + ": /walls/" + std::to_string(i) + ": touches the vehicle at the start");
    }
  }
  return s;
}

Scenario load_scenario(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError("scenario file not found: " + file.string());
  std::ostringstream text;
  text << in.rdbuf();
  Scenario s = parse_scenario(text.str(), file.filename().string());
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
