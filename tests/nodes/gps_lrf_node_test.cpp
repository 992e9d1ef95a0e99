// The gps_lrf node end to end: NMEA bytes into the GPS ring, SCIP replies into
// the LRF ring, tick by tick; the SCIP commands out of the LRF transmit ring;
// frames out of its CanPort, decoded with the message map and, for scans,
// reassembled by ScanReceiver.
#include "nodes/gps_lrf/gps_lrf_node.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "machines/can/message_map.hpp"
#include "machines/can/scan_codec.hpp"
#include "machines/can/scan_receiver.hpp"
#include "machines/can/signal_codec.hpp"
#include "tests/nodes/node_test_wire.hpp"
#include "tests/scip/scip_capture.hpp"

namespace node = ugv::nodes::gps_lrf;
namespace can = ugv::can;
using node_test::nmea;
using node_test::Wire;

namespace {

constexpr uint32_t kFirst = 5000;

struct NodeRun {
  Wire wire;
  uint32_t tick = kFirst;
  NodeRun() { node::start(kFirst, wire.port()); }
  void ticks(uint32_t n) {
    for (uint32_t i = 0; i < n; ++i, ++tick) node::run_tick(tick, tick);
  }
  // The receiver's sentence at 16 bytes per tick (four times 38400 baud).
  void gps(const std::string& bytes, uint32_t after = 10) {
    for (size_t i = 0; i < bytes.size(); ++i) {
      node::gps_rx().push(static_cast<uint8_t>(bytes[i]));
      if (i % 16 == 15) ticks(1);
    }
    ticks(after);
  }
  // The sensor's reply at 32 bytes per tick (about 320 kbit/s: faster than any
  // URG line, so the ring's drain rate is what is tested).
  void lrf(const std::string& bytes, uint32_t after = 5) {
    for (size_t i = 0; i < bytes.size(); ++i) {
      node::lrf_rx().push(static_cast<uint8_t>(bytes[i]));
      if (i % 32 == 31) ticks(1);
    }
    ticks(after);
  }
  std::string commands() {
    std::string out;
    uint8_t b = 0;
    while (node::lrf_tx().pop(b)) out += static_cast<char>(b);
    return out;
  }
};

// The driver's start-up up to streaming; returns the commands it sent.
std::string bring_up(NodeRun& r) {
  std::string sent;
  r.ticks(2);
  sent += r.commands();
  r.lrf(scip_test::simple_reply("QT", "00"));
  sent += r.commands();
  r.lrf(scip_test::simple_reply("BM", "00"));
  sent += r.commands();
  r.lrf(scip_test::simple_reply(scip_test::md_echo("MD", 44, 725, 1, 0, 0), "00"));
  sent += r.commands();
  return sent;
}

}  // namespace

