#pragma once
// Scenario files (scenarios/*.json, schema in scenarios/SCHEMA.md): the world,
// the vehicle, its sensors and the mission of one simulated run.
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

#include "hostsim/sensors/compass.hpp"
#include "hostsim/sensors/gps.hpp"
#include "hostsim/sensors/lrf.hpp"
#include "hostsim/world/geometry.hpp"
#include "hostsim/world/tank.hpp"

namespace ugv::hostsim::scenario {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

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

struct Ptem {
  enum class Source { Mapped, Prefed };
  Source source = Source::Mapped;
  double threshold = 0.01;  // f_r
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
  world::TankParams tank;
  Site site;
  sensors::LrfParams lrf;
  sensors::CompassParams compass;  // variation filled from the site
  sensors::GpsParams gps;          // altitude, geoid, variation and start time filled from the site
};

// Reads and checks a scenario file. Throws ScenarioError.
Scenario load_scenario(const std::filesystem::path& file);
// Checks JSON text; label names it in errors (normally the file name).
Scenario parse_scenario(std::string_view json_text, const std::string& label);
// A path as given if it names a file, else scenarios_dir/<name>.json.
// Throws ScenarioError listing the known scenarios when neither exists.
std::filesystem::path resolve_scenario(const std::string& name_or_path, const std::filesystem::path& scenarios_dir);

}  // namespace ugv::hostsim::scenario
