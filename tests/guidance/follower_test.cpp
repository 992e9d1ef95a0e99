// The follower's rules one release at a time, against analytic fields whose
// answers follow from the geometry (see the comment above each expected value).
#include "machines/guidance/follower.hpp"

#include <cmath>

#include "tests/guidance/gaussian_field.hpp"
#include "tests/portable/ugv_test.hpp"
#include "msg/units.hpp"

using namespace ugv;
using guidance::Follower;
using guidance::FollowerState;
using msg::Pose;
using guidance::test::GaussianField;
using guidance::test::kFr;
using guidance::test::kSigma;

namespace {

// One follower with its inputs held by the test: the vehicle, the VT, the current
// waypoint (at the VT unless moved), the field. One step = one 0.1 s release.
struct Rig {
  rt::Out<msg::Pose> pose;
  rt::Out<msg::WaypointStatus> wp_out;
  rt::Out<msg::VtStatus> vt_out;
  msg::WaypointStatus wp{};
  msg::VtStatus vt{};
  GaussianField field{kFr};
  Follower f;
  Eigen::Vector2d vehicle{0.0, 0.0};
  double heading_rad = 0.0;
  uint32_t tick = 0;
  uint32_t pose_stamp = 0;

  Rig() {
    wp.active = true;
    wp.generation = 1;
    wp.count = 1;
    vt.active = true;
    f.pose.bind(pose);
    f.waypoints.bind(wp_out);
    f.vt.bind(vt_out);
    f.field.bind(field);
  }
  void target(double x, double y) {
    vt.p_nf_m = Eigen::Vector2d(x, y);
    wp.current_nf_m = vt.p_nf_m;
  }
  void step(bool fresh_pose = true) {
    if (fresh_pose) pose_stamp = tick;
    msg::Pose p{};
    p.x_m = vehicle.x();
    p.y_m = vehicle.y();
    p.heading_rad = heading_rad;
    p.valid = true;
    p.stamp_tick = pose_stamp;
    pose.write(tick, p);
    wp_out.write(tick, wp);
    vt_out.write(tick, vt);
    f.release(rt::Release{tick, 100, 0});
    tick += 100;
  }
  double heading() const { return f.command().heading_rad; }
  double speed() const { return f.command().speed_mps; }
};

const double kRho = GaussianField::boundary_radius(kSigma, kFr);  // 0.5434 m

}  // namespace

UGV_TEST(GuidanceFollower, RestrictedRadiusOfTheTestFieldIsWhatTheFormulaSays) {
  // ρ² = 2·0.15²·ln(1/(2π·0.15²·0.01)) = 0.045 · ln(707.36) = 0.29528.
  UGV_EXPECT_NEAR(kRho, 0.54340, 1e-4);
  GaussianField g{kFr};
  g.add(Eigen::Vector2d(0, 0), kSigma);
  UGV_EXPECT_NEAR(g.value(Eigen::Vector2d(kRho, 0)), kFr, 1e-12);
  UGV_EXPECT_TRUE(g.restricted(Eigen::Vector2d(0, kRho - 1e-6)));
  UGV_EXPECT_FALSE(g.restricted(Eigen::Vector2d(0, kRho + 1e-6)));
}

UGV_TEST(GuidanceFollower, PursuesTheBearingToTheVtWhenNothingIsInTheWay) {
  Rig r;
  r.target(3.0, 4.0);  // 5 m away, bearing atan2(4, 3) east of north
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);
  UGV_EXPECT_NEAR(r.heading(), std::atan2(4.0, 3.0), 1e-12);
  UGV_EXPECT_NEAR(r.speed(), 0.35, 1e-12);  // cruise: far from the VT, no exposure
  UGV_EXPECT_TRUE(r.f.command().valid);
  UGV_EXPECT_FALSE(r.f.command().stop);
  // South-west: the bearing is in the third quadrant.
  r.target(-1.0, -1.0);
  r.step();
  UGV_EXPECT_NEAR(r.heading(), -3.0 * msg::kPi / 4.0, 1e-12);
}

