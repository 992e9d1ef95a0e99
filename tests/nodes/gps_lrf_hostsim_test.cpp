// The gps_lrf node against hostsim's URG-04LX at its real byte timing: the
// sensor's bytes reach the node's LRF ring as its UART takes them in, tick by
// tick; the node's commands reach the sensor when their last byte has left the
// node's UART. The line between them models the bit rates of both ends: the
// node's UART is set through the node's bit-rate hook, the sensor switches
// after its SS and RS replies. Scans are counted where the node puts them: as
// complete scans on CAN, reassembled by a ScanReceiver.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hostsim/sensors/lrf.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/scan_receiver.hpp"
#include "nodes/gps_lrf/gps_lrf_node.hpp"
#include "tests/hostsim/hostsim_test_support.hpp"

namespace node = ugv::nodes::gps_lrf;
namespace can = ugv::can;
namespace hs = ugv::hostsim::sensors;
namespace w = ugv::hostsim::world;
using ugv::hostsim::test::ScriptedWorld;

namespace {

constexpr int64_t kMs = 1'000'000;
constexpr uint32_t kFirst = 7000;

// The RS-232 line. At equal rates bytes pass unchanged. A UART at another
// rate than the sender's frames whatever it sees of the bits into garbage:
// about one frame per byte sent when it is faster than the sender, fewer (its
// rate over the sender's) when it is slower. The garbage holds no LF or CR: a
// wrong rate gives no line ends here (on a real line one may come by chance,
// which the parser's sums and the driver's timeouts cover as well).
class LrfLine {
 public:
  explicit LrfLine(hs::Urg04lx& sensor) : sensor_(sensor) {}

  ugv::scip::BitrateSink sink() { return {this, &LrfLine::set_node_baud}; }
  uint32_t node_baud() const { return node_baud_; }
  uint64_t garbled_to_node() const { return garbled_to_node_; }
  uint64_t garbled_to_sensor() const { return garbled_to_sensor_; }

  // The sensor's bytes up to t_ns into the node's receive ring.
  void to_node(int64_t t_ns) {
    bytes_.clear();
    bauds_.clear();
    sensor_.poll(t_ns, bytes_, bauds_);
    for (size_t i = 0; i < bytes_.size(); ++i) {
      if (bauds_[i] == node_baud_) {
        node::lrf_rx().push(bytes_[i]);
        continue;
      }
      to_node_frames_ += frames_per_byte(bauds_[i], node_baud_);
      for (; to_node_frames_ >= 1.0; to_node_frames_ -= 1.0) {
        node::lrf_rx().push(garbage());
        ++garbled_to_node_;
      }
    }
  }

  // The node's commands, each received by the sensor when its last byte has
  // left the node's UART.
  void to_sensor(int64_t t_ns) {
    std::string out;
    uint8_t b = 0;
    while (node::lrf_tx().pop(b)) out.push_back(static_cast<char>(b));
    if (out.empty()) return;
    const int64_t on_line_ns = static_cast<int64_t>(out.size()) * 10 * 1'000'000'000 / node_baud_;
    if (sensor_.baud() != node_baud_) {
      std::string seen;
      for (size_t i = 0; i < out.size(); ++i) {
        to_sensor_frames_ += frames_per_byte(node_baud_, sensor_.baud());
        for (; to_sensor_frames_ >= 1.0; to_sensor_frames_ -= 1.0) seen.push_back(static_cast<char>(garbage()));
      }
      garbled_to_sensor_ += seen.size();
      out = seen;
    }
    sent_ += out;
    sensor_.receive(out, t_ns + on_line_ns);
  }
  const std::string& sent() const { return sent_; }

 private:
  static void set_node_baud(void* self, uint32_t baud) { static_cast<LrfLine*>(self)->node_baud_ = baud; }
  static double frames_per_byte(uint32_t sender_baud, uint32_t receiver_baud) {
    return receiver_baud >= sender_baud ? 1.0 : static_cast<double>(receiver_baud) / sender_baud;
  }
  uint8_t garbage() {
    for (;;) {
      noise_ ^= noise_ << 13;
      noise_ ^= noise_ >> 7;
      noise_ ^= noise_ << 17;
      const auto b = static_cast<uint8_t>(noise_ >> 24);
      if (b != '\n' && b != '\r') return b;
    }
  }

