#pragma once
// Whether the mission was done, by the truth: a waypoint is reached when the
// world's vehicle (not the pose the master believes) is inside its proximity
// circle, and only after the one before it was reached — the mission's order.
// The master's belief can be off by its navigation error (a GPS bias, a late
// or wandering compass, a miscalibrated encoder), and then it "reaches" a
// waypoint metres from where the vehicle is.
//
// Each waypoint also gets its miss distance: how far outside the circle the
// true vehicle stayed at its closest, 0 once reached. It is taken while the
// waypoint was the next one, for the truth (the one before it was truly
// reached) or for the master (it was running to it or beyond), and not before:
// a mission may pass a later waypoint's place early, as the thesis's return to
// the start passes it when it leaves.
#include <optional>
#include <vector>

#include "hostsim/scenario/scenario.hpp"

namespace ugv::hostsim::sim {

struct TrueWaypoint {
  int index = 0;
  double x_m = 0, y_m = 0;
  std::optional<double> t_s;  // when the true vehicle entered the circle (in order); none: never
  // Closest approach outside the circle, 0 when reached; none: it was never
  // the next one (the run ended before).
  std::optional<double> miss_m;
};

class WaypointJudge {
 public:
  WaypointJudge(const std::vector<scenario::Waypoint>& waypoints, double proximity_m);

  // The true position at t_s, and the index of the waypoint the master runs to
  // (the count of waypoints once it believes the last reached).
  void observe(double t_s, double x_m, double y_m, int believed_index);

  const std::vector<TrueWaypoint>& waypoints() const { return waypoints_; }
  int reached() const { return next_; }
  bool all_reached() const { return next_ == static_cast<int>(waypoints_.size()); }
  double worst_miss_m() const;  // over the waypoints that have a miss distance

 private:
  double proximity_m_;
  std::vector<TrueWaypoint> waypoints_;
  int next_ = 0;  // the first waypoint the truth has not reached
};

}  // namespace ugv::hostsim::sim