TEST(GpsLrfNode, GgaBecomesPositionTimeStatus) {
  NodeRun r;
  const uint32_t at = r.tick;
  r.gps(nmea("GPGGA,123519.25,4807.0381234,N,01131.0004567,W,4,12,0.87,545.4,M,46.9,M,1.5,0031"));
  const auto p = r.wire.with_id(can::id::gps_position);
  const auto t = r.wire.with_id(can::id::gps_time);
  const auto s = r.wire.with_id(can::id::gps_status);
  ASSERT_EQ(p.size(), 1u);
  ASSERT_EQ(t.size(), 1u);
  ASSERT_EQ(s.size(), 1u);
  // 1e-7° steps: within 1.1 cm.
  EXPECT_NEAR(can::unpack(p[0], can::gps_position::latitude_deg), 48.0 + 7.0381234 / 60.0, 1e-7);
  EXPECT_NEAR(can::unpack(p[0], can::gps_position::longitude_deg), -(11.0 + 31.0004567 / 60.0), 1e-7);
  EXPECT_EQ(can::unpack_raw(p[0], can::gps_position::fix_parity), 0);
  EXPECT_EQ(can::unpack_raw(t[0], can::gps_time::sample_time_us), static_cast<int64_t>(at) * 1000);
  EXPECT_NEAR(can::unpack(t[0], can::gps_time::utc_time_s), 12 * 3600 + 35 * 60 + 19.25, 1e-6);
  EXPECT_EQ(can::unpack_raw(t[0], can::gps_time::fix_seq), 0);
  EXPECT_EQ(can::unpack_raw(s[0], can::gps_status::quality), 4);
  EXPECT_EQ(can::unpack_raw(s[0], can::gps_status::satellites), 12);
  EXPECT_NEAR(can::unpack(s[0], can::gps_status::hdop), 0.87, 1e-9);
  EXPECT_NEAR(can::unpack(s[0], can::gps_status::altitude_m), 545.4, 0.05);
  EXPECT_NEAR(can::unpack(s[0], can::gps_status::diff_age_s), 1.5, 0.05);
  // Frames of one fix leave in id order: position, time, status.
  std::vector<uint16_t> ids;
  for (const auto& f : r.wire.frames) {
    if (f.id != can::id::gps_lrf_heartbeat) ids.push_back(f.id);
  }
  EXPECT_EQ(ids, (std::vector<uint16_t>{can::id::gps_position, can::id::gps_time, can::id::gps_status}));

  // Without a fix: time and status (quality 0), no position; the sequence goes on.
  r.gps(nmea("GPGGA,123520.00,,,,,0,00,,,M,,M,,"));
  EXPECT_EQ(r.wire.with_id(can::id::gps_position).size(), 1u);
  const auto t2 = r.wire.with_id(can::id::gps_time);
  ASSERT_EQ(t2.size(), 2u);
  EXPECT_EQ(can::unpack_raw(t2[1], can::gps_time::fix_seq), 1);
  EXPECT_EQ(can::unpack_raw(r.wire.with_id(can::id::gps_status)[1], can::gps_status::quality), 0);
}

TEST(GpsLrfNode, RmcBecomesVelocityWhenValid) {
  NodeRun r;
  r.gps(nmea("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"));
  r.gps(nmea("GPRMC,123520,V,,,,,,,230394,,"));  // no fix: nothing
  std::string bad = nmea("GPRMC,123521,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W");
  bad[3] = 'X';  // checksum no longer matches
  r.gps(bad);
  const auto v = r.wire.with_id(can::id::gps_velocity);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(can::unpack(v[0], can::gps_velocity::speed_mps), 22.4 * 1852.0 / 3600.0, 0.005);
  EXPECT_NEAR(can::unpack(v[0], can::gps_velocity::course_deg), 84.4, 0.005);
  EXPECT_EQ(node::counters().nmea_rejected, 1u);
}

TEST(GpsLrfNode, DriverStartUpCommands) {
  NodeRun r;
  r.ticks(2);
  EXPECT_EQ(r.commands(), "\nQT\n");  // the probe begins with an LF of its own
  r.lrf(scip_test::simple_reply("QT", "00"));
  EXPECT_EQ(r.commands(), "BM\n");
  r.lrf(scip_test::simple_reply("BM", "00"));
  EXPECT_EQ(r.commands(), "MD0044072501000\n");
  r.lrf(scip_test::simple_reply(scip_test::md_echo("MD", 44, 725, 1, 0, 0), "00"));
  EXPECT_EQ(r.commands(), "");
  EXPECT_TRUE(node::lrf_driver().state() == ugv::scip::DriverState::Streaming);
}

