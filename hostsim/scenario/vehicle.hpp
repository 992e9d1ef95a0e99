#pragma once
// Vehicle files (vehicles/*.json, schema in vehicles/SCHEMA.md): the tank as it
// is (what the simulation's truth is made of: its geometry, sprockets, motors,
// encoders and where its sensors sit) and the parameters its master runs with
// (nodes/master/vehicle_params.hpp's list: calibration, inflation, gains). A
// scenario names its vehicle and adds its own error model (slip, drift).
//
// The reader is as strict as the scenario loader: every key is required, an
// unknown key, a value of the wrong type or out of its range is an error naming
// the file and the key's JSON path, e.g.
//   vehicle thesis-tank.json: /master/mapper/margin_m: is required (a number)
#include <filesystem>
#include <string>
#include <string_view>

#include "hostsim/scenario/scenario_error.hpp"
#include "nodes/master/vehicle_params.hpp"

namespace ugv::hostsim::scenario {

// The default vehicle of scenarios, `ugv node master` and the images.
inline constexpr const char* kDefaultVehicle = "thesis-tank";

// The tank as built: the truth of the simulation.
struct VehicleTank {
  double length_m = 0.0;
  double width_m = 0.0;
  double effective_track_m = 0.0;  // b_eff of the ground under the tracks
  double sprocket_radius_m = 0.0;
  double top_speed_mps = 0.0;  // sprocket surface speed at duty 1
  double stall_duty = 0.0;
  double motor_lag_s = 0.0;
  double encoder_ticks_per_m = 0.0;  // counts per metre of sprocket travel
  double motor_current_full_a = 0.0;
  double lrf_mount_forward_m = 0.0;
  double gps_antenna_forward_m = 0.0;
};

struct Vehicle {
  std::string name;  // the file's stem
  std::string file;  // the path it was read from
  std::string description;
  VehicleTank tank;
  nodes::master::VehicleValues master{};  // in the list's order
};

// Reads and checks a vehicle file. Throws ScenarioError.
Vehicle load_vehicle(const std::filesystem::path& file);
// Checks JSON text; label names it in errors (normally the file name).
Vehicle parse_vehicle(std::string_view json_text, const std::string& label);
// Where vehicle names are looked up: UGV_VEHICLES, else ./vehicles, else the
// source tree's vehicles/.
std::filesystem::path vehicles_dir();
// The vehicle of a path if it names a file, else of dir/<name>.json, else,
// for the build's vehicle (UGV_VEHICLE, default thesis-tank), the copy of its
// file built into the program (so a computer without the source tree has it;
// its `file` is then its name). Throws ScenarioError listing the known
// vehicles when there is none.
Vehicle find_vehicle(const std::string& name_or_path, const std::filesystem::path& dir = vehicles_dir());

}  // namespace ugv::hostsim::scenario
