// GpsInput: the three GPS frames of one fix paired into one NF fix on the
// master's clock; the NF origin at the first good fix (or a given one).
#include "nodes/master/gps_input.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"
#include "machines/geo/local_frame.hpp"

using namespace ugv;
using namespace ugv::can;
using msg::FixQuality;
using msg::GpsFix;
using ugv::nodes::master::GpsInput;
using ugv::nodes::master::GpsInputConfig;

namespace {

constexpr double kLat0 = 32.7299, kLon0 = -97.1139;

struct Harness {
  NodeMonitor clock{"gps_clock"};
  GpsInput input;
  rt::In<GpsFix> out;
  uint32_t tick = 1000;
  uint32_t last_seq = 0;
  std::vector<GpsFix> fixes;

  explicit Harness(const GpsInputConfig& config = GpsInputConfig{}) : input(config, clock, "gps_input") {
    out.bind(input.fixes);
  }
  // The gps_lrf node's clock runs 7 ms behind ours.
  void heartbeat() {
    CanFrame f = make_frame(message(id::gps_lrf_heartbeat));
    pack_raw(f, heartbeat::node_time_us, tick * 1000u - 7000u);
    pack_raw(f, heartbeat::mode, 1);
    f.time_us = tick * 1000u;
    clock.on_heartbeat(f);
    clock.step(tick);
  }
  void fix(double lat, double lon, uint8_t seq, uint8_t quality, bool with_position = true, bool parity_ok = true) {
    const uint32_t sample_node_us = tick * 1000u - 7000u - 30000u;  // measured 30 ms ago
    if (with_position) {
      CanFrame p = make_frame(message(id::gps_position));
      pack(p, gps_position::latitude_deg, lat);
      pack(p, gps_position::longitude_deg, lon);
      pack_raw(p, gps_position::fix_parity, parity_ok ? (seq & 1u) : ((seq & 1u) ^ 1u));
      input.on_frame(p);
    }
    CanFrame t = make_frame(message(id::gps_time));
    pack_raw(t, gps_time::sample_time_us, sample_node_us);
    pack_raw(t, gps_time::fix_seq, seq);
    input.on_frame(t);
    CanFrame s = make_frame(message(id::gps_status));
    pack_raw(s, gps_status::quality, quality);
    pack_raw(s, gps_status::fix_seq, seq);
    input.on_frame(s);
    input.step(tick);
    const rt::Sample<GpsFix>& got = out.read(tick);
    if (got.seq != last_seq) {
      last_seq = got.seq;
      fixes.push_back(got.value);
    }
    tick += 50;
  }
};

}  // namespace

TEST(GpsInput, OriginAtTheFirstRtkFixAndPositionsInNf) {
  Harness h;
  h.heartbeat();
  h.fix(kLat0, kLon0, 0, 1);  // single point: not an origin
  EXPECT_EQ(h.input.counters().before_origin, 1u);
  EXPECT_TRUE(h.input.state() == ugv::nodes::master::GpsInputState::NoOrigin);
  h.fix(kLat0, kLon0, 1, 4);  // RTK fixed: the origin
  EXPECT_TRUE(h.input.state() == ugv::nodes::master::GpsInputState::Ready);
  ASSERT_EQ(h.fixes.size(), 1u);
  EXPECT_NEAR(h.fixes[0].x_m, 0.0, 1e-9);
  EXPECT_NEAR(h.fixes[0].y_m, 0.0, 1e-9);
  EXPECT_EQ(h.fixes[0].quality, FixQuality::RtkFixed);
  // 30 ms before the release, on our clock.
  EXPECT_EQ(h.fixes[0].sample_tick, h.tick - 50u - 30u);
  // 1e-5 deg of latitude north: ~1.109 m along X, nothing along Y beyond rounding.
  geo::LocalFrame frame;
  ASSERT_EQ(frame.set_origin(kLat0, kLon0), geo::GeoStatus::Ok);
  Eigen::Vector2d expected;
  ASSERT_EQ(frame.to_nf(kLat0 + 1e-5, kLon0 + 2e-5, expected), geo::GeoStatus::Ok);
  h.fix(kLat0 + 1e-5, kLon0 + 2e-5, 2, 5);  // RTK float after the origin: passed on
  ASSERT_EQ(h.fixes.size(), 2u);
  EXPECT_NEAR(h.fixes[1].x_m, expected.x(), 0.006);  // the 1e-7 deg quantisation on the bus
  EXPECT_NEAR(h.fixes[1].y_m, expected.y(), 0.006);
  EXPECT_EQ(h.fixes[1].quality, FixQuality::RtkFloat);
}

