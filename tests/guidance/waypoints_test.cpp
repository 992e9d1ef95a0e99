#include "machines/guidance/waypoints.hpp"

#include <cmath>
#include <limits>

#include "tests/portable/ugv_test.hpp"

using namespace ugv;
using msg::Pose;
using guidance::Waypoints;
using guidance::WaypointsState;

namespace {

struct Rig {
  rt::Out<msg::Pose> pose;
  Waypoints wp;
  uint32_t tick = 0;
  Rig() { wp.pose.bind(pose); }
  // One nav release with the vehicle at (x, y); a stale pose keeps its old stamp.
  void step(double x, double y, bool fresh = true) {
    msg::Pose p{};
    p.x_m = x;
    p.y_m = y;
    p.valid = true;
    p.stamp_tick = fresh ? tick : 0;
    pose.write(tick, p);
    wp.release(rt::Release{tick, 100, 0});
    tick += 100;
  }
};

// Thesis Table 7.1 (X north, Y east).
const Eigen::Vector2d kThesisCourse[5] = {{2, 2}, {4, 8}, {2, 10}, {0, 5}, {2, 2}};

}  // namespace

UGV_TEST(GuidanceWaypoints, RefusesEmptyTooLongOrNonFiniteLists) {
  Waypoints wp;
  Eigen::Vector2d many[Waypoints::kCapacity + 1];
  for (auto& p : many) p = Eigen::Vector2d(1, 1);
  UGV_EXPECT_FALSE(wp.load(many, 0));
  UGV_EXPECT_FALSE(wp.load(nullptr, 3));
  UGV_EXPECT_FALSE(wp.load(many, Waypoints::kCapacity + 1));
  many[3] = Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0);
  UGV_EXPECT_FALSE(wp.load(many, 5));
  UGV_EXPECT_EQ(wp.count(), 0u);
  UGV_EXPECT_TRUE(wp.load(many, 3));  // the NaN is the fourth point
  UGV_EXPECT_EQ(wp.count(), 3u);
}

UGV_TEST(GuidanceWaypoints, AdvancesInsideTheCircleOnlyAndStopsAtTheLast) {
  Rig r;
  UGV_ASSERT_TRUE(r.wp.load(kThesisCourse, 5));
  UGV_EXPECT_FALSE(r.wp.status().active);  // takes effect at the next release
  r.step(0, 0);
  UGV_EXPECT_TRUE(r.wp.state() == WaypointsState::Active);
  UGV_EXPECT_EQ(r.wp.status().index, 0u);
  UGV_EXPECT_EQ(r.wp.status().generation, 1u);
  UGV_EXPECT_NEAR(r.wp.status().current_nf_m.y(), 2.0, 0.0);
  // 0.71 m from (2, 2): outside the 0.7 m circle.
  r.step(2.0 - 0.71, 2.0);
  UGV_EXPECT_EQ(r.wp.status().index, 0u);
  // 0.69 m away (diagonally: 0.4879² · 2 = 0.476 = 0.69²): inside.
  r.step(2.0 - 0.4879, 2.0 - 0.4879);
  UGV_EXPECT_EQ(r.wp.status().index, 1u);
  UGV_EXPECT_NEAR(r.wp.status().current_nf_m.x(), 4.0, 0.0);
  UGV_EXPECT_NEAR(r.wp.status().current_nf_m.y(), 8.0, 0.0);
  // Inside the circle of (4, 8), but the pose is stale: nothing is reached.
  r.step(4.0, 8.0, false);
  UGV_EXPECT_EQ(r.wp.status().index, 1u);
  r.step(4.0, 8.0);
  UGV_EXPECT_EQ(r.wp.status().index, 2u);
  r.step(2.0, 10.3);
  r.step(0.5, 5.0);
  UGV_EXPECT_EQ(r.wp.status().index, 4u);
  UGV_EXPECT_FALSE(r.wp.status().stop);
  r.step(2.0, 2.6);  // inside the last circle
  UGV_EXPECT_TRUE(r.wp.state() == WaypointsState::Done);
  UGV_EXPECT_TRUE(r.wp.status().stop);
  UGV_EXPECT_FALSE(r.wp.status().active);
  UGV_EXPECT_EQ(r.wp.status().index, 4u);
  r.step(2.0, 2.0);  // stays done
  UGV_EXPECT_TRUE(r.wp.status().stop);
}

UGV_TEST(GuidanceWaypoints, OneWaypointPerReleaseEvenWhenCirclesOverlap) {
  Rig r;
  const Eigen::Vector2d close[3] = {{1.0, 0.0}, {1.2, 0.0}, {1.4, 0.0}};
  UGV_ASSERT_TRUE(r.wp.load(close, 3));
  r.step(-5, 0);
  r.step(1.2, 0.0);  // inside all three circles
  UGV_EXPECT_EQ(r.wp.status().index, 1u);
  r.step(1.2, 0.0);
  UGV_EXPECT_EQ(r.wp.status().index, 2u);
  r.step(1.2, 0.0);
  UGV_EXPECT_TRUE(r.wp.status().stop);
}

UGV_TEST(GuidanceWaypoints, ReplanWhileActiveAndRestartWhenDone) {
  Rig r;
  const Eigen::Vector2d a[2] = {{3, 0}, {6, 0}};
  const Eigen::Vector2d b[1] = {{0, 4}};
  UGV_ASSERT_TRUE(r.wp.load(a, 2));
  r.step(0, 0);
  r.step(3, 0);
  UGV_EXPECT_EQ(r.wp.status().index, 1u);
  UGV_ASSERT_TRUE(r.wp.load(b, 1));
  UGV_EXPECT_EQ(r.wp.status().index, 1u);  // until the release
  r.step(6, 0);  // would finish the old list; the new one wins
  UGV_EXPECT_TRUE(r.wp.state() == WaypointsState::Active);
  UGV_EXPECT_EQ(r.wp.status().generation, 2u);
  UGV_EXPECT_EQ(r.wp.status().index, 0u);
  UGV_EXPECT_NEAR(r.wp.status().current_nf_m.y(), 4.0, 0.0);
  r.step(0, 4);
  UGV_EXPECT_TRUE(r.wp.state() == WaypointsState::Done);
  UGV_ASSERT_TRUE(r.wp.load(a, 2));
  r.step(0, 4);
  UGV_EXPECT_TRUE(r.wp.state() == WaypointsState::Active);
  UGV_EXPECT_FALSE(r.wp.status().stop);
  UGV_EXPECT_EQ(r.wp.status().generation, 3u);
}
