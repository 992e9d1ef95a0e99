#pragma once
// Campaigns: many random missions in simulation, to measure how often the
// vehicle gets through and how it fails.
//
// Random field (random_scenario): the base scenario's vehicle, sensors and site;
// a mission of 3–5 waypoints from the start, legs 3–7 m long turning by at most
// 120°; 3–8 cylinders of radius 0.1–0.3 m placed near the legs (0.2–0.8 along a
// leg, within ±1 m of it). A placement is refused, and drawn again, when the
// cylinder would leave less than vehicle width + 0.2 m of free space to another
// cylinder (so a passage always exists between any two), when it would come
// within reach of a waypoint's proximity circle (the vehicle must be able to
// get into every circle) or of the start. Everything follows from the seed:
// `ugv sim random:SEED` re-runs one field alone, with all its files.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hostsim/scenario/scenario.hpp"

namespace ugv::hostsim::sim {

scenario::Scenario random_scenario(const scenario::Scenario& base, uint64_t seed);

struct CampaignRun {
  uint64_t seed = 0;
  bool success = false;           // by the truth (SimResult::success)
  bool believed_success = false;  // by the master's belief
  bool collision = false;
  std::string outcome;
  int waypoints_reached = 0;       // as the master reported them
  int true_waypoints_reached = 0;  // by the truth
  double worst_miss_m = 0;         // the farthest the true vehicle stayed outside a circle
  int waypoint_count = 0;
  int obstacles = 0;
  double path_ratio = 0;  // path length / the straight legs' length
  double min_clearance_m = 0;
  double mission_time_s = 0;
  double sim_speed = 0;
};

struct CampaignOptions {
  int runs = 100;
  uint64_t seed = 1;  // run i uses seed + i
  int jobs = 1;       // worker processes
  std::function<void(int done, int total)> progress;
};

struct CampaignResult {
  std::vector<CampaignRun> runs;  // in seed order
  int successes = 0;              // by the truth
  int believed_successes = 0;     // by the master's belief
  int collisions = 0;
  int collisions_in_successful = 0;  // always 0: a collision fails the run
  double mean_path_ratio = 0;        // over the successful runs
  std::vector<uint64_t> failed_seeds;
  std::vector<uint64_t> closest_seeds;  // the successful runs nearest an obstacle
};

// Runs the campaign; with jobs > 1 in forked worker processes (the nodes are
// single instances per process). Throws std::runtime_error if a worker fails.
CampaignResult run_campaign(const scenario::Scenario& base, const CampaignOptions& options);

}  // namespace ugv::hostsim::sim
