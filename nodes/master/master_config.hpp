#pragma once
// The master node's configuration: the vehicle's calibration, the parameters of
// its machines, and the mission (waypoints, start, prefed map).
#include <cstdint>

#include <Eigen/Core>

#include "machines/controller/tank_controller.hpp"
#include "machines/dead_reckoning/dead_reckoning.hpp"
#include "machines/dead_reckoning/gps_aiding.hpp"
#include "machines/guidance/follower.hpp"
#include "machines/guidance/virtual_target.hpp"
#include "machines/guidance/waypoints.hpp"
#include "machines/mapper/mapper.hpp"
#include "machines/pwm/pwm_out.hpp"
#include "nodes/master/gps_input.hpp"

namespace ugv::nodes::master {

inline constexpr uint8_t kMaxPrefed = 8;

// An obstacle given to the PTEM in advance (thesis §7.5.1) instead of mapped.
struct PrefedObstacle {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
};

// GPS aiding for the master. An RTK fix of a moving rover wanders (thesis
// §7.2.2: 10–15 cm, correlated over seconds), so each fix pulls the position
// only a little: at 10 Hz the position follows the GPS with a time constant of
// about 10 s (RTK fixed) and 40 s (float), averaging the wander while encoders
// and compass carry the short term. Measured in simulation: mean pose error
// 8 cm against 13 cm with the machine's own defaults (gain 0.2), over eight seeds.
constexpr dead_reckoning::GpsAidingParams master_gps_aiding() {
  dead_reckoning::GpsAidingParams p{};
  p.gain_rtk_fixed = 0.01;
  p.gain_rtk_float = 0.0025;
  p.gain_dgps = 0.0005;
  return p;
}

// Going round a cluster of restricted areas takes the vehicle away from its
// waypoint for longer than the follower's default 20 s of no progress: 40 s
// and four side switches before it reports Trapped. Measured with `ugv sim
// --campaign random --runs 40`: 33 of 40 against 31 of 40 with the defaults.
constexpr guidance::FollowerParams master_follower() {
  guidance::FollowerParams p{};
  p.stall_time_s = 40.0;
  p.max_side_switches = 4;
  return p;
}

struct Config {
  dead_reckoning::DeadReckoningParams dead_reckoning{};
  dead_reckoning::GpsAidingParams gps_aiding = master_gps_aiding();
  GpsInputConfig gps{};
  mapper::MapperConfig mapper{};
  guidance::WaypointsParams waypoints{};
  guidance::VirtualTargetParams virtual_target{};
  guidance::FollowerParams follower = master_follower();
  controller::TankControllerParams controller{};
  pwm::PwmOutParams pwm{};
  // The mission, NF metres (thesis Table 7.1 by default).
  Eigen::Vector2d mission[guidance::Waypoints::kCapacity] = {
      {2.0, 2.0}, {4.0, 8.0}, {2.0, 10.0}, {0.0, 5.0}, {2.0, 2.0}};
  uint8_t mission_count = 5;
  double start_x_m = 0.0;
  double start_y_m = 0.0;
  double start_heading_rad = 0.0;
  // Guidance steers by these instead of the mapped obstacles when use_prefed.
  bool use_prefed = false;
  PrefedObstacle prefed[kMaxPrefed] = {};
  uint8_t prefed_count = 0;
};

}  // namespace ugv::nodes::master
