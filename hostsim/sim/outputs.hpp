#pragma once
// What `ugv sim` (and later `ugv pil`, `ugv plant`) write for a run:
//   summary.json        the figures of the run (see summary_json)
//   can.log             every frame on the bus, can-utils candump format
//   samples.csv         the sampled run: true and estimated pose, VT, command,
//                       clearance, waypoint index, follower state
//   <node>.ticklog      each node's binary tick log (ugv log decode FILE)
//   trajectory.svg      obstacles, restricted areas of the final map, laser hits,
//                       vehicle and virtual-target paths, waypoints (north up)
//   heading.svg         commanded vs actual heading and speed over time
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "hostsim/sim/simulation.hpp"

namespace ugv::hostsim::sim {

nlohmann::json summary_json(const SimResult& r);
// A few lines for a human: outcome, waypoints, clearance, obstacles, bus, speed.
std::string human_summary(const SimResult& r);
// Writes every file above into dir (created if missing). Throws
// std::runtime_error naming the file that could not be written.
void write_outputs(const SimResult& r, const scenario::Scenario& s, const std::filesystem::path& dir);
// A digest of everything a run decides (tick logs without durations, CAN log,
// final pose), equal for runs of the same scenario and seed.
std::string behaviour_digest(const SimResult& r);

}  // namespace ugv::hostsim::sim