UGV_TEST(GuidanceFollower, SlowsNearTheVtAndStopsInsideItsProximityCircle) {
  Rig r;
  r.heading_rad = 0.25;
  r.target(0.7, 0.0);  // (0.7 − 0.4)/(1.0 − 0.4) = 0.5 of cruise
  r.step();
  UGV_EXPECT_NEAR(r.speed(), 0.175, 1e-12);
  r.target(0.0, 0.39);  // inside 0.4 m: speed 0, heading held
  r.step();
  UGV_EXPECT_NEAR(r.speed(), 0.0, 0.0);
  UGV_EXPECT_NEAR(r.heading(), 0.25, 1e-12);
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);
}

UGV_TEST(GuidanceFollower, SlowsWithExposure) {
  Rig r;
  r.field.add(Eigen::Vector2d(0.0, 1.0), kSigma);  // 1 m east, the course north is clear
  r.target(5.0, 0.0);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);
  // Clearance (d² − ρ²)/(2d) = (1 − 0.29528)/2 = 0.35236 m; factor
  // 0.3 + 0.7 · 0.35236/0.5 = 0.79330; speed 0.35 · 0.79330.
  UGV_EXPECT_NEAR(r.f.clearance_m(), (1.0 - kRho * kRho) / 2.0, 1e-9);
  UGV_EXPECT_NEAR(r.speed(), 0.35 * (0.3 + 0.7 * ((1.0 - kRho * kRho) / 2.0) / 0.5), 1e-9);
  UGV_EXPECT_NEAR(r.speed(), 0.27766, 1e-4);
}

UGV_TEST(GuidanceFollower, InsideARestrictedAreaSteersDownTheGradient) {
  Rig r;
  r.field.add(Eigen::Vector2d(0.2, 0.1), kSigma);  // 0.224 m away: deep inside
  r.target(2.0, 1.0);                             // behind the obstacle
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Escape);
  // −∇f of one Gaussian points from its centre through the vehicle: (−0.2, −0.1).
  UGV_EXPECT_NEAR(r.heading(), std::atan2(-0.1, -0.2), 1e-9);
  UGV_EXPECT_NEAR(r.speed(), 0.15, 1e-12);
  // Out (0.78 m from the centre) with the VT behind it: the course is blocked.
  r.vehicle = Eigen::Vector2d(-0.5, -0.25);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Skirt);
}

UGV_TEST(GuidanceFollower, LeavesARestrictedAreaToPursuitWhenTheCourseIsClear) {
  Rig r;
  r.field.add(Eigen::Vector2d(0.2, 0.1), kSigma);
  r.target(-2.0, -1.0);  // on the way out
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Escape);
  r.vehicle = Eigen::Vector2d(-0.5, -0.25);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);
  UGV_EXPECT_NEAR(r.heading(), std::atan2(-0.75, -1.5), 1e-12);
}

UGV_TEST(GuidanceFollower, AtASaddleTakesTheLeastExposedHeadingNearestTheVt) {
  // Two Gaussians 0.6 m apart, the vehicle midway: f = 2·7.07·e^(−2) = 1.9 ≫ f_r,
  // and ∇f = 0 exactly by symmetry. Out along ±X (the saddle axis) is the least
  // exposed, and of those two the one towards the VT.
  Rig r;
  r.field.add(Eigen::Vector2d(0.0, 0.3), kSigma);
  r.field.add(Eigen::Vector2d(0.0, -0.3), kSigma);
  r.target(3.0, 0.0);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Escape);
  UGV_EXPECT_NEAR(r.heading(), 0.0, 1e-9);
  Rig s;
  s.field.add(Eigen::Vector2d(0.0, 0.3), kSigma);
  s.field.add(Eigen::Vector2d(0.0, -0.3), kSigma);
  s.target(-3.0, 0.0);
  s.step();
  UGV_EXPECT_NEAR(std::fabs(s.heading()), msg::kPi, 1e-9);
}

