#pragma once
// Scenario files (scenarios/*.json, schema in scenarios/SCHEMA.md): the world,
// the vehicle it names (vehicles/*.json), its sensors' error models and the
// mission of one simulated run.
//
// The loader is strict: an unknown key, a value of the wrong type or out of its
// range is an error naming the file and the key's JSON path, e.g.
//   scenario thesis-obstacle-1.json: /obstacles/0/radius_m: must be > 0, got -1
// so a typo never silently falls back to a default.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hostsim/scenario/scenario_error.hpp"
#include "hostsim/scenario/vehicle.hpp"
#include "hostsim/sensors/compass.hpp"
#include "hostsim/sensors/gps.hpp"
#include "hostsim/sensors/lrf.hpp"
#include "hostsim/world/geometry.hpp"
#include "hostsim/world/tank.hpp"

namespace ugv::hostsim::scenario {

struct Waypoint {
  double x_m;
  double y_m;
};

struct Mission {
  std::vector<Waypoint> waypoints;
  double proximity_m = 0.7;     // waypoint reached inside this circle (thesis §7.4)
  double vt_proximity_m = 0.4;  // virtual-target proximity circle
};

// An obstacle given to the PTEM in advance (thesis §7.5.1) instead of mapped.
struct PrefedObstacle {
  double x_m;
  double y_m;
  double radius_m;
  std::optional<double> sigma_m;  // absent: the master derives σ from the radius (docs/design.md §6)
};

// The threshold f_r is the vehicle's (its master's mapper.restricted_level).
struct Ptem {
  enum class Source { Mapped, Prefed };
  Source source = Source::Mapped;
  std::vector<PrefedObstacle> prefed;
};

struct Site {
  // A point on the UT Arlington campus (central campus, near the library mall).
  double origin_lat_deg = 32.7299;
  double origin_lon_deg = -97.1139;
  double altitude_m = 183.0;
  double geoid_separation_m = -26.0;
  double declination_deg = 4.4;  // magnetic variation, east positive (thesis §7.2.1)
  std::string start_utc = "2009-04-15T16:00:00Z";
};

struct Scenario {
  std::string name;  // the file's stem
  std::string description;
  uint64_t seed = 1;
  double time_limit_s = 600.0;
  msg::Pose start;
  Mission mission;
  Ptem ptem;
  world::Obstacles obstacles;
  // The vehicle the scenario names ("vehicle", default thesis-tank): its master's
  // parameters, and the tank as built, which the truth below is made of.
  Vehicle vehicle;
  bool vehicle_replaced = false;  // by use_vehicle (`--vehicle`): summary.json names it
  // The truth: the vehicle's tank with the scenario's slip and drift.
  world::TankParams tank;
  Site site;
  sensors::LrfParams lrf;          // mount_forward_m from the vehicle
  sensors::CompassParams compass;  // variation filled from the site
  sensors::GpsParams gps;          // altitude, geoid, variation and start time from the site, antenna from the vehicle
};

// Reads and checks a scenario file and the vehicle it names (looked up in
// vehicle_dir). Throws ScenarioError.
Scenario load_scenario(const std::filesystem::path& file, const std::filesystem::path& vehicle_dir = vehicles_dir());
// Checks JSON text; label names it in errors (normally the file name).
Scenario parse_scenario(std::string_view json_text, const std::string& label,
                        const std::filesystem::path& vehicle_dir = vehicles_dir());
// Another vehicle under the scenario (`--vehicle`): the truth's tank and sensor
// mounts and the master's parameters become v's; the scenario's slip and drift
// stay. Throws ScenarioError if something then touches the vehicle at the start.
void use_vehicle(Scenario& s, Vehicle v);
// A path as given if it names a file, else scenarios_dir/<name>.json.
// Throws ScenarioError listing the known scenarios when neither exists.
std::filesystem::path resolve_scenario(const std::string& name_or_path, const std::filesystem::path& scenarios_dir);

}  // namespace ugv::hostsim::scenario
