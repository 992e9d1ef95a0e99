// ScipDriver against a scripted sensor: the test plays the URG-04LX, answering
// the command lines the driver writes with replies built from the
// specification, and states the exact tick at which each timeout fires.
#include "machines/scip/scip_driver.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/scip/scip_capture.hpp"
#include "tests/scip/scip_recorder.hpp"

using namespace ugv::scip;
using namespace scip_test;

namespace {

// The start-up without a change of bit rate (the tests of the other steps).
DriverConfig fixed_rate() {
  DriverConfig c;
  c.bitrate = 0;
  return c;
}

struct Rig {
  ScipParser parser;
  ScipDriver driver;
  std::vector<std::string> sent;  // command lines, without their LF
  size_t fresh_lines = 0;         // writes that began with an LF of their own
  std::vector<uint32_t> rates;    // every rate the board's UART was set to
  size_t scans = 0;
  uint32_t last_timestamp = 0;
  bool refuse = false;
  uint32_t tick = 0;

  explicit Rig(const DriverConfig& config = fixed_rate()) : driver(config) {
    driver.connect(parser, ByteSink{this, &Rig::write}, BitrateSink{this, &Rig::set_rate});
    driver.set_scan_consumer(ScanConsumer{this, &Rig::take});
  }
  static bool write(void* c, const uint8_t* bytes, size_t n) {
    auto* self = static_cast<Rig*>(c);
    if (self->refuse) return false;
    std::string line(reinterpret_cast<const char*>(bytes), n);
    EXPECT_EQ(line.back(), '\n');
    line.pop_back();
    if (!line.empty() && line.front() == '\n') {
      ++self->fresh_lines;
      line.erase(0, 1);
    }
    EXPECT_EQ(line.find('\n'), std::string::npos) << "one command per write";
    self->sent.push_back(line);
    return true;
  }
  static void set_rate(void* c, uint32_t bitrate) { static_cast<Rig*>(c)->rates.push_back(bitrate); }
  static void take(void* c, const Scan& s) {
    auto* self = static_cast<Rig*>(c);
    ++self->scans;
    self->last_timestamp = s.timestamp_ms;
  }
  void step(uint32_t n = 1) {
    for (uint32_t i = 0; i < n; ++i) driver.step(tick++);
  }
  // Steps until the state leaves `s` (at most `limit` releases); returns the
  // tick of the release that changed it.
  uint32_t step_while(DriverState s, uint32_t limit = 100000) {
    for (uint32_t i = 0; i < limit && driver.state() == s; ++i) step();
    return tick - 1;
  }
  void sensor(const std::string& bytes) { feed(parser, bytes); }
  std::string last() const { return sent.empty() ? std::string() : sent.back(); }
  bool in(DriverState s) const { return driver.state() == s; }
};

const std::string kMd = "MD0044072501000";

// Start-up of a SCIP 2.0 sensor up to the state after the scan request.
void bring_up(Rig& r) {
  r.step();
  ASSERT_EQ(r.last(), "QT");
  r.sensor(simple_reply("QT", "00"));
  r.step();
  ASSERT_EQ(r.last(), "BM");
  r.sensor(simple_reply("BM", "00"));
  r.step();
  ASSERT_TRUE(r.in(DriverState::Request));
}

void stream(Rig& r) {
  bring_up(r);
  ASSERT_EQ(r.last(), kMd);
  r.sensor(simple_reply(kMd, "00"));
  r.step();
  ASSERT_TRUE(r.in(DriverState::Streaming));
}

}  // namespace

