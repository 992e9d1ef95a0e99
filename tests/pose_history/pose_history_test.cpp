// PoseRecord history: interpolation with hand-computed values, the ±pi seam, the
// clock wrap, the ring overwrite, and every way a query can fall outside.
#include "machines/pose_history/pose_history.hpp"
#include "machines/pose_history/pose_recorder.hpp"
#include "tests/portable/ugv_test.hpp"
#include "msg/units.hpp"

using namespace ugv;
using pose_history::Lookup;
using pose_history::PoseRecord;
using msg::Pose;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

PoseRecord pose(uint32_t t_us, float x, float y, float h, float v) {
  PoseRecord p;
  p.t_us = t_us;
  p.x_m = x;
  p.y_m = y;
  p.heading_rad = h;
  p.speed_mps = v;
  return p;
}

// Static: the buffers are too large for a small target's stack.
pose_history::PoseHistoryBuffer<384> g_history;
pose_history::PoseHistoryBuffer<8> g_small;
}  // namespace

UGV_TEST(PoseHistory, InterpolatesLinearlyBetweenTwoPoses) {
  g_history.clear();
  UGV_ASSERT_TRUE(g_history.push(pose(1000, 1.0f, 2.0f, 0.1f, 0.5f)));
  UGV_ASSERT_TRUE(g_history.push(pose(11000, 2.0f, 0.0f, 0.3f, 1.5f)));
  msg::Pose e;
  // A quarter of the way: 2500 us of 10000 us.
  UGV_ASSERT_TRUE(g_history.at(3500, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.x_m, 1.25, 1e-6);
  UGV_EXPECT_NEAR(e.y_m, 1.5, 1e-6);
  UGV_EXPECT_NEAR(e.heading_rad, 0.15, 1e-6);
  UGV_EXPECT_NEAR(e.speed_mps, 0.75, 1e-6);
  // Exactly on the entries, both ends inclusive.
  UGV_ASSERT_TRUE(g_history.at(1000, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.x_m, 1.0, 1e-7);
  UGV_ASSERT_TRUE(g_history.at(11000, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.y_m, 0.0, 1e-7);
  UGV_EXPECT_NEAR(e.heading_rad, 0.3, 1e-7);
}

UGV_TEST(PoseHistory, HeadingTakesTheShortArcAcrossPi) {
  g_history.clear();
  // 179 deg -> -179 deg is a 2 deg turn to the right, through 180 deg.
  g_history.push(pose(0, 0, 0, static_cast<float>(179.0 * kDeg), 0));
  g_history.push(pose(10000, 0, 0, static_cast<float>(-179.0 * kDeg), 0));
  msg::Pose e;
  UGV_ASSERT_TRUE(g_history.at(2500, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.heading_rad, 179.5 * kDeg, 1e-6);
  UGV_ASSERT_TRUE(g_history.at(5000, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.heading_rad > 0 ? e.heading_rad : -e.heading_rad, 180.0 * kDeg, 1e-6);
  UGV_ASSERT_TRUE(g_history.at(7500, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.heading_rad, -179.5 * kDeg, 1e-6);
  // And the other way: -170 deg -> 170 deg is 20 deg to the left.
  g_history.push(pose(20000, 0, 0, static_cast<float>(-170.0 * kDeg), 0));
  g_history.push(pose(30000, 0, 0, static_cast<float>(170.0 * kDeg), 0));
  UGV_ASSERT_TRUE(g_history.at(25000, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.heading_rad > 0 ? e.heading_rad : -e.heading_rad, 180.0 * kDeg, 1e-6);
  UGV_ASSERT_TRUE(g_history.at(22500, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.heading_rad, -175.0 * kDeg, 1e-6);
}

UGV_TEST(PoseHistory, SaysWhenAQueryIsOutside) {
  g_history.clear();
  msg::Pose e;
  UGV_EXPECT_TRUE(g_history.at(0, e) == Lookup::Empty);
  UGV_EXPECT_TRUE(g_history.covers(0, 1) == Lookup::Empty);
  for (uint32_t k = 0; k < 10; ++k) g_history.push(pose(50000 + k * 10000, k * 0.1f, 0, 0, 1));
  UGV_EXPECT_TRUE(g_history.at(49999, e) == Lookup::TooOld);
  UGV_EXPECT_TRUE(g_history.at(140001, e) == Lookup::InFuture);
  UGV_EXPECT_TRUE(g_history.at(140000, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.x_m, 0.9, 1e-6);
  UGV_EXPECT_TRUE(g_history.covers(50000, 140000) == Lookup::Ok);
  UGV_EXPECT_TRUE(g_history.covers(40000, 150000) == Lookup::TooOld);
  UGV_EXPECT_TRUE(g_history.covers(60000, 150000) == Lookup::InFuture);
  // A time far in the past (more than 2^31 us away) is still told apart.
  UGV_EXPECT_TRUE(g_history.at(50000u + 0x80000000u + 5u, e) != Lookup::Ok);
}

UGV_TEST(PoseHistory, RefusesPosesOutOfOrder) {
  g_history.clear();
  UGV_EXPECT_TRUE(g_history.push(pose(1000, 0, 0, 0, 0)));
  const uint32_t refused = g_history.refused();
  UGV_EXPECT_FALSE(g_history.push(pose(1000, 1, 0, 0, 0)));  // same time
  UGV_EXPECT_FALSE(g_history.push(pose(999, 1, 0, 0, 0)));   // older
  UGV_EXPECT_EQ(g_history.refused(), refused + 2u);
  UGV_EXPECT_EQ(g_history.size(), 1u);
}

UGV_TEST(PoseHistory, AGapIsNotInterpolated) {
  g_history.clear();
  g_history.push(pose(0, 0, 0, 0, 0));
  g_history.push(pose(10000, 0.01f, 0, 0, 0));
  g_history.push(pose(210000, 1.0f, 0, 0, 0));  // dead reckoning stopped for 200 ms
  g_history.push(pose(220000, 1.01f, 0, 0, 0));
  msg::Pose e;
  UGV_EXPECT_TRUE(g_history.at(5000, e) == Lookup::Ok);
  UGV_EXPECT_TRUE(g_history.at(100000, e) == Lookup::Gap);
  UGV_EXPECT_TRUE(g_history.at(215000, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.x_m, 1.005, 1e-6);
  // On the entry at the far side of the gap: no interpolation needed.
  UGV_EXPECT_TRUE(g_history.at(210000, e) == Lookup::Ok);
}

UGV_TEST(PoseHistory, RingOverwritesTheOldest) {
  g_small.clear();
  for (uint32_t k = 0; k < 20; ++k) g_small.push(pose(k * 10000, static_cast<float>(k), 0, 0, 0));
  UGV_EXPECT_EQ(g_small.size(), 8u);
  UGV_EXPECT_EQ(g_small.oldest().t_us, 120000u);
  UGV_EXPECT_EQ(g_small.newest().t_us, 190000u);
  msg::Pose e;
  UGV_EXPECT_TRUE(g_small.at(115000, e) == Lookup::TooOld);
  // Every interval of the wrapped ring, at a third of the way.
  for (uint32_t k = 12; k < 19; ++k) {
    UGV_ASSERT_TRUE(g_small.at(k * 10000 + 2500, e) == Lookup::Ok);
    UGV_EXPECT_NEAR(e.x_m, k + 0.25, 1e-6);
  }
}

UGV_TEST(PoseHistory, WorksAcrossTheClockWrap) {
  g_small.clear();
  // 2^32 - 25000 us, then every 10 ms: the third entry is past the wrap.
  const uint32_t t0 = 0xFFFFFFFFu - 24999u;
  for (uint32_t k = 0; k < 6; ++k) g_small.push(pose(t0 + k * 10000u, k * 1.0f, 0, 0, 0));
  msg::Pose e;
  // t0 + 25000 is 0 after the wrap: 2.5 entries in.
  UGV_ASSERT_TRUE(g_small.at(0u, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.x_m, 2.5, 1e-6);
  UGV_ASSERT_TRUE(g_small.at(t0 + 5000u, e) == Lookup::Ok);
  UGV_EXPECT_NEAR(e.x_m, 0.5, 1e-6);
  UGV_EXPECT_TRUE(g_small.at(t0 - 1u, e) == Lookup::TooOld);
  UGV_EXPECT_TRUE(g_small.at(t0 + 50001u, e) == Lookup::InFuture);
}

UGV_TEST(PoseHistory, WrapAngle) {
  UGV_EXPECT_NEAR(msg::wrap_pi(3.5 * 3.14159265358979323846),
                  -0.5 * 3.14159265358979323846, 1e-12);
  UGV_EXPECT_NEAR(msg::wrap_pi(-3.14159265358979323846), 3.14159265358979323846,
                  1e-12);
  UGV_EXPECT_NEAR(msg::wrap_pi(0.25), 0.25, 0.0);
}

namespace {
// Dead reckoning's pose of tick `tick` at (x, 0), valid unless said otherwise.
msg::Pose dr_pose(uint32_t tick, double x, bool valid = true) {
  msg::Pose p;
  p.x_m = x;
  p.stamp_tick = tick;
  p.valid = valid;
  return p;
}
}  // namespace

UGV_TEST(PoseRecorder, RecordsStallsResumesAndRestarts) {
  g_small.clear();
  rt::Out<msg::Pose> in;
  pose_history::PoseRecorder rec(g_small, 3);
  rec.pose.bind(in);
  rec.step(0);
  UGV_EXPECT_TRUE(rec.state() == pose_history::RecorderState::Empty);
  in.write(5, dr_pose(5, 0.5, false));  // without fresh encoder counts: not history
  rec.step(5);
  UGV_EXPECT_TRUE(rec.state() == pose_history::RecorderState::Empty);
  UGV_EXPECT_EQ(g_small.size(), 0u);
  in.write(10, dr_pose(10, 1));
  rec.step(10);
  UGV_EXPECT_TRUE(rec.state() == pose_history::RecorderState::Recording);
  UGV_EXPECT_TRUE(rec.fresh());
  in.write(20, dr_pose(20, 2));
  UGV_EXPECT_EQ(g_small.newest().t_us, 10000u);  // master clock: tick · 1000 us
  rec.step(20);
  UGV_EXPECT_EQ(g_small.size(), 2u);
  // The same sample held for three releases: a stall.
  rec.step(30);
  rec.step(40);
  UGV_EXPECT_TRUE(rec.state() == pose_history::RecorderState::Recording);
  rec.step(50);
  UGV_EXPECT_TRUE(rec.state() == pose_history::RecorderState::Stalled);
  UGV_EXPECT_FALSE(rec.fresh());
  // Resumes with a newer pose: kept with the old ones.
  in.write(60, dr_pose(60, 6));
  rec.step(60);
  UGV_EXPECT_TRUE(rec.state() == pose_history::RecorderState::Recording);
  UGV_EXPECT_EQ(g_small.size(), 3u);
  for (uint32_t t = 70; t <= 90; t += 10) rec.step(t);
  UGV_EXPECT_TRUE(rec.state() == pose_history::RecorderState::Stalled);
  // The source restarted its clock: the history starts again.
  in.write(100, dr_pose(0, 0));
  rec.step(100);
  UGV_EXPECT_TRUE(rec.state() == pose_history::RecorderState::Recording);
  UGV_EXPECT_EQ(rec.restarts(), 1u);
  UGV_EXPECT_EQ(g_small.size(), 1u);
  UGV_EXPECT_EQ(g_small.newest().t_us, 0u);
}
