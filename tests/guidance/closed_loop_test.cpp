// Guidance and control in a closed loop: waypoints → virtual target → follower
// (nav slot, 10 Hz) → tank controller → PWM (control slot, 50 Hz) → a small
// tank: the PWM duties back to track speeds through the thesis table (Table 6.1,
// forward minus back), a first-order motor lag, and the kinematics of docs/design.md
// §4 (θ̇ = (v_left − v_right)/b, Ẋ = v cos θ, Ẏ = v sin θ), integrated at the 1 kHz
// base tick. Dead reckoning is perfect (the pose is the tank's, at 100 Hz), the
// laser "arrives" at 10 Hz; slots cross through RateTransition as on the node.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "machines/controller/tank_controller.hpp"
#include "machines/guidance/follower.hpp"
#include "machines/guidance/virtual_target.hpp"
#include "machines/guidance/waypoints.hpp"
#include "machines/pwm/pwm_out.hpp"
#include "tests/guidance/gaussian_field.hpp"
#include "msg/units.hpp"

using namespace ugv;
using guidance::FollowerState;
using msg::Pose;
using guidance::test::GaussianField;
using guidance::test::kFr;
using guidance::test::kSigma;

namespace {

struct Loop {
  rt::Out<msg::Pose> pose;  // dead reckoning (10 ms) to nav and control
  rt::Out<msg::SensorStamps> sensors;
  GaussianField field{kFr};
  guidance::Waypoints wp;
  guidance::VirtualTarget vt;
  guidance::Follower follower;
  controller::TankController ctl;
  pwm::PwmOut pwm_out;

  // The tank.
  Eigen::Vector2d p{0.0, 0.0};
  double theta = 0.0;
  double v_left = 0.0, v_right = 0.0;  // track speeds, m/s
  uint32_t tick = 0;
  bool laser_alive = true;

  // What happened, one entry per nav release.
  struct Sample {
    uint32_t tick;
    Eigen::Vector2d p, vt;
    double f;
    Eigen::Vector2d grad;
    double heading;      // the vehicle's
    double cmd_heading;  // the follower's
    FollowerState state;
    int8_t side;
    uint8_t index;
    bool vt_waiting;
  };
  std::vector<Sample> log;

  Loop(const Eigen::Vector2d* points, uint8_t n, Eigen::Vector2d start = {0, 0}, double heading = 0.0)
      : p(start), theta(heading) {
    wp.pose.bind(pose);
    vt.waypoints.bind(wp.status_out);
    vt.pose.bind(pose);
    follower.pose.bind(pose);
    follower.waypoints.bind(wp.status_out);
    follower.vt.bind(vt.status_out);
    follower.field.bind(field);
    ctl.command.bind(follower.command_out, 100);  // nav (100 ms) to control (20 ms): unit delay
    ctl.pose.bind(pose);
    ctl.sensors.bind(sensors);
    pwm_out.wheels.bind(ctl.wheels_out);
    EXPECT_TRUE(wp.load(points, n));
  }