  hs::Urg04lx& sensor_;
  uint32_t node_baud_ = 115200;  // the board opens the UART at the power-on rate
  double to_node_frames_ = 0.0;
  double to_sensor_frames_ = 0.0;
  uint64_t noise_ = 0x9E3779B97F4A7C15ull;
  uint64_t garbled_to_node_ = 0;
  uint64_t garbled_to_sensor_ = 0;
  std::vector<uint8_t> bytes_;
  std::vector<uint32_t> bauds_;
  std::string sent_;
};

// Complete scans as the master would see them, with the tick of their scan_end.
struct ScanCounter {
  can::ScanReceiver rx{"gps_lrf_hostsim_test.rx"};
  std::vector<uint32_t> ticks;  // one per complete scan
  uint32_t now = 0;
  uint16_t last_count = 0;
  ScanCounter() { rx.set_sink(&ScanCounter::on, this); }
  static void on(void* self, const can::LaserScan& s) {
    auto* k = static_cast<ScanCounter*>(self);
    k->ticks.push_back(k->now);
    k->last_count = s.count;
  }
  static bool try_send(void* self, const can::CanFrame& f) {
    auto* k = static_cast<ScanCounter*>(self);
    if (f.id >= can::id::scan_begin && f.id <= can::id::scan_end) k->rx.feed(f);
    return true;
  }
  can::CanPort port() { return can::CanPort{this, &ScanCounter::try_send}; }
  // Complete scans whose end arrived in [from, to) ticks after kFirst.
  size_t between(uint32_t from_ms, uint32_t to_ms) const {
    size_t n = 0;
    for (uint32_t t : ticks) n += (t >= kFirst + from_ms && t < kFirst + to_ms) ? 1 : 0;
    return n;
  }
};

struct Bench {
  ScriptedWorld world;
  hs::LrfParams params;
  std::unique_ptr<hs::Urg04lx> sensor;
  std::unique_ptr<LrfLine> line;
  ScanCounter scans;
  int64_t t0_ns = 0;  // sensor time of the node's first tick
  uint32_t tick = kFirst;

  Bench() {
    // Driving north at 0.3 m/s past a wall on its right and a post ahead.
    world.speed_mps = 0.3;
    world.obstacles.walls = {{{-5.0, 2.0}, {20.0, 2.0}}};
    world.obstacles.cylinders = {{{6.0, 0.0}, 0.127}};
    sensor = std::make_unique<hs::Urg04lx>(params, world, w::Rng::stream(3, "lrf"), w::Rng::stream(3, "lrf.fault"));
    line = std::make_unique<LrfLine>(*sensor);
  }
  // The sensor alone until t_ns (what another node did with it before).
  void sensor_alone(const std::string& commands, int64_t until_ns) {
    sensor->receive(commands, 0);
    std::vector<uint8_t> sink;
    for (int64_t t = kMs; t <= until_ns; t += kMs) {
      sink.clear();
      sensor->poll(t, sink);
    }
    t0_ns = until_ns + kMs;
  }
  void start(uint32_t bitrate) {
    node::Config config;
    config.lrf.bitrate = bitrate;
    config.lrf_bitrate = line->sink();
    node::start(kFirst, scans.port(), config);
  }
  void run_ms(uint32_t n) {
    for (uint32_t i = 0; i < n; ++i, ++tick) {
      const int64_t t = t0_ns + static_cast<int64_t>(tick - kFirst) * kMs;
      line->to_node(t);
      scans.now = tick;
      node::run_tick(tick, tick);
      line->to_sensor(t);
    }
  }
};

}  // namespace

