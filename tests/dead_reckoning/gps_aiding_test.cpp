// GPS aiding of dead reckoning: the complementary pull towards the fix (by hand:
// after n fixes at a constant offset D with gain g the remaining offset is
// D·(1−g)^n), weights by fix quality, the jump test, stale fixes, the alignment
// of a late fix to its own time, and the NoFix/Aiding/Holdover states.
#include <cmath>

#include "machines/dead_reckoning/dead_reckoning.hpp"
#include "machines/dead_reckoning/gps_aiding.hpp"
#include "runtime/rate_transition.hpp"
#include "tests/portable/ugv_test.hpp"

using namespace ugv;
using namespace ugv::dead_reckoning;

namespace {

GpsAidingParams no_snap() {
  GpsAidingParams p;
  p.snap_first_fix = false;
  return p;
}

// Dead reckoning and its aiding in one slot of 10 base ticks, in that order.
struct Rig {
  explicit Rig(const GpsAidingParams& p = {}) : aiding(dr, p) {}
  void release(int dl = 0, int dr_counts = 0) {
    left = static_cast<uint16_t>(left + dl);
    right = static_cast<uint16_t>(right + dr_counts);
    dr.set_encoders(msg::EncoderCounts{left, right});
    dr.release(rt::Release{tick, 10, rt::kNoSlot});
    aiding.release(rt::Release{tick, 10, rt::kNoSlot});
    tick += 10;
  }
  // A fix measured `age` ticks before the next release.
  void fix(double x, double y, msg::FixQuality q = msg::FixQuality::RtkFixed, uint32_t age = 0) {
    aiding.set_fix(msg::GpsFix{x, y, q, tick - age});
  }
  DeadReckoning dr;
  GpsAiding aiding;
  uint16_t left = 0, right = 0;
  uint32_t tick = 1000;
};

}  // namespace

UGV_TEST(GpsAiding, DeadReckoningAloneWithoutGps) {
  Rig r;
  r.release();
  for (int i = 0; i < 100; ++i) r.release(10, 10);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 1.0, 1e-12);
  UGV_EXPECT_TRUE(r.aiding.state() == GpsAidingState::NoFix);
  UGV_EXPECT_EQ(r.dr.pose().flags & msg::kGpsAided, 0);
  UGV_EXPECT_EQ(r.aiding.accepted(), 0u);
}

UGV_TEST(GpsAiding, FirstFixSetsThePosition) {
  Rig r;
  for (int i = 0; i < 5; ++i) r.release();
  r.fix(2.0, 1.0);
  r.release();
  UGV_EXPECT_TRUE(r.aiding.state() == GpsAidingState::Aiding);  // first_fix
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 2.0, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().y_m, 1.0, 1e-12);
  r.release();
  UGV_EXPECT_EQ(r.dr.pose().flags & msg::kGpsAided, msg::kGpsAided);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 2.0, 1e-12);
}

UGV_TEST(GpsAiding, RtkFixedPullsTowardsTheFix) {
  Rig r(no_snap());
  r.release();
  r.fix(1.0, 0.0);
  r.release();
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.2, 1e-12);  // gain 0.2
  for (int i = 0; i < 5; ++i) r.release();
  r.fix(1.0, 0.0);
  r.release();
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.36, 1e-12);
  for (int n = 3; n <= 10; ++n) {
    for (int i = 0; i < 5; ++i) r.release();
    r.fix(1.0, 0.0);
    r.release();
  }
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 1.0 - 0.1073741824, 1e-12);  // 1 − 0.8^10
  UGV_EXPECT_NEAR(r.dr.pose().y_m, 0.0, 1e-12);
  UGV_EXPECT_EQ(r.aiding.accepted(), 10u);
  UGV_EXPECT_NEAR(r.aiding.last_correction_x_m(), 0.2 * 0.134217728, 1e-12);  // 0.2 · 0.8^9
}