TEST(ScipDriver, StartsUpAScip20SensorAndStreams) {
  Rig r;
  EXPECT_TRUE(r.in(DriverState::Start));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Probe));
  EXPECT_EQ(r.last(), "QT");
  r.sensor(simple_reply("QT", "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::LaserOn));
  EXPECT_EQ(r.last(), "BM");
  r.sensor(simple_reply("BM", "02"));  // already on: fine
  r.step();
  EXPECT_TRUE(r.in(DriverState::Request));
  EXPECT_EQ(r.last(), kMd);
  r.sensor(simple_reply(kMd, "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Streaming));
  for (uint32_t k = 1; k <= 3; ++k) {
    r.sensor(scan_reply(kMd, 100 * k, pattern(682)));
    r.step(100);
  }
  EXPECT_TRUE(r.in(DriverState::Streaming));
  EXPECT_EQ(r.scans, 3u);
  EXPECT_EQ(r.driver.scans(), 3u);
  EXPECT_EQ(r.last_timestamp, 300u);
  EXPECT_EQ(r.sent, (std::vector<std::string>{"QT", "BM", kMd}));
  EXPECT_FALSE(r.driver.found_scip11());
  const DriverFaults& f = r.driver.faults();
  EXPECT_EQ(f.resets + f.stalls + f.garbled + f.unanswered + f.status_errors + f.bad_replies, 0u);
}

TEST(ScipDriver, SwitchesAScip11SensorToScip20) {
  Rig r;
  r.step();
  r.sensor("QT\nE\n\n");  // SCIP 1.1 does not know QT: a 1-character status, no sum
  r.step();
  EXPECT_TRUE(r.in(DriverState::Switch));
  EXPECT_EQ(r.last(), "SCIP2.0");
  r.sensor("SCIP2.0\n0\n\n");
  r.step();
  EXPECT_TRUE(r.in(DriverState::LaserOn));
  EXPECT_EQ(r.last(), "BM");
  r.sensor(simple_reply("BM", "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Request));
  EXPECT_TRUE(r.driver.found_scip11());
  EXPECT_EQ(r.driver.faults().status_errors, 0u);  // the refused probe is the answer, not a fault
  EXPECT_EQ(r.sent, (std::vector<std::string>{"QT", "SCIP2.0", "BM", kMd}));
}

TEST(ScipDriver, SwitchesBlindWhenTheProbeIsUnanswered) {
  DriverConfig c = fixed_rate();
  c.stall_ticks = 50;
  Rig r(c);
  r.step();  // tick 0: QT
  EXPECT_EQ(r.step_while(DriverState::Probe), 50u);
  EXPECT_TRUE(r.in(DriverState::Switch));
  EXPECT_EQ(r.last(), "SCIP2.0");
  EXPECT_EQ(r.driver.faults().silent_probes, 1u);
  r.sensor("SCIP2.0\n0\n\n");
  r.step();
  EXPECT_TRUE(r.in(DriverState::LaserOn));
}

TEST(ScipDriver, StalledStreamResetsAndStartsAgain) {
  Rig r;  // stall after 300 ticks without a byte
  stream(r);
  r.sensor(scan_reply(kMd, 1, pattern(682)));
  r.step();
  const uint32_t last_byte = r.tick - 1;
  EXPECT_EQ(r.step_while(DriverState::Streaming), last_byte + 300);
  EXPECT_TRUE(r.in(DriverState::Resetting));
  EXPECT_EQ(r.last(), "RS");
  EXPECT_EQ(r.driver.faults().stalls, 1u);
  EXPECT_EQ(r.driver.faults().resets, 1u);
  r.sensor(simple_reply("RS", "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Probe));
  EXPECT_EQ(r.last(), "QT");
  EXPECT_EQ(r.driver.faults().reset_unanswered, 0u);
}

TEST(ScipDriver, UnansweredResetGoesOnWithTheStartUp) {
  DriverConfig c = fixed_rate();
  c.stall_ticks = 40;
  Rig r(c);
  stream(r);
  const uint32_t reset_at = r.step_while(DriverState::Streaming);
  EXPECT_EQ(r.last(), "RS");
  EXPECT_EQ(r.step_while(DriverState::Resetting), reset_at + 40);
  EXPECT_TRUE(r.in(DriverState::Probe));
  EXPECT_EQ(r.last(), "QT");
  EXPECT_EQ(r.driver.faults().reset_unanswered, 1u);
}

TEST(ScipDriver, GarbledSensorResetsAfterThreeBadRepliesInARow) {
  Rig r;
  stream(r);
  std::string bad = scan_reply(kMd, 5, pattern(682));
  bad[16 + 4 + 6 + 64] ^= 1;  // first block's sum
  // Two bad, one good, two bad: never three in a row.
  r.sensor(bad + bad + scan_reply(kMd, 6, pattern(682)) + bad + bad);
  r.step();
  EXPECT_TRUE(r.in(DriverState::Streaming));
  EXPECT_EQ(r.scans, 1u);
  r.sensor(bad);
  r.step();
  EXPECT_TRUE(r.in(DriverState::Resetting));
  EXPECT_EQ(r.last(), "RS");
  EXPECT_EQ(r.driver.faults().garbled, 1u);
  EXPECT_EQ(r.driver.faults().bad_replies, 5u);
  EXPECT_EQ(r.parser.counters().sum_errors, 5u);
}

TEST(ScipDriver, RefusedLaserIsRetriedThenReset) {
  Rig r;
  r.step();
  r.sensor(simple_reply("QT", "00"));
  r.step();
  ASSERT_TRUE(r.in(DriverState::LaserOn));
  for (int k = 1; k <= 2; ++k) {
    r.sensor(simple_reply("BM", "01"));  // laser malfunction
    r.step();
    EXPECT_TRUE(r.in(DriverState::LaserOn));
    EXPECT_EQ(r.driver.faults().status_errors, static_cast<uint32_t>(k));
    EXPECT_EQ(r.last(), "BM");
  }
  EXPECT_EQ(r.sent.size(), 4u);  // QT, BM, BM, BM
  r.sensor(simple_reply("BM", "01"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Resetting));
  EXPECT_EQ(r.driver.faults().garbled, 1u);
  EXPECT_EQ(r.driver.faults().status_errors, 3u);
}

TEST(ScipDriver, RefusedRequestIsRetried) {
  Rig r;
  bring_up(r);
  r.sensor(simple_reply(kMd, "04"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Request));
  EXPECT_EQ(r.driver.faults().status_errors, 1u);
  EXPECT_EQ(r.sent, (std::vector<std::string>{"QT", "BM", kMd, kMd}));
  r.sensor(simple_reply(kMd, "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Streaming));
}

TEST(ScipDriver, SilentRequestResets) {
  DriverConfig c = fixed_rate();
  c.stall_ticks = 60;
  Rig r(c);
  bring_up(r);
  const uint32_t sent_at = r.tick - 1;
  EXPECT_EQ(r.step_while(DriverState::Request), sent_at + 60);
  EXPECT_TRUE(r.in(DriverState::Resetting));
  EXPECT_EQ(r.driver.faults().stalls, 1u);
}

TEST(ScipDriver, SilentSwitchResets) {
  DriverConfig c = fixed_rate();
  c.stall_ticks = 30;
  Rig r(c);
  r.step();
  r.sensor("QT\nE\n\n");
  r.step();
  ASSERT_TRUE(r.in(DriverState::Switch));
  const uint32_t sent_at = r.tick - 1;
  EXPECT_EQ(r.step_while(DriverState::Switch), sent_at + 30);
  EXPECT_TRUE(r.in(DriverState::Resetting));
  EXPECT_EQ(r.last(), "RS");
  EXPECT_EQ(r.driver.faults().stalls, 1u);
}

TEST(ScipDriver, UnansweredCommandWhileBytesStillFlow) {
  // A stream left running keeps bytes coming, so nothing stalls, but BM gets
  // no answer: after reply_timeout_ticks that is a fault of its own kind.
  DriverConfig c = fixed_rate();
  c.reply_timeout_ticks = 200;
  Rig r(c);
  r.step();
  r.sensor(simple_reply("QT", "00"));
  r.step();
  ASSERT_TRUE(r.in(DriverState::LaserOn));
  const uint32_t sent_at = r.tick - 1;
  while (r.in(DriverState::LaserOn) && r.tick < 1000) {
    if (r.tick % 50 == 0) r.sensor(scan_reply(kMd, r.tick, pattern(682)));
    r.step();
  }
  EXPECT_EQ(r.tick - 1, sent_at + 200);
  EXPECT_TRUE(r.in(DriverState::Resetting));
  EXPECT_EQ(r.driver.faults().unanswered, 1u);
  EXPECT_EQ(r.driver.faults().stalls, 0u);
  EXPECT_GE(r.scans, 3u);  // the valid scans were passed on meanwhile
}

TEST(ScipDriver, PolledModeAsksOncePerPeriod) {
  DriverConfig c = fixed_rate();
  c.request.command = Command::GD;
  c.gd_period_ticks = 100;
  Rig r(c);
  bring_up(r);
  const std::string gd = "GD0044072501";
  EXPECT_EQ(r.last(), gd);
  const uint32_t first_request = r.tick - 1;
  r.sensor(scan_reply(gd, 10, pattern(682)));
  r.step();
  EXPECT_TRUE(r.in(DriverState::GdWait));
  EXPECT_EQ(r.step_while(DriverState::GdWait), first_request + 100);
  EXPECT_TRUE(r.in(DriverState::Request));
  EXPECT_EQ(r.sent, (std::vector<std::string>{"QT", "BM", gd, gd}));
  r.sensor(scan_reply(gd, 110, pattern(682)));
  r.step();
  EXPECT_TRUE(r.in(DriverState::GdWait));
  EXPECT_EQ(r.scans, 2u);
}

TEST(ScipDriver, FiniteScanRequestIsRenewed) {
  DriverConfig c = fixed_rate();
  c.request.scans = 2;
  Rig r(c);
  bring_up(r);
  const std::string md2 = "MD0044072501002";
  EXPECT_EQ(r.last(), md2);
  r.sensor(simple_reply(md2, "00"));
  r.step();
  ASSERT_TRUE(r.in(DriverState::Streaming));
  r.sensor(scan_reply("MD0044072501001", 1, pattern(682)));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Streaming));
  r.sensor(scan_reply("MD0044072501000", 2, pattern(682)));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Request));
  EXPECT_EQ(r.sent, (std::vector<std::string>{"QT", "BM", md2, md2}));
}

TEST(ScipDriver, ARefusedProbeFromAScip20SensorStillShowsItsProtocol) {
  Rig r;
  r.step();
  r.sensor(simple_reply("QT", "0E"));  // refused, but with a SCIP 2.0 status and sum
  r.step();
  EXPECT_TRUE(r.in(DriverState::LaserOn));
  EXPECT_EQ(r.driver.faults().status_errors, 1u);
}

TEST(ScipDriver, CountsCommandsTheSinkRefuses) {
  Rig r;
  r.refuse = true;
  r.step();
  EXPECT_EQ(r.driver.faults().write_refused, 1u);
  EXPECT_TRUE(r.sent.empty());
}

TEST(ScipDriver, WritesCommandLinesWholeIntoARing) {
  ugv::rt::Ring<uint8_t, 16> tx;
  ScipParser parser;
  ScipDriver driver(fixed_rate());
  driver.connect(parser, ring_sink(tx));
  driver.step(0);
  std::string out;
  for (uint8_t b = 0; tx.pop(b);) out.push_back(static_cast<char>(b));
  EXPECT_EQ(out, "\nQT\n");  // the probe ends any partial line the sensor holds
  // Two bytes the UART has not sent yet, then "BM\n": 11 bytes are left for
  // the 16-byte MD line, which is refused whole.
  for (int i = 0; i < 2; ++i) tx.push('x');
  feed(parser, simple_reply("QT", "00"));
  driver.step(1);
  feed(parser, simple_reply("BM", "00"));
  driver.step(2);
  EXPECT_EQ(driver.faults().write_refused, 1u);
  EXPECT_EQ(tx.size(), 2u + 3u);  // "xx" and "BM\n"; no part of the MD line
}

// --- Bit rate ----------------------------------------------------------------

namespace {

const std::string kSs = "SS750000";

// Probe answered in SCIP 2.0, up to the SS the default configuration sends.
void probe_to_ss(Rig& r) {
  r.step();
  ASSERT_EQ(r.last(), "QT");
  r.sensor(simple_reply("QT", "00"));
  r.step();
  ASSERT_TRUE(r.in(DriverState::Bitrate));
  ASSERT_EQ(r.last(), kSs);
}

// Start-up at 750000 up to streaming.
void stream_at_750000(Rig& r) {
  probe_to_ss(r);
  r.sensor(simple_reply(kSs, "00"));
  r.step();
  ASSERT_TRUE(r.in(DriverState::Settle));
  r.step_while(DriverState::Settle);
  r.sensor(simple_reply("BM", "00"));
  r.step();
  r.sensor(simple_reply(kMd, "00"));
  r.step();
  ASSERT_TRUE(r.in(DriverState::Streaming));
  ASSERT_EQ(r.driver.line_bitrate(), 750000u);
}

}  // namespace

TEST(ScipDriver, SwitchesTheLineTo750000AfterTheProbe) {
  Rig r{DriverConfig{}};  // the default: 750000
  EXPECT_EQ(r.driver.line_bitrate(), 115200u);
  probe_to_ss(r);
  EXPECT_EQ(r.rates, (std::vector<uint32_t>{115200}));  // opened at the power-on rate
  r.sensor(simple_reply(kSs, "00"));
  r.step();
  const uint32_t changed_at = r.tick - 1;
  EXPECT_TRUE(r.in(DriverState::Settle));
  EXPECT_EQ(r.rates, (std::vector<uint32_t>{115200, 750000}));
  EXPECT_EQ(r.driver.line_bitrate(), 750000u);
  EXPECT_EQ(r.last(), kSs);  // nothing is sent while the sensor settles
  EXPECT_EQ(r.step_while(DriverState::Settle), changed_at + 100);
  EXPECT_TRUE(r.in(DriverState::LaserOn));
  EXPECT_EQ(r.last(), "BM");
  r.sensor(simple_reply("BM", "00"));
  r.step();
  r.sensor(simple_reply(kMd, "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Streaming));
  EXPECT_EQ(r.sent, (std::vector<std::string>{"QT", kSs, "BM", kMd}));
  EXPECT_EQ(r.driver.faults().status_errors + r.driver.faults().bitrate_refused, 0u);
}

TEST(ScipDriver, ASensorAlreadyAtTheRateNeedsNoChange) {
  // A SCIP 1.1 sensor switched to SCIP 2.0, then "03": already at 750000 (the
  // line works, so the UART is there too).
  Rig r{DriverConfig{}};
  r.step();
  r.sensor("QT\nE\n\n");
  r.step();
  ASSERT_TRUE(r.in(DriverState::Switch));
  r.sensor("SCIP2.0\n0\n\n");
  r.step();
  ASSERT_TRUE(r.in(DriverState::Bitrate));
  EXPECT_EQ(r.last(), kSs);
  r.sensor(simple_reply(kSs, "03"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::LaserOn));
  EXPECT_EQ(r.last(), "BM");
  EXPECT_EQ(r.rates, (std::vector<uint32_t>{115200}));
  EXPECT_EQ(r.driver.faults().status_errors, 0u);
  EXPECT_EQ(r.parser.counters().status_errors, 1u);  // the SCIP 1.1 refusal of QT only
  EXPECT_EQ(r.sent, (std::vector<std::string>{"QT", "SCIP2.0", kSs, "BM"}));
}

TEST(ScipDriver, ARefusedRateLeavesTheLineWhereItIs) {
  Rig r{DriverConfig{}};
  probe_to_ss(r);
  r.sensor(simple_reply(kSs, "04"));  // not compatible with the sensor model
  r.step();
  EXPECT_TRUE(r.in(DriverState::LaserOn));
  EXPECT_EQ(r.last(), "BM");
  EXPECT_EQ(r.driver.line_bitrate(), 115200u);
  EXPECT_EQ(r.rates, (std::vector<uint32_t>{115200}));
  EXPECT_EQ(r.driver.faults().bitrate_refused, 1u);
  EXPECT_EQ(r.driver.faults().status_errors, 1u);
  r.sensor(simple_reply("BM", "00"));
  r.step();
  r.sensor(simple_reply(kMd, "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Streaming));
  EXPECT_EQ(r.driver.faults().resets, 0u);
}

TEST(ScipDriver, AnUnansweredRateChangeResets) {
  DriverConfig c;
  c.stall_ticks = 40;
  Rig r(c);
  probe_to_ss(r);
  const uint32_t sent_at = r.tick - 1;
  EXPECT_EQ(r.step_while(DriverState::Bitrate), sent_at + 40);
  EXPECT_TRUE(r.in(DriverState::Resetting));
  EXPECT_EQ(r.last(), "RS");
  EXPECT_EQ(r.driver.line_bitrate(), 115200u);  // "00" never came: the UART stays
  EXPECT_EQ(r.driver.faults().stalls, 1u);
}

TEST(ScipDriver, WithoutARateToSwitchToNoSsIsSent) {
  for (const uint32_t bitrate : {0u, 115200u, 38400u, 123456u}) {
    DriverConfig c;
    c.bitrate = bitrate;
    Rig r(c);
    r.step();
    r.sensor(simple_reply("QT", "00"));
    r.step();
    EXPECT_TRUE(r.in(DriverState::LaserOn)) << bitrate;
    EXPECT_EQ(r.sent, (std::vector<std::string>{"QT", "BM"})) << bitrate;
  }
}

TEST(ScipDriver, AnsweredResetReturnsTheLineToThePowerOnRate) {
  DriverConfig c;
  c.stall_ticks = 50;
  Rig r(c);
  stream_at_750000(r);
  r.step_while(DriverState::Streaming);  // silence: stall
  ASSERT_TRUE(r.in(DriverState::Resetting));
  EXPECT_EQ(r.last(), "RS");
  r.sensor(simple_reply("RS", "00"));  // sent at 750000; the sensor is at 115200 after it
  r.step();
  EXPECT_TRUE(r.in(DriverState::Probe));
  EXPECT_EQ(r.rates, (std::vector<uint32_t>{115200, 750000, 115200}));
  EXPECT_EQ(r.last(), "QT");
  r.sensor(simple_reply("QT", "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Bitrate));  // and up to 750000 again
  EXPECT_EQ(r.driver.faults().bitrate_hunts, 0u);
}

TEST(ScipDriver, AfterARestartHuntsForTheRateTheSensorWasLeftAt) {
  // The node restarted; the sensor is still at 750000 and answers only when the
  // UART is there too.
  DriverConfig c;
  c.stall_ticks = 50;
  Rig r(c);
  const auto answer_at_750000 = [&r](const std::string& reply) {
    if (r.driver.line_bitrate() == 750000) r.sensor(reply);
  };
  r.step();
  EXPECT_EQ(r.step_while(DriverState::Probe), 50u);  // QT at 115200: nothing
  EXPECT_EQ(r.last(), "SCIP2.0");
  EXPECT_EQ(r.step_while(DriverState::Switch), 100u);
  EXPECT_EQ(r.last(), "RS");
  EXPECT_EQ(r.step_while(DriverState::Resetting), 150u);
  EXPECT_TRUE(r.in(DriverState::Probe));
  EXPECT_EQ(r.rates, (std::vector<uint32_t>{115200, 750000}));  // the configured rate next
  EXPECT_EQ(r.last(), "QT");
  EXPECT_EQ(r.fresh_lines, 2u);  // both probes began with an LF
  answer_at_750000(simple_reply("QT", "00"));
  r.step();
  ASSERT_TRUE(r.in(DriverState::Bitrate));
  answer_at_750000(simple_reply(kSs, "03"));  // already there
  r.step();
  EXPECT_TRUE(r.in(DriverState::LaserOn));
  answer_at_750000(simple_reply("BM", "00"));
  r.step();
  answer_at_750000(simple_reply(kMd, "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Streaming));
  EXPECT_EQ(r.driver.line_bitrate(), 750000u);
  EXPECT_EQ(r.driver.faults().bitrate_hunts, 1u);
  EXPECT_EQ(r.driver.faults().reset_unanswered, 1u);
  EXPECT_EQ(r.sent, (std::vector<std::string>{"QT", "SCIP2.0", "RS", "QT", kSs, "BM", kMd}));
}

TEST(ScipDriver, TheHuntGoesThroughEveryRateAndRoundAgain) {
  DriverConfig c;
  c.stall_ticks = 10;
  Rig r(c);
  for (int k = 0; k < 8 * 3 * 10 + 5; ++k) r.step();  // a dead line: three timeouts per rate
  const std::vector<uint32_t> order = {115200, 750000, 19200, 57600, 250000, 500000, 115200, 750000};
  ASSERT_GE(r.rates.size(), order.size());
  EXPECT_EQ(std::vector<uint32_t>(r.rates.begin(), r.rates.begin() + 8), order);
}

TEST(ScipDriver, APowerCycledSensorIsLookedForAtThePowerOnRateFirst) {
  // Streaming at 750000 when the sensor loses power: it comes back at 115200.
  DriverConfig c;
  c.stall_ticks = 50;
  Rig r(c);
  stream_at_750000(r);
  r.step_while(DriverState::Streaming);
  r.step_while(DriverState::Resetting);  // RS at 750000: unanswered
  EXPECT_TRUE(r.in(DriverState::Probe));
  EXPECT_EQ(r.rates.back(), 115200u);
  EXPECT_EQ(r.driver.faults().bitrate_hunts, 1u);
  r.sensor("QT\nE\n\n");  // a SCIP 1.1 sensor at its power-on rate
  r.step();
  EXPECT_TRUE(r.in(DriverState::Switch));
}

TEST(ScipDriver, ARateChangeDropsTheParsersUnfinishedLine) {
  // Noise at the wrong rate left half a line in the parser; the probe's answer
  // at the right rate is read whole.
  DriverConfig c;
  c.stall_ticks = 50;
  Rig r(c);
  r.step();
  r.step_while(DriverState::Probe);
  r.step_while(DriverState::Switch);
  r.sensor("\x13\x77\x01garbled");
  r.step_while(DriverState::Resetting);
  ASSERT_EQ(r.driver.line_bitrate(), 750000u);
  r.sensor(simple_reply("QT", "00"));
  r.step();
  EXPECT_TRUE(r.in(DriverState::Bitrate));
  EXPECT_EQ(r.parser.counters().errors(), 0u);
}
