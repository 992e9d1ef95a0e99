#include "hostsim/sim/master_config.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "machines/ptem/ptem.hpp"
#include "nodes/master/vehicle_params.hpp"

namespace ugv::hostsim::sim {

namespace master = ugv::nodes::master;

master::Config master_config(const scenario::Vehicle& vehicle) {
  master::Config c;
  // The reader checked every value against the list's ranges and whole fields.
  if (!master::apply_vehicle(c, vehicle.master)) {
    throw std::runtime_error("vehicle " + vehicle.name + ": a whole-number parameter out of its field's range");
  }
  return c;
}

master::Config master_config(const scenario::Scenario& s) {
  master::Config c = master_config(s.vehicle);
  // NF is the site's frame: the RTK base is surveyed in.
  c.gps.origin_given = true;
  c.gps.origin_lat_deg = s.site.origin_lat_deg;
  c.gps.origin_lon_deg = s.site.origin_lon_deg;
  if (s.mission.waypoints.size() > guidance::Waypoints::kCapacity) {
    throw std::runtime_error("scenario " + s.name + ": the master holds at most " +
                             std::to_string(guidance::Waypoints::kCapacity) + " waypoints");
  }
  c.mission_count = static_cast<uint8_t>(s.mission.waypoints.size());
  for (size_t i = 0; i < s.mission.waypoints.size(); ++i) {
    c.mission[i] = Eigen::Vector2d(s.mission.waypoints[i].x_m, s.mission.waypoints[i].y_m);
  }
  c.waypoints.proximity_m = s.mission.proximity_m;
  c.follower.vt_proximity_m = s.mission.vt_proximity_m;
  c.start_x_m = s.start.x_m;
  c.start_y_m = s.start.y_m;
  c.start_heading_rad = s.start.heading_rad;
  if (s.ptem.source == scenario::Ptem::Source::Prefed) {
    if (s.ptem.prefed.size() > master::kMaxPrefed) {
      throw std::runtime_error("scenario " + s.name + ": at most " + std::to_string(master::kMaxPrefed) +
                               " prefed obstacles");
    }
    c.use_prefed = true;
    c.prefed_count = static_cast<uint8_t>(s.ptem.prefed.size());
    const double grow = c.mapper.vehicle_half_width_m + c.mapper.margin_m;
    for (size_t i = 0; i < s.ptem.prefed.size(); ++i) {
      const scenario::PrefedObstacle& o = s.ptem.prefed[i];
      double r = o.radius_m;
      if (o.sigma_m) {
        // A given σ fixes the boundary; the master grows every radius by the
        // vehicle's radius and margin, so give it the radius that yields it.
        r = ptem::boundary_radius_m(*o.sigma_m * *o.sigma_m, c.mapper.restricted_level) - grow;
      }
      c.prefed[i] = master::PrefedObstacle{o.x_m, o.y_m, r};
    }
  }
  return c;
}

MasterSetup master_setup(const std::string& scenario_arg, const std::string& vehicle_arg,
                         const std::filesystem::path& scenarios_dir) {
  MasterSetup m;
  std::optional<scenario::Vehicle> vehicle;
  if (!vehicle_arg.empty()) vehicle = scenario::find_vehicle(vehicle_arg);
  if (scenario_arg.empty()) {
    if (!vehicle) vehicle = scenario::find_vehicle(scenario::kDefaultVehicle);
    m.config = master_config(*vehicle);
  } else {
    const auto path = scenario::resolve_scenario(scenario_arg, scenarios_dir);
    scenario::Scenario s = scenario::load_scenario(path);
    if (vehicle) scenario::use_vehicle(s, *vehicle);
    m.config = master_config(s);
    m.scenario_file = path.string();
    vehicle = s.vehicle;
  }
  m.vehicle_file = vehicle->file;
  m.vehicle_name = vehicle->name;
  return m;
}

}  // namespace ugv::hostsim::sim