  void one_tick() {
    // The tank moves through the millisecond before this tick.
    const controller::TankControllerParams& cp = ctl.params();
    const msg::PwmDuty& d = pwm_out.duty();
    const double w_left = pwm::table_omega_from_duty(d.duty[msg::kLeftForward], cp.omega_max_radps) -
                          pwm::table_omega_from_duty(d.duty[msg::kLeftBack], cp.omega_max_radps);
    const double w_right = pwm::table_omega_from_duty(d.duty[msg::kRightForward], cp.omega_max_radps) -
                           pwm::table_omega_from_duty(d.duty[msg::kRightBack], cp.omega_max_radps);
    const double dt = 1e-3, tau = 0.08;
    v_left += (w_left * cp.wheel_radius_m - v_left) * dt / tau;
    v_right += (w_right * cp.wheel_radius_m - v_right) * dt / tau;
    const double v = 0.5 * (v_left + v_right);
    theta += (v_left - v_right) / cp.track_width_m * dt;
    p += v * dt * Eigen::Vector2d(std::cos(theta), std::sin(theta));

    // The node, slots fastest first.
    if (tick % 100 == 0 && laser_alive) sensors.write(tick, msg::SensorStamps{tick, true});
    if (tick % 10 == 0) {
      msg::Pose pose{};
      pose.x_m = p.x();
      pose.y_m = p.y();
      pose.heading_rad = msg::wrap_pi(theta);
      pose.speed_mps = v;
      pose.stamp_tick = tick;
      pose.valid = true;
      this->pose.write(tick, pose);
    }
    if (tick % 20 == 0) {
      ctl.release(rt::Release{tick, 20, 2});
      pwm_out.release(rt::Release{tick, 20, 2});
    }
    if (tick % 100 == 0) {
      wp.release(rt::Release{tick, 100, 3});
      vt.release(rt::Release{tick, 100, 3});
      follower.release(rt::Release{tick, 100, 3});
      log.push_back(Sample{tick, p, vt.position(), field.value(p), field.gradient(p), msg::wrap_pi(theta),
                           follower.command().heading_rad, follower.state(), follower.skirt_side(),
                           wp.status().index, vt.status().waiting});
    }
    ++tick;
  }

  // Runs until `done` holds (checked every tick) or `seconds` have passed;
  // returns whether `done` held.
  template <class Done>
  bool run(double seconds, Done done) {
    const uint32_t end = tick + static_cast<uint32_t>(seconds * 1000.0);
    while (tick < end) {
      one_tick();
      if (done()) return true;
    }
    return false;
  }
  bool run_to_stop(double seconds) {
    return run(seconds, [this] { return wp.status().stop; });
  }
  double max_exposure() const {
    double m = 0.0;
    for (const Sample& s : log) m = s.f > m ? s.f : m;
    return m;
  }
  // Y of the path where it crosses X = x (first crossing), NaN if never.
  double y_at_x(double x) const {
    for (size_t i = 1; i < log.size(); ++i) {
      const double a = log[i - 1].p.x() - x, b = log[i].p.x() - x;
      if (a <= 0.0 && b > 0.0) return log[i - 1].p.y() + (log[i].p.y() - log[i - 1].p.y()) * (-a) / (b - a);
    }
    return std::nan("");
  }
  int entries_into(FollowerState s) const {
    int n = 0;
    for (size_t i = 1; i < log.size(); ++i) n += log[i].state == s && log[i - 1].state != s;
    return n;
  }
  // One line of measured figures per run (read by people, not by the tests).
  void summary(const char* name) const {
    std::printf("[loop] %-28s t=%6.1f s  max f/f_r=%.3g  skirt entries=%d  side switches=%u  traps=%u\n", name,
                tick / 1000.0, max_exposure() / kFr, entries_into(FollowerState::Skirt),
                static_cast<unsigned>(follower.side_switches()), static_cast<unsigned>(follower.traps()));
  }
  void dump(const char* name) const {
    std::printf("trajectory %s (t, X, Y, state, side, f/f_r)\n", name);
    for (size_t i = 0; i < log.size(); i += 10) {
      std::printf("  %6.1f %7.3f %7.3f %d %+d %.3g\n", log[i].tick / 1000.0, log[i].p.x(), log[i].p.y(),
                  static_cast<int>(log[i].state), log[i].side, log[i].f / kFr);
    }
  }
};

double distance_to_line(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d u = (b - a).normalized();
  const Eigen::Vector2d d = p - a;
  return std::fabs(d.x() * u.y() - d.y() * u.x());
}

}  // namespace

