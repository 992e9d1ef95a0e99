#pragma once
// The master node's configuration: its vehicle's parameters (the vehicle file's
// master section: calibration, laser mount, PTEM threshold and inflation,
// gains) and its mission. `ugv sim` starts its master with the scenario's;
// `ugv node master` and `ugv replay` do the same, so a bench run and its replay
// drive the vehicle the simulation validated.
#include <filesystem>
#include <string>

#include "hostsim/scenario/scenario.hpp"
#include "hostsim/scenario/vehicle.hpp"
#include "nodes/master/master_node.hpp"

namespace ugv::hostsim::sim {

// The vehicle's master on Config's default mission (thesis Table 7.1 from the
// origin, the NF origin at the first RTK fix): `ugv node master` without a
// scenario.
nodes::master::Config master_config(const scenario::Vehicle& vehicle);

// The scenario's vehicle on the scenario's mission: waypoints, proximity
// circles, start, prefed map and the site's NF origin. Throws
// std::runtime_error naming the scenario when the master cannot hold its
// mission (too many waypoints or prefed obstacles).
nodes::master::Config master_config(const scenario::Scenario& s);

// What a master outside the simulation runs (`ugv node master`, `ugv replay`):
// the vehicle `vehicle_arg` names (a path or a name in vehicles/; empty: the
// scenario's, and thesis-tank without one) on the mission of the scenario
// `scenario_arg` names (a path or a name in scenarios_dir; empty: Config's
// default mission). Throws std::runtime_error naming the file at fault.
struct MasterSetup {
  nodes::master::Config config;
  std::string scenario_file;  // empty: the default mission
  std::string vehicle_file;
  std::string vehicle_name;
};
MasterSetup master_setup(const std::string& scenario_arg, const std::string& vehicle_arg,
                         const std::filesystem::path& scenarios_dir);

}  // namespace ugv::hostsim::sim