UGV_TEST(GpsAiding, WeightByFixQuality) {
  const msg::FixQuality qualities[] = {msg::FixQuality::RtkFloat, msg::FixQuality::Dgps, msg::FixQuality::Single,
                                  msg::FixQuality::Invalid, msg::FixQuality::Estimated};
  const double expected[] = {0.05, 0.01, 0.0, 0.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    Rig r(no_snap());
    r.release();
    r.fix(1.0, -1.0, qualities[i]);
    r.release();
    UGV_EXPECT_NEAR(r.dr.pose().x_m, expected[i], 1e-12);
    UGV_EXPECT_NEAR(r.dr.pose().y_m, -expected[i], 1e-12);
    UGV_EXPECT_EQ(r.aiding.ignored(), expected[i] > 0 ? 0u : 1u);
  }
  // Gains are ordered as a navigator expects: fixed > float > DGPS > single.
  Rig r;
  UGV_EXPECT_TRUE(r.aiding.gain(msg::FixQuality::RtkFixed) > r.aiding.gain(msg::FixQuality::RtkFloat));
  UGV_EXPECT_TRUE(r.aiding.gain(msg::FixQuality::RtkFloat) > r.aiding.gain(msg::FixQuality::Dgps));
  UGV_EXPECT_TRUE(r.aiding.gain(msg::FixQuality::Dgps) > r.aiding.gain(msg::FixQuality::Single));
  UGV_EXPECT_TRUE(r.aiding.margin_m(msg::FixQuality::Single) > r.aiding.margin_m(msg::FixQuality::RtkFixed));
}

// Top speed 2 m/s, RTK fixed margin 0.1 m per fix: 50 ticks after an accepted
// fix the next may be 2·0.05 + 0.2 = 0.3 m away; 10 m is a jump.
UGV_TEST(GpsAiding, JumpsFartherThanTheVehicleCouldDriveAreRejected) {
  Rig r;
  r.release();
  r.fix(0.0, 0.0);
  r.release();
  UGV_EXPECT_EQ(r.aiding.accepted(), 1u);
  for (int i = 0; i < 4; ++i) r.release();
  r.fix(10.0, 0.0);  // 50 ticks later
  r.release();
  UGV_EXPECT_EQ(r.aiding.rejected(), 1u);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.0, 0.0);
  for (int i = 0; i < 4; ++i) r.release();
  r.fix(0.25, 0.0);  // 100 ticks after the accepted one: 0.4 m allowed
  r.release();
  UGV_EXPECT_EQ(r.aiding.accepted(), 2u);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.05, 1e-12);  // 0.2 · 0.25
  // 3 s later (Holdover by then) 6 m is within 2·3 + 0.2 = 6.2 m.
  const uint32_t accepted_at = r.tick - 10;
  while (r.tick < accepted_at + 3000) r.release();
  UGV_EXPECT_TRUE(r.aiding.state() == GpsAidingState::Holdover);
  r.fix(6.0, 0.0);
  r.release();
  UGV_EXPECT_TRUE(r.aiding.state() == GpsAidingState::Aiding);  // reacquire
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.05 + 0.2 * (6.0 - 0.05), 1e-12);
}