TEST(GuidanceLoop, DirectPursuitWithNothingInTheWayReachesTheTarget) {
  const Eigen::Vector2d goal[1] = {{4.0, 3.0}};
  Loop loop(goal, 1);
  ASSERT_TRUE(loop.run_to_stop(60.0)) << "no stop within 60 s";
  // 5 m at ~0.3 m/s, plus the turn from north to 36.9°.
  EXPECT_LT(loop.tick, 25000u);
  EXPECT_LE((loop.p - goal[0]).norm(), 0.7 + 0.01);
  double worst = 0.0;
  for (const auto& s : loop.log) {
    EXPECT_TRUE(s.state == FollowerState::Hold || s.state == FollowerState::Pursue ||
                s.state == FollowerState::Stopped);
    worst = std::fmax(worst, distance_to_line(s.p, Eigen::Vector2d(0, 0), goal[0]));
  }
  EXPECT_LT(worst, 0.2) << "strayed from the straight course";
  loop.summary("direct pursuit");
  if (HasFailure()) loop.dump("direct");
}

TEST(GuidanceLoop, ARestrictedAreaAcrossTheCourseIsSkirtedOnTheSideNearerTheVt) {
  // An obstacle 0.15 m east of the course north (then west): the VT, running up
  // the course, bears west of the obstacle's centre (then east), so the pass is
  // on the west (east): the cross-track Y − Y_obstacle abeam of it is negative
  // (positive), and at least the restricted radius.
  for (int mirror = -1; mirror <= 1; mirror += 2) {
    const Eigen::Vector2d goal[1] = {{6.0, 0.0}};
    Loop loop(goal, 1);
    const Eigen::Vector2d obstacle(3.0, -0.15 * mirror);
    loop.field.add(obstacle, kSigma);
    ASSERT_TRUE(loop.run_to_stop(90.0)) << "mirror " << mirror;
    const double cross = loop.y_at_x(obstacle.x()) - obstacle.y();
    EXPECT_EQ(cross > 0.0 ? 1 : -1, mirror) << "passed on the wrong side";
    EXPECT_GT(std::fabs(cross), GaussianField::boundary_radius(kSigma, kFr));
    EXPECT_LT(loop.max_exposure(), kFr) << "entered the restricted area";
    EXPECT_GE(loop.entries_into(FollowerState::Skirt), 1);
    EXPECT_LE(loop.entries_into(FollowerState::Skirt), 2) << "Pursue/Skirt chatter";
    EXPECT_EQ(loop.follower.side_switches(), 0u);
    EXPECT_LE((loop.p - goal[0]).norm(), 0.71);
    loop.summary("skirt (mirror)");
    if (HasFailure()) loop.dump("skirt");
  }
}

TEST(GuidanceLoop, AnObstacleOnTheCourseIsSkirtedTowardsAnOffsetVt) {
  // The obstacle sits on the X axis; the waypoint is 0.8 m east of it at 6 m, so
  // the VT bears east of the obstacle: the pass is on the east.
  const Eigen::Vector2d goal[1] = {{6.0, 0.8}};
  Loop loop(goal, 1);
  loop.field.add(Eigen::Vector2d(3.0, 0.0), kSigma);
  ASSERT_TRUE(loop.run_to_stop(90.0));
  EXPECT_GT(loop.y_at_x(3.0), GaussianField::boundary_radius(kSigma, kFr));
  EXPECT_LT(loop.max_exposure(), kFr);
  EXPECT_GE(loop.entries_into(FollowerState::Skirt), 1);
  loop.summary("skirt towards offset VT");
  if (HasFailure()) loop.dump("offset vt");
}

