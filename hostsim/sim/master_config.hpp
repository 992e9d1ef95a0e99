#pragma once
// The master node's configuration for a scenario's vehicle and mission: the
// calibration of the tank it drives (counts per metre, effective track, top
// speed), the laser's mount, the PTEM threshold, the site's NF origin, the
// waypoints, and a prefed map when the scenario gives one. `ugv sim` starts its
// master with it; `ugv node master --scenario` and `ugv replay` do the same, so
// a bench run and its replay drive the scenario's vehicle.
#include "hostsim/scenario/scenario.hpp"
#include "nodes/master/master_node.hpp"

namespace ugv::hostsim::sim {

// Throws std::runtime_error naming the scenario when the master cannot hold its
// mission (too many waypoints or prefed obstacles).
nodes::master::Config master_config(const scenario::Scenario& s);

}  // namespace ugv::hostsim::sim