// An obstacle just west of the course north, μ = (1.3, −0.2): the sweep to the
// east (side +1) finds a way sooner than the sweep to the west; mirrored, the
// other way round. The skirting level 0.3·f_r is crossed at
//   ρ' = sqrt(2σ² ln(1/(2πσ²·0.3 f_r))) = 0.59114 m.
// Rays of 1 m (samples 0.1 … 1.0 m), in steps of 11.25°:
//   11.25°: the sample at 1.0 m, (0.98079, 0.19509), lies 0.508 m from μ < ρ';
//   22.5°:  the ray's line passes |μ × u| = 1.3·0.38268 + 0.2·0.92388 = 0.682 m from μ > ρ';
//   to the west the first is 45° (μ is 0.2 m on that side).
UGV_TEST(GuidanceFollower, SkirtsOnTheSideWhoseSweepTurnsLess) {
  for (int mirror = -1; mirror <= 1; mirror += 2) {
    Rig r;
    r.field.add(Eigen::Vector2d(1.3, -0.2 * mirror), kSigma);
    r.target(3.0, 0.0);
    r.step();
    UGV_EXPECT_TRUE(r.f.state() == FollowerState::Skirt);  // start_blocked
    UGV_EXPECT_EQ(r.f.skirt_side(), mirror);
    UGV_EXPECT_NEAR(r.heading(), 2.0 * msg::kPi / 16.0 * mirror, 1e-12);
  }
}

UGV_TEST(GuidanceFollower, BlockedWhileHeadingStraightBecomesSkirtThenClear) {
  Rig r;
  r.target(3.0, 0.0);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);
  r.field.add(Eigen::Vector2d(1.3, 0.2), kSigma);  // the map now shows it
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Skirt);  // blocked
  // The VT seen around the obstacle, well clear of it: back to pursuit.
  r.target(0.0, -3.0);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);  // clear
  UGV_EXPECT_EQ(r.f.skirt_side(), 0);
}

UGV_TEST(GuidanceFollower, ClearNeedsMoreThanNotBlocked) {
  // The course grazes the restricted boundary from outside: not blocked, so
  // pursuit goes on; but skirting does not end on it (hysteresis).
  Rig r;
  r.target(3.0, 0.0);
  r.field.add(Eigen::Vector2d(0.6, kRho + 0.02), kSigma);  // 2 cm outside the course
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);
  r.field.clear();
  r.field.add(Eigen::Vector2d(0.6, 0.1), kSigma);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Skirt);
  r.field.clear();
  r.field.add(Eigen::Vector2d(0.6, kRho + 0.02), kSigma);
  for (int i = 0; i < 5; ++i) r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Skirt);
}

UGV_TEST(GuidanceFollower, EntersEscapeFromPursuitOrSkirtWhenTheMapGrowsOverTheVehicle) {
  Rig r;
  r.target(3.0, 0.0);
  r.step();
  r.field.add(Eigen::Vector2d(0.1, 0.1), kSigma);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Escape);  // entered
  Rig s;
  s.target(3.0, 0.0);
  s.field.add(Eigen::Vector2d(1.3, 0.2), kSigma);
  s.step();
  UGV_EXPECT_TRUE(s.f.state() == FollowerState::Skirt);
  s.field.add(Eigen::Vector2d(-0.1, 0.0), kSigma);
  s.step();
  UGV_EXPECT_TRUE(s.f.state() == FollowerState::Escape);  // entered_skirting
}

