#include "hostsim/scenario/scenario_world.hpp"

namespace ugv::hostsim::scenario {

ScenarioWorld::ScenarioWorld(const Scenario& s)
    : world(s.tank, s.start, s.obstacles),
      geo(s.site.origin_lat_deg, s.site.origin_lon_deg),
      lrf(s.lrf, world, world::Rng::stream(s.seed, "lrf"), world::Rng::stream(s.seed, "lrf.fault")),
      compass(s.compass, world, world::Rng::stream(s.seed, "compass")),
      gps(s.gps, world, geo, world::Rng::stream(s.seed, "gps")) {}

}  // namespace ugv::hostsim::scenario
