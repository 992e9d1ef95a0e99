#include "hostsim/scenario/vehicle.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "hostsim/scenario/json_reader.hpp"
#include "nodes/master/default_vehicle_file.hpp"  // generated: the build's vehicle
#include "nodes/master/default_vehicle_text.hpp"  // generated: its file's text

namespace ugv::hostsim::scenario {

namespace {

using namespace json_reader;
namespace master = nodes::master;

VehicleTank read_tank(Reader r) {
  VehicleTank t;
  t.length_m = r.required_number("length_m", open_closed(0, 5));
  t.width_m = r.required_number("width_m", open_closed(0, 5));
  t.effective_track_m = r.required_number("effective_track_m", open_closed(0, 10));
  t.sprocket_radius_m = r.required_number("sprocket_radius_m", open_closed(0, 1));
  t.top_speed_mps = r.required_number("top_speed_mps", open_closed(0, 10));
  t.stall_duty = r.required_number("stall_duty", closed_open(0, 1));
  t.motor_lag_s = r.required_number("motor_lag_s", closed(0, 10));
  t.encoder_ticks_per_m = r.required_number("encoder_ticks_per_m", open_closed(0, 1e7));
  t.motor_current_full_a = r.required_number("motor_current_full_a", closed(0, 100));
  t.lrf_mount_forward_m = r.required_number("lrf_mount_forward_m", closed(-5, 5));
  t.gps_antenna_forward_m = r.required_number("gps_antenna_forward_m", closed(-5, 5));
  r.done();
  return t;
}

double read_param(Reader& r, const master::VehicleParamInfo& p) {
  if (p.kind == master::VehicleParamKind::Whole) {
    return static_cast<double>(
        r.required_integer(p.key, static_cast<int64_t>(p.lo), static_cast<int64_t>(p.hi)));
  }
  switch (p.bounds) {
    case master::VehicleParamBounds::OpenClosed: return r.required_number(p.key, open_closed(p.lo, p.hi));
    case master::VehicleParamBounds::Closed: return r.required_number(p.key, closed(p.lo, p.hi));
    case master::VehicleParamBounds::NonzeroClosed: {
      const double v = r.required_number(p.key, closed(p.lo, p.hi));
      if (v == 0.0) {
        r.fail(p.key, "must be in [" + number_text(p.lo) + ", " + number_text(p.hi) + "] and not 0, got 0");
      }
      return v;
    }
  }
  return 0.0;
}

// "master": one object per group of the list, every parameter required.
master::VehicleValues read_master(Reader r) {
  master::VehicleValues v{};
  std::vector<std::string> groups;
  for (const master::VehicleParamInfo& p : master::kVehicleParams) {
    if (std::find(groups.begin(), groups.end(), p.group) == groups.end()) groups.push_back(p.group);
  }
  for (const std::string& g : groups) {
    Reader gr = r.object(g.c_str());
    for (size_t i = 0; i < master::kVehicleParamCount; ++i) {
      if (g == master::kVehicleParams[i].group) v[i] = read_param(gr, master::kVehicleParams[i]);
    }
    gr.done();
  }
  r.done();
  return v;
}

}  // namespace

Vehicle parse_vehicle(std::string_view json_text, const std::string& label) {
  const std::string prefix = "vehicle " + label;
  const json root = parse_document(json_text, prefix);
  Reader r(root, "", prefix);
  Vehicle v;
  v.description = r.text("description", "");
  v.tank = read_tank(r.object("tank"));
  v.master = read_master(r.object("master"));
  r.done();
  return v;
}

Vehicle load_vehicle(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError("vehicle file not found: " + file.string());
  std::ostringstream text;
  text << in.rdbuf();
  Vehicle v = parse_vehicle(text.str(), file.filename().string());
  v.name = file.stem().string();
  v.file = file.string();
  return v;
}

Vehicle find_vehicle(const std::string& name_or_path, const std::filesystem::path& dir) {
  namespace built_in = nodes::master::default_vehicle_file;
  const std::filesystem::path given(name_or_path);
  if (std::filesystem::is_regular_file(given)) return load_vehicle(given);
  const std::filesystem::path named = dir / (name_or_path + ".json");
  const bool a_name = name_or_path.find('/') == std::string::npos;
  if (a_name && std::filesystem::is_regular_file(named)) return load_vehicle(named);
  if (name_or_path == built_in::kName) {
    Vehicle v = parse_vehicle(built_in::kText, std::string(built_in::kSource) + " (built in)");
    v.name = built_in::kName;
    v.file = built_in::kName;
    return v;
  }
  std::vector<std::string> known{built_in::kName};
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".json") known.push_back(e.path().stem().string());
  }
  std::sort(known.begin(), known.end());
  known.erase(std::unique(known.begin(), known.end()), known.end());
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  throw ScenarioError("vehicle file not found: " + name_or_path + " (nor " + named.string() + "; known: " +
                      (list.empty() ? "none" : list) + ")");
}

std::filesystem::path vehicles_dir() {
  if (const char* env = std::getenv("UGV_VEHICLES")) return env;
  if (std::filesystem::is_directory("vehicles")) return "vehicles";
  return std::filesystem::path(UGV_SOURCE_DIR) / "vehicles";
}


}  // namespace ugv::hostsim::scenario