UGV_TEST(GuidanceFollower, StopFlagGivesSpeedZeroInTheSameReleaseFromEveryState) {
  // Hold (no VT yet), Pursue, Skirt, Escape: each, then the stop flag.
  for (int which = 0; which < 4; ++which) {
    Rig r;
    r.target(3.0, 0.0);
    if (which == 0) r.vt.active = false;
    if (which == 2) r.field.add(Eigen::Vector2d(1.3, 0.2), kSigma);
    if (which == 3) r.field.add(Eigen::Vector2d(0.1, 0.1), kSigma);
    r.step();
    const FollowerState before[4] = {FollowerState::Hold, FollowerState::Pursue, FollowerState::Skirt,
                                     FollowerState::Escape};
    UGV_EXPECT_TRUE(r.f.state() == before[which]);
    if (which != 0) {
      UGV_EXPECT_TRUE(r.speed() > 0.1);
    }
    r.wp.stop = true;
    r.wp.active = false;
    r.step();
    UGV_EXPECT_TRUE(r.f.state() == FollowerState::Stopped);
    UGV_EXPECT_NEAR(r.speed(), 0.0, 0.0);
    UGV_EXPECT_TRUE(r.f.command().stop);
    r.step();
    UGV_EXPECT_NEAR(r.speed(), 0.0, 0.0);
  }
  // A new mission clears the flag: back through Hold to pursuit.
  Rig r;
  r.target(3.0, 0.0);
  r.wp.stop = true;
  r.wp.active = false;
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Stopped);
  r.wp.stop = false;
  r.wp.active = true;
  r.wp.generation = 2;
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Hold);  // restart
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);
}

UGV_TEST(GuidanceFollower, StalePoseGivesSpeedZeroInTheReleaseThatSeesIt) {
  // Pursue, Skirt, Escape: the pose stops coming. Limit 0.25 s: a stamp 0.2 s old
  // still drives, 0.3 s old does not.
  for (int which = 0; which < 3; ++which) {
    Rig r;
    r.target(3.0, 0.0);
    if (which == 1) r.field.add(Eigen::Vector2d(1.3, 0.2), kSigma);
    if (which == 2) r.field.add(Eigen::Vector2d(0.1, 0.1), kSigma);
    r.step();
    r.step(false);  // 0.1 s old
    r.step(false);  // 0.2 s old
    UGV_EXPECT_TRUE(r.speed() > 0.1);
    r.step(false);  // 0.3 s old
    UGV_EXPECT_TRUE(r.f.state() == FollowerState::Hold);
    UGV_EXPECT_NEAR(r.speed(), 0.0, 0.0);
    r.step();  // fresh again
    UGV_EXPECT_TRUE(r.f.state() != FollowerState::Hold);
  }
}

UGV_TEST(GuidanceFollower, NoProgressSwitchesSideThenReportsTrappedInBoundedTime) {
  // The vehicle cannot move (the test never moves it): a local minimum as far as
  // the follower can tell. Stall 20 s = 200 releases: switch at release 200 and
  // 400, Trapped at 600 with speed 0; a new waypoint ends it.
  Rig r;
  r.target(3.0, 0.0);
  r.field.add(Eigen::Vector2d(1.3, 0.2), kSigma);
  r.step();  // release 0
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Skirt);
  const int8_t first = r.f.skirt_side();
  UGV_EXPECT_EQ(first, -1);
  for (int k = 1; k < 200; ++k) r.step();
  UGV_EXPECT_EQ(r.f.side_switches(), 0u);
  r.step();  // release 200
  UGV_EXPECT_EQ(r.f.side_switches(), 1u);
  UGV_EXPECT_EQ(r.f.skirt_side(), -first);
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Skirt);
  UGV_EXPECT_TRUE(r.speed() > 0.0);
  for (int k = 201; k < 400; ++k) r.step();
  r.step();  // release 400
  UGV_EXPECT_EQ(r.f.side_switches(), 2u);
  UGV_EXPECT_EQ(r.f.skirt_side(), first);
  for (int k = 401; k < 600; ++k) r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Skirt);
  UGV_EXPECT_EQ(r.f.traps(), 0u);
  r.step();  // release 600
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Trapped);
  UGV_EXPECT_EQ(r.f.traps(), 1u);
  UGV_EXPECT_NEAR(r.speed(), 0.0, 0.0);
  for (int k = 0; k < 100; ++k) r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Trapped);
  UGV_EXPECT_EQ(r.f.traps(), 1u);
  r.wp.index = 1;  // the plan changes (a new waypoint, a new list)
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Hold);  // replanned
}