UGV_TEST(GpsAiding, StaleFutureAndRepeatedFixesAreNotUsed) {
  Rig r;
  for (int i = 0; i < 40; ++i) r.release();
  r.fix(1.0, 1.0, msg::FixQuality::RtkFixed, 260);  // older than 250 ticks
  r.release();
  r.aiding.set_fix(msg::GpsFix{1.0, 1.0, msg::FixQuality::RtkFixed, r.tick + 10});  // from the future
  r.release();
  UGV_EXPECT_EQ(r.aiding.stale(), 2u);
  UGV_EXPECT_TRUE(r.aiding.state() == GpsAidingState::NoFix);
  r.fix(1.0, 1.0);
  r.release();
  const msg::GpsFix same{1.0, 1.0, msg::FixQuality::RtkFixed, r.tick - 10};  // the accepted fix again
  r.aiding.set_fix(same);
  r.release();
  UGV_EXPECT_EQ(r.aiding.stale(), 3u);
  UGV_EXPECT_EQ(r.aiding.accepted(), 1u);
  // Older than the dead-reckoning history (310 ticks) although young enough.
  GpsAidingParams p;
  p.max_age_ticks = 1000;
  Rig s(p);
  for (int i = 0; i < 60; ++i) s.release();
  s.fix(1.0, 1.0, msg::FixQuality::RtkFixed, 400);
  s.release();
  UGV_EXPECT_EQ(s.aiding.stale(), 1u);
  s.fix(NAN, 1.0);
  s.release();
  UGV_EXPECT_EQ(s.aiding.ignored(), 1u);
}

// Driving north at 1 m/s, a fix measured 100 ticks ago says where the vehicle
// was then (0.4 m); dead reckoning agrees for that time, so nothing is
// corrected although the vehicle is now at 0.5 m. A fix 0.5 m east of the track
// at that time (0.2 s after the first: within the jump allowance of
// 2 m/s · 0.2 s + 0.2 m) pulls east by 0.2 · 0.5.
UGV_TEST(GpsAiding, LateFixIsComparedWithThePositionWhenItWasMeasured) {
  Rig r(no_snap());
  r.release();
  for (int i = 0; i < 49; ++i) r.release(10, 10);
  r.fix(0.4, 0.0, msg::FixQuality::RtkFixed, 100);
  r.release(10, 10);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.5, 1e-12);
  UGV_EXPECT_NEAR(r.aiding.last_correction_x_m(), 0.0, 1e-12);
  UGV_EXPECT_EQ(r.aiding.accepted(), 1u);
  for (int i = 0; i < 19; ++i) r.release(10, 10);
  r.fix(0.6, 0.5, msg::FixQuality::RtkFixed, 100);  // DR at 0.7 m now, 0.6 m then
  r.release(10, 10);
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.7, 1e-12);
  UGV_EXPECT_NEAR(r.dr.pose().y_m, 0.1, 1e-12);
}

UGV_TEST(GpsAiding, HoldoverWhenFixesStopAndBackOnTheNextOne) {
  Rig r;
  r.release();
  r.fix(0.0, 0.0);
  r.release();
  const uint32_t accepted_at = r.tick - 10;
  while (r.tick <= accepted_at + 2000) r.release();
  UGV_EXPECT_TRUE(r.aiding.state() == GpsAidingState::Aiding);
  r.release();  // 2010 ticks after the last accepted fix
  UGV_EXPECT_TRUE(r.aiding.state() == GpsAidingState::Holdover);  // gps_lost
  r.release();
  UGV_EXPECT_EQ(r.dr.pose().flags & msg::kGpsAided, 0);
  for (int i = 0; i < 100; ++i) r.release(10, 10);  // dead reckoning goes on
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 1.0, 1e-12);
  r.fix(1.0, 0.0);
  r.release(10, 10);
  UGV_EXPECT_TRUE(r.aiding.state() == GpsAidingState::Aiding);  // reacquire
}

UGV_TEST(GpsAiding, FixesThroughAPort) {
  rt::Out<msg::GpsFix> fixes;
  Rig r(no_snap());
  r.aiding.fixes.bind(fixes);
  r.release();
  fixes.write(r.tick - 3, msg::GpsFix{1.0, 0.0, msg::FixQuality::RtkFixed, r.tick - 5});
  r.release();
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.2, 1e-12);
  r.release();  // the same fix, held: not used twice
  UGV_EXPECT_NEAR(r.dr.pose().x_m, 0.2, 1e-12);
  UGV_EXPECT_EQ(r.aiding.accepted(), 1u);
}
