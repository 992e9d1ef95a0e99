#include "hostsim/sim/campaign.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hostsim/sim/simulation.hpp"
#include "hostsim/world/rng.hpp"
#include "msg/units.hpp"

namespace ugv::hostsim::sim {
namespace {

double legs_length(const scenario::Scenario& s) {
  double sum = 0, x = s.start.x_m, y = s.start.y_m;
  for (const auto& w : s.mission.waypoints) {
    sum += std::hypot(w.x_m - x, w.y_m - y);
    x = w.x_m;
    y = w.y_m;
  }
  return sum;
}

CampaignRun run_one(const scenario::Scenario& base, uint64_t seed) {
  const scenario::Scenario s = random_scenario(base, seed);
  SimOptions o;
  o.keep_can_log = false;
  o.keep_laser_hits = false;
  o.keep_contours = false;
  o.sample_period_s = 1.0;
  const SimResult r = run(s, o);
  CampaignRun c;
  c.seed = seed;
  c.success = r.success;
  c.believed_success = r.believed_success;
  c.collision = r.collision;
  c.outcome = r.outcome;
  c.waypoints_reached = static_cast<int>(r.waypoints_reached.size());
  for (const TrueWaypoint& w : r.true_waypoints) {
    c.true_waypoints_reached += w.t_s ? 1 : 0;
    c.worst_miss_m = std::max(c.worst_miss_m, w.miss_m.value_or(0.0));
  }
  c.waypoint_count = r.waypoint_count;
  c.obstacles = static_cast<int>(s.obstacles.cylinders.size());
  c.path_ratio = r.path_length_m / legs_length(s);
  c.min_clearance_m = r.min_clearance_m;
  c.mission_time_s = r.mission_time_s;
  c.sim_speed = r.sim_speed;
  return c;
}

// One run as a line between processes.
const char* outcome_word(const CampaignRun& c) {
  if (c.outcome == "mission complete") return "complete";
  if (c.outcome == "waypoint missed") return "missed";
  return c.collision ? "collision" : "time_limit";
}

std::string encode(const CampaignRun& c) {
  char line[320];
  std::snprintf(line, sizeof line, "%llu %d %d %d %d %d %d %d %.17g %.17g %.17g %.17g %.17g %s\n",
                static_cast<unsigned long long>(c.seed), c.success ? 1 : 0, c.believed_success ? 1 : 0,
                c.collision ? 1 : 0, c.waypoints_reached, c.true_waypoints_reached, c.waypoint_count, c.obstacles,
                c.path_ratio, c.min_clearance_m, c.mission_time_s, c.sim_speed, c.worst_miss_m, outcome_word(c));
  return line;
}

bool decode(const char* line, CampaignRun& c) {
  unsigned long long seed = 0;
  int ok = 0, believed = 0, col = 0;
  char outcome[32] = {};
  if (std::sscanf(line, "%llu %d %d %d %d %d %d %d %lf %lf %lf %lf %lf %31s", &seed, &ok, &believed, &col,
                  &c.waypoints_reached, &c.true_waypoints_reached, &c.waypoint_count, &c.obstacles, &c.path_ratio,
                  &c.min_clearance_m, &c.mission_time_s, &c.sim_speed, &c.worst_miss_m, outcome) != 14) {
    return false;
  }
  c.seed = seed;
  c.success = ok != 0;
  c.believed_success = believed != 0;
  c.collision = col != 0;
  const std::string o = outcome;
  c.outcome = o == "complete"    ? "mission complete"
              : o == "missed"    ? "waypoint missed"
              : o == "collision" ? "collision"
                                 : "time limit";
  return true;
}

}  // namespace

scenario::Scenario random_scenario(const scenario::Scenario& base, uint64_t seed) {
  scenario::Scenario s = base;
  s.name = "random:" + std::to_string(seed);
  s.description = "random field (hostsim/sim/campaign.hpp)";
  s.seed = seed;
  s.ptem = scenario::Ptem{};
  s.obstacles = world::Obstacles{};
  s.start = msg::Pose{};
  world::Rng rng = world::Rng::stream(seed, "campaign");

  s.mission.waypoints.clear();
  const int n_wp = 3 + static_cast<int>(rng.uniform() * 3.0);  // 3..5
  double x = 0, y = 0, bearing = rng.uniform(-msg::kPi, msg::kPi);
  for (int i = 0; i < n_wp; ++i) {
    if (i > 0) bearing += rng.uniform(-2.0 * msg::kPi / 3.0, 2.0 * msg::kPi / 3.0);
    const double len = rng.uniform(3.0, 7.0);
    x += len * std::cos(bearing);
    y += len * std::sin(bearing);
    s.mission.waypoints.push_back({x, y});
  }
  s.start.heading_rad = std::atan2(s.mission.waypoints[0].y_m, s.mission.waypoints[0].x_m);

  const double vehicle_w = base.tank.width_m;
  const double vehicle_r = std::hypot(0.5 * base.tank.length_m, 0.5 * base.tank.width_m);
  const int n_obs = 3 + static_cast<int>(rng.uniform() * 6.0);  // 3..8
  for (int placed = 0, tries = 0; placed < n_obs && tries < 1000; ++tries) {
    const size_t leg = static_cast<size_t>(rng.uniform() * s.mission.waypoints.size());
    const double ax = leg == 0 ? 0.0 : s.mission.waypoints[leg - 1].x_m;
    const double ay = leg == 0 ? 0.0 : s.mission.waypoints[leg - 1].y_m;
    const double bx = s.mission.waypoints[leg].x_m, by = s.mission.waypoints[leg].y_m;
    const double f = rng.uniform(0.2, 0.8), off = rng.uniform(-1.0, 1.0);
    const double len = std::hypot(bx - ax, by - ay);
    const double cx = ax + f * (bx - ax) - off * (by - ay) / len;
    const double cy = ay + f * (by - ay) + off * (bx - ax) / len;
    const double r = rng.uniform(0.1, 0.3);
    bool ok = std::hypot(cx, cy) > r + vehicle_r + 0.5;
    for (const auto& w : s.mission.waypoints) {
      ok = ok && std::hypot(cx - w.x_m, cy - w.y_m) > r + s.mission.proximity_m + vehicle_r + 0.3;
    }
    for (const world::Circle& c : s.obstacles.cylinders) {
      const double gap = std::hypot(cx - c.centre_m.x(), cy - c.centre_m.y()) - r - c.radius_m;
      ok = ok && gap >= vehicle_w + 0.2;
    }
    if (!ok) continue;
    s.obstacles.cylinders.push_back(world::Circle{world::Vector2d(cx, cy), r});
    ++placed;
  }
  // Long enough for the mission at a third of top speed, with room for detours.
  s.time_limit_s = 60.0 + 3.0 * legs_length(s) / (base.tank.top_speed_mps / 3.0);
  return s;
}

CampaignResult run_campaign(const scenario::Scenario& base, const CampaignOptions& options) {
  const int total = std::max(0, options.runs);
  const int jobs = std::max(1, std::min(options.jobs, total));
  std::vector<CampaignRun> runs(static_cast<size_t>(total));
  int done = 0;
  if (jobs == 1) {
    for (int i = 0; i < total; ++i) {
      runs[static_cast<size_t>(i)] = run_one(base, options.seed + static_cast<uint64_t>(i));
      if (options.progress) options.progress(++done, total);
    }
  } else {
    struct Worker {
      pid_t pid;
      FILE* in;
    };
    std::vector<Worker> workers;
    for (int w = 0; w < jobs; ++w) {
      int fds[2];
      if (pipe(fds) != 0) throw std::runtime_error("campaign: pipe failed");
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("campaign: fork failed");
      if (pid == 0) {
        close(fds[0]);
        FILE* out = fdopen(fds[1], "w");
        for (int i = w; i < total; i += jobs) {
          const std::string line = encode(run_one(base, options.seed + static_cast<uint64_t>(i)));
          std::fputs(line.c_str(), out);
          std::fflush(out);
        }
        std::fclose(out);
        _exit(0);
      }
      close(fds[1]);
      workers.push_back({pid, fdopen(fds[0], "r")});
    }
    // Lines arrive in each worker's order; read them round robin as they come.
    std::vector<int> next(static_cast<size_t>(jobs));
    for (int w = 0; w < jobs; ++w) next[static_cast<size_t>(w)] = w;
    bool failed = false;
    for (bool any = true; any;) {
      any = false;
      for (int w = 0; w < jobs; ++w) {
        int& i = next[static_cast<size_t>(w)];
        if (i >= total) continue;
        char line[320];
        if (std::fgets(line, sizeof line, workers[static_cast<size_t>(w)].in) == nullptr ||
            !decode(line, runs[static_cast<size_t>(i)])) {
          failed = true;
          i = total;
          continue;
        }
        i += jobs;
        any = true;
        if (options.progress) options.progress(++done, total);
      }
    }
    for (Worker& wk : workers) {
      std::fclose(wk.in);
      int status = 0;
      waitpid(wk.pid, &status, 0);
      failed = failed || !WIFEXITED(status) || WEXITSTATUS(status) != 0;
    }
    if (failed) throw std::runtime_error("campaign: a worker process failed");
  }

  CampaignResult r;
  r.runs = runs;
  double ratio_sum = 0;
  for (const CampaignRun& c : runs) {
    if (c.success) {
      ++r.successes;
      ratio_sum += c.path_ratio;
    } else {
      r.failed_seeds.push_back(c.seed);
    }
    if (c.believed_success) ++r.believed_successes;
    if (c.collision) ++r.collisions;
    if (c.collision && c.success) ++r.collisions_in_successful;
  }
  r.mean_path_ratio = r.successes == 0 ? 0.0 : ratio_sum / r.successes;
  std::vector<CampaignRun> ok;
  for (const CampaignRun& c : runs) {
    if (c.success && c.obstacles > 0) ok.push_back(c);
  }
  std::sort(ok.begin(), ok.end(), [](const CampaignRun& a, const CampaignRun& b) {
    return a.min_clearance_m < b.min_clearance_m;
  });
  for (size_t i = 0; i < ok.size() && i < 5; ++i) r.closest_seeds.push_back(ok[i].seed);
  return r;
}

}  // namespace ugv::hostsim::sim