UGV_TEST(GuidanceFollower, ProgressResetsTheStallClock) {
  Rig r;
  r.target(30.0, 0.0);
  r.field.add(Eigen::Vector2d(1.3, 0.2), kSigma);
  r.step();
  for (int k = 0; k < 1000; ++k) {
    if (k % 150 == 0) r.vehicle.x() += 0.31;  // 0.31 m closer every 15 s
    r.field.clear();
    r.field.add(r.vehicle + Eigen::Vector2d(1.3, 0.2), kSigma);  // always just ahead
    r.step();
  }
  UGV_EXPECT_EQ(r.f.side_switches(), 0u);
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Skirt);
}

namespace {
// Counts the map queries of each release.
struct CountingField final : guidance::ThreatField {
  explicit CountingField(const GaussianField& f) : inner(f) {}
  double value(const Eigen::Vector2d& p) const override {
    ++values;
    return inner.value(p);
  }
  Eigen::Vector2d gradient(const Eigen::Vector2d& p) const override {
    ++gradients;
    return inner.gradient(p);
  }
  double restricted_level() const override { return inner.restricted_level(); }
  const GaussianField& inner;
  mutable int values = 0;
  mutable int gradients = 0;
};
}  // namespace

UGV_TEST(GuidanceFollower, MapQueriesPerReleaseAreBounded) {
  // Approaching two merged obstacles along their axis, then at their saddle,
  // where ∇f has no direction and every candidate heading is sampled. Bound:
  // 1 + course_samples values and one gradient to sense; on entering Skirt both
  // sweeps, each at most skirt_headings rays of skirt_ray_samples values; with no
  // open ray, candidate_headings × 3 values to choose.
  Rig r;
  r.field.add(Eigen::Vector2d(0.8, 0.3), kSigma);
  r.field.add(Eigen::Vector2d(0.8, -0.3), kSigma);
  CountingField counting(r.field);
  r.f.field.bind(counting);
  r.target(3.0, 0.0);
  int worst = 0;
  for (int k = 0; k < 50; ++k) {
    counting.values = 0;
    counting.gradients = 0;
    r.vehicle = k < 40 ? Eigen::Vector2d(0.02 * k, 0.0) : Eigen::Vector2d(0.8, 0.0);
    r.step();
    UGV_EXPECT_TRUE(counting.gradients <= 1);
    worst = counting.values > worst ? counting.values : worst;
  }
  UGV_EXPECT_TRUE(worst <= 1 + 10 + 2 * 32 * 5 + 16 * 3);
  UGV_EXPECT_TRUE(worst > 1 + 10);  // the candidates were needed somewhere
}

namespace {
struct BrokenField final : guidance::ThreatField {
  double value(const Eigen::Vector2d&) const override { return nan_value ? std::nan("") : 0.0; }
  Eigen::Vector2d gradient(const Eigen::Vector2d&) const override { return Eigen::Vector2d(0, 0); }
  double restricted_level() const override { return level; }
  bool nan_value = true;
  double level = kFr;
};
}  // namespace

UGV_TEST(GuidanceFollower, AMapThatReturnsNanOrNoLevelHoldsTheVehicle) {
  BrokenField broken;
  Rig r;
  r.target(3.0, 0.0);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);
  r.f.field.bind(broken);
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Hold);
  UGV_EXPECT_NEAR(r.speed(), 0.0, 0.0);
  broken.nan_value = false;
  broken.level = 0.0;  // every point "restricted": not a usable map either
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Hold);
  broken.level = kFr;
  r.step();
  UGV_EXPECT_TRUE(r.f.state() == FollowerState::Pursue);
  UGV_EXPECT_NEAR(r.speed(), 0.35, 1e-12);
}
