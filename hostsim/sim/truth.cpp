#include "hostsim/sim/truth.hpp"

#include <algorithm>
#include <cmath>

namespace ugv::hostsim::sim {

WaypointJudge::WaypointJudge(const std::vector<scenario::Waypoint>& waypoints, double proximity_m)
    : proximity_m_(proximity_m) {
  for (size_t i = 0; i < waypoints.size(); ++i) {
    TrueWaypoint w;
    w.index = static_cast<int>(i);
    w.x_m = waypoints[i].x_m;
    w.y_m = waypoints[i].y_m;
    waypoints_.push_back(w);
  }
}

void WaypointJudge::observe(double t_s, double x_m, double y_m, int believed_index) {
  const int n = static_cast<int>(waypoints_.size());
  // Reached in order: several at once when their circles overlap.
  while (next_ < n) {
    TrueWaypoint& w = waypoints_[static_cast<size_t>(next_)];
    if (std::hypot(x_m - w.x_m, y_m - w.y_m) > proximity_m_) break;
    w.t_s = t_s;
    w.miss_m = 0.0;
    ++next_;
  }
  // The misses of those still due: the truth's next, and the master's up to the one it runs to.
  const int last = std::min(n - 1, std::max(next_, believed_index));
  for (int i = next_; i <= last; ++i) {
    TrueWaypoint& w = waypoints_[static_cast<size_t>(i)];
    const double miss = std::max(0.0, std::hypot(x_m - w.x_m, y_m - w.y_m) - proximity_m_);
    if (!w.miss_m || miss < *w.miss_m) w.miss_m = miss;
  }
}

double WaypointJudge::worst_miss_m() const {
  double worst = 0.0;
  for (const TrueWaypoint& w : waypoints_) worst = std::max(worst, w.miss_m.value_or(0.0));
  return worst;
}

}  // namespace ugv::hostsim::sim