TEST(GuidanceLoop, StartingInsideARestrictedAreaLeadsOutAlongMinusGradient) {
  // The vehicle starts 0.11 m from an obstacle's centre, facing it, with the
  // waypoint beyond it. −∇f of one Gaussian points from the centre through the
  // vehicle: at the start atan2(−0.05, −0.1) = −153.4°. The tank turns on the
  // spot towards it, then drives out down the gradient, then round to the goal.
  const Eigen::Vector2d mu(0.1, 0.05);
  const Eigen::Vector2d goal[1] = {{3.0, 1.5}};
  Loop loop(goal, 1);
  loop.field.add(mu, kSigma);
  ASSERT_TRUE(loop.field.restricted(loop.p));
  ASSERT_TRUE(loop.run(10.0, [&] { return !loop.field.restricted(loop.p); })) << "still inside after 10 s";
  ASSERT_FALSE(loop.log.empty());
  EXPECT_TRUE(loop.log.front().state == FollowerState::Escape);
  EXPECT_NEAR(loop.log.front().cmd_heading, std::atan2(-0.05, -0.1), 1e-9);
  size_t aligned = 0;
  for (size_t i = 0; i < loop.log.size(); ++i) {
    const auto& s = loop.log[i];
    ASSERT_TRUE(s.state == FollowerState::Escape) << i;
    // The command is −∇f where the vehicle is, at every release.
    EXPECT_NEAR(s.cmd_heading, std::atan2(-s.grad.y(), -s.grad.x()), 1e-9) << i;
    if (aligned == 0 && std::fabs(msg::wrap_pi(s.heading - s.cmd_heading)) < 0.1) aligned = i;
  }
  ASSERT_GT(aligned, 0u) << "never turned onto −∇f";
  // Once turned onto it, the tank drives along −∇f (within 6°) and the exposure
  // falls at every release until it is out.
  for (size_t i = aligned + 1; i + 1 < loop.log.size(); ++i) {
    const Eigen::Vector2d step = loop.log[i + 1].p - loop.log[i].p;
    const Eigen::Vector2d down = -loop.log[i].grad;
    EXPECT_LT(std::acos(step.normalized().dot(down.normalized())), 6.0 * msg::kPi / 180.0) << i;
    EXPECT_LT(loop.log[i + 1].f, loop.log[i].f) << i;
  }
  ASSERT_TRUE(loop.run_to_stop(90.0));
  EXPECT_GE(loop.entries_into(FollowerState::Skirt), 1);  // the goal was behind the obstacle
  // Once out, never back in.
  bool out = false;
  for (const auto& s : loop.log) {
    if (s.f < kFr) out = true;
    if (out) {
      EXPECT_LT(s.f, kFr);
    }
  }
  loop.summary("start inside");
  if (HasFailure()) loop.dump("escape");
}

TEST(GuidanceLoop, TheVtWaitsOnAWaypointUntilTheVehicleIsInsideItsCircle) {
  const Eigen::Vector2d legs[2] = {{3.0, 0.0}, {3.0, 3.0}};
  Loop loop(legs, 2);
  ASSERT_TRUE(loop.run_to_stop(60.0));
  size_t first_wait = 0, advance = 0;
  for (size_t i = 0; i < loop.log.size(); ++i) {
    const auto& s = loop.log[i];
    if (s.index == 0) {
      EXPECT_LE(s.vt.x(), 3.0);  // never past the first waypoint
      EXPECT_EQ(s.vt.y(), 0.0);
      if (s.vt_waiting && first_wait == 0) first_wait = i;
    } else if (advance == 0) {
      advance = i;
    }
  }
  ASSERT_GT(first_wait, 0u) << "the VT never waited";
  ASSERT_GT(advance, first_wait + 2) << "the vehicle arrived with the VT";
  for (size_t i = first_wait; i < advance; ++i) {
    EXPECT_EQ(loop.log[i].vt.x(), 3.0);
    EXPECT_GT((loop.log[i].p - legs[0]).norm(), 0.7);  // the vehicle still outside
  }
  EXPECT_LE((loop.log[advance].p - legs[0]).norm(), 0.7);
  if (HasFailure()) loop.dump("vt waits");
}