TEST(GpsInput, AGivenOriginIsUsedFromTheFirstFix) {
  GpsInputConfig c;
  c.origin_given = true;
  c.origin_lat_deg = kLat0;
  c.origin_lon_deg = kLon0;
  Harness h(c);
  h.heartbeat();
  h.fix(kLat0 + 1e-5, kLon0, 0, 1);
  ASSERT_EQ(h.fixes.size(), 1u);
  EXPECT_NEAR(h.fixes[0].x_m, 1.109, 0.01);
  EXPECT_NEAR(h.fixes[0].y_m, 0.0, 0.01);
}

TEST(GpsInput, PositionOfAnotherFixIsNotPaired) {
  Harness h;
  h.heartbeat();
  h.fix(kLat0, kLon0, 0, 4);
  ASSERT_EQ(h.fixes.size(), 1u);
  h.fix(kLat0 + 1e-4, kLon0, 1, 4, true, false);  // parity of another fix
  EXPECT_EQ(h.fixes.size(), 1u);
  EXPECT_EQ(h.input.counters().unpaired, 1u);
  // A fix without a position never inherits the one held before it.
  h.fix(kLat0 + 2e-4, kLon0, 2, 4, true);
  h.fix(0, 0, 3, 4, false);  // no position frame for seq 3
  h.fix(0, 0, 5, 4, false);  // nor for seq 5 (parity of seq 3's position, had it come)
  EXPECT_EQ(h.fixes.size(), 2u);
  EXPECT_EQ(h.input.counters().without_position, 2u);
  // A status without its time is not a fix.
  CanFrame s = make_frame(message(id::gps_status));
  pack_raw(s, gps_status::quality, 4);
  pack_raw(s, gps_status::fix_seq, 9);
  h.input.on_frame(s);
  EXPECT_EQ(h.input.counters().unpaired, 2u);
}

TEST(GpsInput, NoFixBeforeTheNodeClockIsKnown) {
  Harness h;
  h.fix(kLat0, kLon0, 0, 4);
  EXPECT_EQ(h.fixes.size(), 0u);
  EXPECT_EQ(h.input.counters().no_clock, 1u);
  h.heartbeat();
  h.fix(kLat0, kLon0, 1, 4);
  EXPECT_EQ(h.fixes.size(), 1u);
}

TEST(GpsInput, TickOfLocalTimeAcrossBothWraps) {
  using ugv::nodes::master::tick_of_local_us;
  EXPECT_EQ(tick_of_local_us(5000, 4970000, 1000), 4970u);
  EXPECT_EQ(tick_of_local_us(5000, 4970499, 1000), 4970u);
  EXPECT_EQ(tick_of_local_us(5000, 4970501, 1000), 4971u);
  EXPECT_EQ(tick_of_local_us(5000, 5002000, 1000), 5002u);  // slightly ahead of now
  // The microsecond clock wraps every 4294967 ticks; the tick count does not.
  const uint32_t tick = 4294967u * 3u + 100u;
  const uint32_t us_now = tick * 1000u;
  EXPECT_EQ(tick_of_local_us(tick, us_now - 250000u, 1000), tick - 250u);
}