TEST(GpsLrfNode, TheDriverSetsTheBoardsLrfBitRate) {
  // With the board's bit-rate setter in its Config, the node's driver moves the
  // line to 750000 after the probe, and the board's UART follows its "00".
  struct Board {
    std::vector<uint32_t> rates;
    static void set(void* self, uint32_t bitrate) { static_cast<Board*>(self)->rates.push_back(bitrate); }
  };
  static Board board;
  board.rates.clear();
  node::Config config;
  config.lrf_bitrate = ugv::scip::BitrateSink{&board, &Board::set};
  NodeRun r;
  node::start(kFirst, r.wire.port(), config);  // again, now with the setter
  r.ticks(2);
  EXPECT_EQ(r.commands(), "\nQT\n");
  EXPECT_EQ(board.rates, (std::vector<uint32_t>{115200}));  // opened at the power-on rate
  r.lrf(scip_test::simple_reply("QT", "00"));
  EXPECT_EQ(r.commands(), "SS750000\n");
  r.lrf(scip_test::simple_reply("SS750000", "00"));
  EXPECT_EQ(board.rates, (std::vector<uint32_t>{115200, 750000}));
  EXPECT_EQ(node::lrf_driver().line_bitrate(), 750000u);
  EXPECT_EQ(r.commands(), "");  // the sensor settles at its new rate
  r.ticks(100);
  EXPECT_EQ(r.commands(), "BM\n");
  EXPECT_EQ(node::counters().scip_errors, 0u);
}

TEST(GpsLrfNode, FullScanReachesTheReceiver) {
  NodeRun r;
  bring_up(r);
  const std::vector<uint32_t> ranges = scip_test::pattern(682, 5600, 7);
  const uint32_t reply_tick = r.tick;
  r.lrf(scip_test::scan_reply(scip_test::md_echo("MD", 44, 725, 1, 0, 0), 123456, ranges), 200);
  ASSERT_EQ(node::counters().scans_submitted, 1u);
  EXPECT_EQ(node::counters().scans_sent, 1u);

  static can::ScanReceiver rx("gps_lrf_test.rx");
  struct Sink {
    can::LaserScan scan;
    int scans = 0;
    static void on(void* self, const can::LaserScan& s) {
      auto* k = static_cast<Sink*>(self);
      k->scan = s;
      ++k->scans;
    }
  };
  static Sink sink;
  sink.scans = 0;
  rx.set_sink(&Sink::on, &sink);
  for (const auto& f : r.wire.frames) {
    if (f.id >= can::id::scan_begin && f.id <= can::id::scan_end) rx.feed(f);
  }
  ASSERT_EQ(sink.scans, 1);
  const can::LaserScan& s = sink.scan;
  EXPECT_EQ(s.first_step, 44);
  EXPECT_EQ(s.last_step, 725);
  EXPECT_EQ(s.cluster, 1);
  ASSERT_EQ(s.count, 682);
  for (size_t i = 0; i < ranges.size(); ++i) {
    const uint16_t expect = can::decode_range(can::encode_range(static_cast<uint16_t>(ranges[i])));
    ASSERT_EQ(s.range_mm[i], expect) << "range " << i;
    ASSERT_LE(expect > ranges[i] ? expect - ranges[i] : ranges[i] - expect, 1u);
  }
  // Step 0 lies one sweep (to step 725) before the reply's first byte.
  EXPECT_EQ(s.start_time_us, reply_tick * 1000u - (726u * 100000u) / 1024u);
  EXPECT_EQ(node::counters().scip_errors, 0u);
}

TEST(GpsLrfNode, HeartbeatStatusAndBadScans) {
  NodeRun r;
  bring_up(r);
  // A scan with a broken block sum is dropped and counted as an input error.
  std::string reply = scip_test::scan_reply(scip_test::md_echo("MD", 44, 725, 1, 0, 0), 1, scip_test::pattern(682));
  reply[40] = reply[40] == '0' ? '1' : '0';
  r.lrf(reply);
  r.ticks(1000);
  EXPECT_EQ(node::counters().scans_submitted, 0u);
  const auto st = r.wire.with_id(can::id::gps_lrf_status);
  ASSERT_GE(st.size(), 1u);
  EXPECT_GE(can::unpack_raw(st.back(), can::node_status::input_errors), 1);
  const auto hb = r.wire.with_id(can::id::gps_lrf_heartbeat);
  ASSERT_GE(hb.size(), 10u);
  EXPECT_EQ(can::unpack_raw(hb[0], can::heartbeat::mode), 0);
  char buf[512];
  ugv::rt::Text out(buf, sizeof buf);
  node::format_status(out);
  EXPECT_NE(std::string(out.c_str()).find("gps_lrf node"), std::string::npos);
}