TEST(GuidanceLoop, TheLastWaypointStopsTheVehicle) {
  // Thesis Table 7.1, no obstacles (its §7.4 experiment).
  const Eigen::Vector2d course[5] = {{2, 2}, {4, 8}, {2, 10}, {0, 5}, {2, 2}};
  Loop loop(course, 5);
  ASSERT_TRUE(loop.run_to_stop(200.0));
  EXPECT_LE((loop.p - course[4]).norm(), 0.7 + 0.01);
  EXPECT_TRUE(loop.follower.command().stop);
  EXPECT_EQ(loop.follower.command().speed_mps, 0.0);
  // The command reaches the controller one nav period later (unit delay); after
  // that the tracks are commanded zero and the tank coasts to rest.
  loop.run(0.12, [] { return false; });
  EXPECT_TRUE(loop.ctl.state() == controller::TankControllerState::Stopped);
  EXPECT_EQ(loop.ctl.wheels().left_radps, 0.0);
  EXPECT_EQ(loop.ctl.wheels().right_radps, 0.0);
  const Eigen::Vector2d at_stop = loop.p;
  loop.run(10.0, [] { return false; });
  EXPECT_LT((loop.p - at_stop).norm(), 0.05);
  EXPECT_LT(std::fabs(loop.v_left) + std::fabs(loop.v_right), 1e-6);
  for (int c = 0; c < msg::kPwmChannels; ++c) EXPECT_EQ(loop.pwm_out.duty().duty[c], 0.0);
  loop.summary("thesis Table 7.1 course");
  if (HasFailure()) loop.dump("course");
}

TEST(GuidanceLoop, LaserLossStopsTheVehicleWithinOneControlPeriod) {
  const Eigen::Vector2d goal[1] = {{10.0, 0.0}};
  Loop loop(goal, 1);
  loop.run(8.0, [] { return false; });
  ASSERT_GT(loop.ctl.wheels().left_radps, 1.0);
  loop.laser_alive = false;  // the last scan is stamped at tick 7900
  loop.run(0.401, [] { return false; });  // to tick 8400: 0.5 s old, the limit, still driving
  EXPECT_TRUE(loop.ctl.wheels().enable);
  loop.run(0.02, [] { return false; });  // the next control release, tick 8420
  EXPECT_FALSE(loop.ctl.wheels().enable);
  EXPECT_EQ(loop.ctl.wheels().left_radps, 0.0);
  EXPECT_TRUE(loop.ctl.state() == controller::TankControllerState::Safe);
}

TEST(GuidanceLoop, TwoObstaclesAcrossTheCourseExactlySymmetricAreSkirtedWithoutOscillation) {
  // Two obstacles 0.7 m apart, merged into one restricted area (f = 0.93 at the
  // midpoint), the VT dead behind the middle and the vehicle on the axis: the
  // tangent nearer the VT bearing is an exact tie at every release. A side
  // chosen afresh each release would flip; the committed side goes round.
  const Eigen::Vector2d goal[1] = {{6.0, 0.0}};
  Loop loop(goal, 1);
  loop.field.add(Eigen::Vector2d(3.0, 0.35), kSigma);
  loop.field.add(Eigen::Vector2d(3.0, -0.35), kSigma);
  ASSERT_TRUE(loop.field.restricted(Eigen::Vector2d(3.0, 0.0)));
  ASSERT_TRUE(loop.run_to_stop(120.0)) << "not escaped in 120 s";
  EXPECT_LT(loop.max_exposure(), kFr);
  EXPECT_LE(loop.entries_into(FollowerState::Skirt), 2);
  EXPECT_EQ(loop.follower.side_switches(), 0u);
  EXPECT_EQ(loop.follower.traps(), 0u);
  int flips = 0;
  for (size_t i = 1; i < loop.log.size(); ++i) {
    flips += loop.log[i].side != 0 && loop.log[i - 1].side != 0 && loop.log[i].side != loop.log[i - 1].side;
  }
  EXPECT_EQ(flips, 0);
  loop.summary("two merged, symmetric");
  if (HasFailure()) loop.dump("two merged");
}

TEST(GuidanceLoop, ANarrowGapBetweenTwoObstaclesIsDrivenThroughNotOscillatedIn) {
  // 1.5 m apart: at the midpoint f = 5e−5 ≪ f_r, so the course is open. Where a
  // potential field balances the two repulsions against the attraction, the
  // follower simply drives the open course.
  const Eigen::Vector2d goal[1] = {{6.0, 0.0}};
  Loop loop(goal, 1);
  loop.field.add(Eigen::Vector2d(3.0, 0.75), kSigma);
  loop.field.add(Eigen::Vector2d(3.0, -0.75), kSigma);
  ASSERT_TRUE(loop.run_to_stop(60.0));
  EXPECT_LT(loop.max_exposure(), kFr);
  EXPECT_NEAR(loop.y_at_x(3.0), 0.0, 0.05);
  EXPECT_EQ(loop.entries_into(FollowerState::Skirt), 0);
  loop.summary("narrow gap");
  if (HasFailure()) loop.dump("gap");
}