TEST(GpsLrfHostsim, At750000EveryRevolutionsScanReachesTheBus) {
  Bench b;
  b.start(750000);
  b.run_ms(8000);
  EXPECT_EQ(node::lrf_driver().state_name(), std::string("Streaming"));
  EXPECT_EQ(b.line->node_baud(), 750000u);
  EXPECT_EQ(b.sensor->baud(), 750000u);
  EXPECT_EQ(node::lrf_driver().line_bitrate(), 750000u);
  // Up within the first second (silent QT of the SCIP 1.1 sensor: 300 ms, the
  // settling after SS: 100 ms); from then on one scan per revolution.
  for (uint32_t s = 1; s < 8; ++s) {
    EXPECT_GE(b.scans.between(s * 1000, (s + 1) * 1000), 9u) << "second " << s;
  }
  EXPECT_EQ(b.scans.last_count, 682u);
  const node::Counters c = node::counters();
  EXPECT_EQ(c.lrf_overflows, 0u);
  EXPECT_EQ(c.scip_errors, 0u);
  EXPECT_EQ(c.scans_refused, 0u);  // the sender is done long before the next scan
  EXPECT_EQ(b.sensor->scans_skipped(), 0u);
  EXPECT_EQ(b.line->garbled_to_node() + b.line->garbled_to_sensor(), 0u);
  EXPECT_EQ(node::lrf_driver().faults().resets, 0u);
  std::printf("750000 baud: %zu complete scans in seconds 1..8 (%.1f per second)\n", b.scans.between(1000, 8000),
              b.scans.between(1000, 8000) / 7.0);
}

TEST(GpsLrfHostsim, At115200OnlyEveryOtherRevolutionsScanFitsTheLine) {
  Bench b;
  b.start(0);  // no SS: the power-on rate
  b.run_ms(8000);
  EXPECT_EQ(node::lrf_driver().state_name(), std::string("Streaming"));
  EXPECT_EQ(b.sensor->baud(), 115200u);
  const size_t n = b.scans.between(1000, 8000);
  EXPECT_LE(n, 7u * 6u);
  EXPECT_GE(n, 7u * 4u);
  EXPECT_GT(b.sensor->scans_skipped(), 0u);
  EXPECT_EQ(node::counters().lrf_overflows, 0u);
  std::printf("115200 baud: %zu complete scans in seconds 1..8 (%.1f per second)\n", n, n / 7.0);
}

TEST(GpsLrfHostsim, ARestartedNodeFindsTheSensorStillAt750000) {
  // Another run of the node left the sensor in SCIP 2.0 at 750000, streaming
  // (the worst case: its bytes flood the node's UART at 115200 as garbage) or
  // idle (the line is silent at 115200).
  for (const bool streaming : {true, false}) {
    Bench b;
    b.sensor_alone(std::string("SCIP2.0\nSS750000\n") + (streaming ? "MD0044072501000\n" : ""), 500 * kMs);
    ASSERT_EQ(b.sensor->baud(), 750000u);
    b.start(750000);
    b.run_ms(10000);
    const ugv::scip::ScipDriver& d = node::lrf_driver();
    EXPECT_EQ(d.state_name(), std::string("Streaming")) << streaming;
    EXPECT_EQ(d.line_bitrate(), 750000u) << streaming;
    EXPECT_EQ(b.line->node_baud(), 750000u) << streaming;
    EXPECT_EQ(d.faults().bitrate_hunts, 1u) << streaming;  // 115200 did not answer; 750000 next
    EXPECT_GT(b.line->garbled_to_sensor(), 0u) << streaming;
    if (streaming) {
      EXPECT_GT(b.line->garbled_to_node(), 0u);
    }
    // Recovered within 3 timeouts at 115200 (1 s each while garbage keeps the
    // line busy, 300 ms when it is silent), then a scan every revolution.
    const uint32_t settled_ms = streaming ? 4000 : 2000;
    for (uint32_t s = settled_ms; s < 10000; s += 1000) {
      EXPECT_GE(b.scans.between(s, s + 1000), 9u) << "streaming " << streaming << ", from " << s << " ms";
    }
    EXPECT_EQ(node::counters().lrf_overflows, 0u) << streaming;
    std::printf("restart (%s sensor at 750000): %zu hunts, first complete scan at %u ms\n",
                streaming ? "streaming" : "idle", static_cast<size_t>(d.faults().bitrate_hunts),
                b.scans.ticks.empty() ? 0u : b.scans.ticks.front() - kFirst);
  }
}
