#include "hostsim/sim/master_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "machines/ptem/ptem.hpp"

namespace ugv::hostsim::sim {

namespace master = ugv::nodes::master;

master::Config master_config(const scenario::Scenario& s) {
  master::Config c;
  const world::TankParams& t = s.tank;
  // A calibrated vehicle: counts per metre of ground travel (the slip measured
  // on a known distance), b_eff from turning in place against the compass.
  c.dead_reckoning.left_counts_per_m = t.encoder_ticks_per_m / (1.0 - t.slip_left);
  c.dead_reckoning.right_counts_per_m = t.encoder_ticks_per_m / (1.0 - t.slip_right);
  c.dead_reckoning.track_width_m = t.effective_track_m;
  c.controller.wheel_radius_m = t.sprocket_radius_m;
  c.controller.track_width_m = t.effective_track_m;
  c.controller.omega_max_radps = t.top_speed_mps / t.sprocket_radius_m;
  c.controller.max_speed_mps = t.top_speed_mps;
  c.pwm.omega_max_radps = c.controller.omega_max_radps;
  c.mapper.transform.mount_x_fwd_m = s.lrf.mount_forward_m;
  // Guidance treats the vehicle as a point, so obstacles grow by the radius of
  // the circle around the hull (its corners sweep that when it turns), not by
  // its half-width alone.
  c.mapper.vehicle_half_width_m = std::hypot(0.5 * t.length_m, 0.5 * t.width_m);
  c.mapper.restricted_level = s.ptem.threshold;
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
        // vehicle's half-width and margin, so give it the radius that yields it.
        r = ptem::boundary_radius_m(*o.sigma_m * *o.sigma_m, s.ptem.threshold) - grow;
      }
      c.prefed[i] = master::PrefedObstacle{o.x_m, o.y_m, r};
    }
  }
  return c;
}

}  // namespace ugv::hostsim::sim
