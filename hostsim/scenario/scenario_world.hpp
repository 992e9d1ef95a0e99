#pragma once
// A scenario made real: the world (tank among the obstacles) and the three
// sensors, each with its own noise stream derived from the scenario seed
// (stream names "lrf", "lrf.fault", "compass", "gps").
//
// The sensors sample the world's history, so poll them after the world has
// stepped to the time you poll at, at least every second or so (the world
// keeps 2 s).
#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sensors/compass.hpp"
#include "hostsim/sensors/geo_mapping.hpp"
#include "hostsim/sensors/gps.hpp"
#include "hostsim/sensors/lrf.hpp"
#include "hostsim/world/world.hpp"

namespace ugv::hostsim::scenario {

class ScenarioWorld {
 public:
  explicit ScenarioWorld(const Scenario& s);
  ScenarioWorld(const ScenarioWorld&) = delete;
  ScenarioWorld& operator=(const ScenarioWorld&) = delete;

  world::World world;
  sensors::LocalFrameMapping geo;  // the vehicle's own NF, run backwards
  sensors::Urg04lx lrf;
  sensors::Compass compass;
  sensors::Gps gps;
};

}  // namespace ugv::hostsim::scenario