TEST(GuidanceLoop, AnUnreachableWaypointIsReportedInBoundedTime) {
  // A waypoint enclosed by a ring of six obstacles (neighbours 1 m apart, merged:
  // f = 0.055 between them): no way in. The follower goes round one way, then the
  // other, then reports Trapped and stops — within the bound of the stall logic:
  // approach + (max_side_switches + 1) × stall_time = ~10 + 60 s.
  const Eigen::Vector2d centre(4.0, 0.0);
  const Eigen::Vector2d goal[1] = {centre};
  Loop loop(goal, 1);
  for (int k = 0; k < 6; ++k) {
    const double a = k * msg::kPi / 3.0;
    loop.field.add(centre + Eigen::Vector2d(std::cos(a), std::sin(a)), kSigma);
  }
  const bool reported = loop.run(120.0, [&] { return loop.follower.state() == FollowerState::Trapped; });
  ASSERT_TRUE(reported) << "neither reached nor reported in 120 s";
  EXPECT_FALSE(loop.wp.status().stop);
  EXPECT_EQ(loop.follower.traps(), 1u);
  EXPECT_EQ(loop.follower.side_switches(), 2u);
  EXPECT_LT(loop.max_exposure(), kFr);
  EXPECT_LT(loop.tick, 90000u);
  // Reported, the vehicle is held.
  loop.run(5.0, [] { return false; });
  const Eigen::Vector2d held = loop.p;
  loop.run(10.0, [] { return false; });
  EXPECT_LT((loop.p - held).norm(), 1e-6);
  EXPECT_TRUE(loop.follower.state() == FollowerState::Trapped);
  loop.summary("enclosed waypoint (ring)");
  if (HasFailure()) loop.dump("ring");
}

TEST(GuidanceLoop, AWaypointBetweenTwoObstaclesThatCannotBeReachedIsReported) {
  // Two large obstacles (σ = 0.3 m, restricted radius 0.965 m) 1.2 m apart,
  // merged (f = 0.48 at the midpoint, where the waypoint is): the restricted
  // area reaches ±0.834 m along X from the waypoint, so the vehicle, skirting
  // outside it, never gets within the 0.7 m circle. The local minimum is
  // reported: Trapped within approach + 3 × 20 s, the vehicle held.
  const Eigen::Vector2d centre(4.0, 0.0);
  const Eigen::Vector2d goal[1] = {centre};
  Loop loop(goal, 1);
  loop.field.add(centre + Eigen::Vector2d(0.0, 0.6), 0.3);
  loop.field.add(centre + Eigen::Vector2d(0.0, -0.6), 0.3);
  ASSERT_TRUE(loop.field.restricted(centre));
  ASSERT_TRUE(loop.field.restricted(centre + Eigen::Vector2d(-0.83, 0.0)));
  ASSERT_FALSE(loop.field.restricted(centre + Eigen::Vector2d(-0.84, 0.0)));
  const bool reported = loop.run(120.0, [&] { return loop.follower.state() == FollowerState::Trapped; });
  ASSERT_TRUE(reported) << "neither reached nor reported in 120 s";
  EXPECT_FALSE(loop.wp.status().stop);
  EXPECT_EQ(loop.follower.traps(), 1u);
  EXPECT_EQ(loop.follower.side_switches(), 2u);
  EXPECT_LT(loop.max_exposure(), kFr);
  EXPECT_LT(loop.tick, 90000u);
  loop.run(5.0, [] { return false; });
  const Eigen::Vector2d held = loop.p;
  loop.run(10.0, [] { return false; });
  EXPECT_LT((loop.p - held).norm(), 1e-6);
  loop.summary("waypoint between two");
  if (HasFailure()) loop.dump("between two");
}
