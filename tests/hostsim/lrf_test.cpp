// The simulated URG-04LX: SCIP 2.0 replies decoded independently, ray casting
// against known geometry (docs/design.md §4 bearings), each step at its own time,
// noise, range limits, pacing and skipped scans, faults.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "hostsim/sensors/lrf.hpp"
#include "tests/hostsim/hostsim_test_support.hpp"

namespace s = ugv::hostsim::sensors;
namespace w = ugv::hostsim::world;
using ugv::hostsim::test::Capture;
using ugv::hostsim::test::parse_scip;
using ugv::hostsim::test::ScipReply;
using ugv::hostsim::test::ScriptedWorld;
using ugv::hostsim::test::scip_decode_values;

namespace {

constexpr int64_t kMs = 1'000'000;

struct Bench {
  ScriptedWorld world;
  s::LrfParams params;
  std::unique_ptr<s::Urg04lx> lrf;
  Capture cap;
  int64_t t_ns = 0;

  Bench() {
    params.boots_in_scip2 = true;
    params.range_sigma_m = 0.0;
  }
  s::Urg04lx& make() {
    lrf = std::make_unique<s::Urg04lx>(params, world, w::Rng::stream(1, "lrf"), w::Rng::stream(1, "lrf.fault"));
    return *lrf;
  }
  void command(const std::string& c) { lrf->receive(c, t_ns); }
  void run_ms(int64_t ms) {
    ugv::hostsim::test::run_device(*lrf, t_ns + kMs, t_ns + ms * kMs, cap);
    t_ns += ms * kMs;
  }
  std::vector<ScipReply> replies() const { return parse_scip(cap.bytes); }
};

// The data replies (status 99) of a stream.
std::vector<ScipReply> data_replies(const std::vector<ScipReply>& all) {
  std::vector<ScipReply> d;
  for (const auto& r : all) {
    if (r.status == "99") d.push_back(r);
  }
  return d;
}

uint32_t timestamp_ms(const ScipReply& r) { return scip_decode_values({r.lines[0]}, 0, 4).at(0); }

}  // namespace

TEST(HostsimLrf, CylinderDeadAheadAtTwoMetresIsAtStep384) {
  Bench b;
  b.world.obstacles.cylinders = {{{2.0, 0.0}, 0.127}};
  b.make();
  b.command("MD0044072500001\n");
  b.run_ms(300);
  const auto r = b.replies();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].echo, "MD0044072500001");
  EXPECT_EQ(r[0].status, "00");
  EXPECT_TRUE(r[0].status_sum_ok);
  EXPECT_TRUE(r[0].lines.empty());
  EXPECT_EQ(r[1].echo, "MD0044072500000");  // remaining scans in place of the number
  EXPECT_EQ(r[1].status, "99");
  EXPECT_TRUE(r[1].status_sum_ok);
  EXPECT_TRUE(r[1].lines_sum_ok);
  // Timestamp line, then 682 · 3 = 2046 characters: 31 lines of 64 and one of 62.
  ASSERT_EQ(r[1].lines.size(), 1u + 32u);
  EXPECT_EQ(r[1].lines[0].size(), 5u);
  for (size_t i = 1; i < 32; ++i) EXPECT_EQ(r[1].lines[i].size(), 65u);
  EXPECT_EQ(r[1].lines[32].size(), 63u);
  const auto v = scip_decode_values(r[1].lines, 1, 3);
  ASSERT_EQ(v.size(), 682u);
  EXPECT_EQ(v[384 - 44], 2000u - 127u);
  // Off the cylinder: nothing within 4 m.
  EXPECT_EQ(v[300 - 44], s::Urg04lx::kCodeNoReturn);
  EXPECT_EQ(v[468 - 44], s::Urg04lx::kCodeNoReturn);
  // The cylinder subtends ±asin(0.127/2) = ±3.64°: about ±10 steps.
  EXPECT_GE(v[394 - 44], 20u);
  EXPECT_GE(v[374 - 44], 20u);
  EXPECT_LT(v[396 - 44], 20u);
  EXPECT_LT(v[372 - 44], 20u);
}

TEST(HostsimLrf, CylinderOnTheRightAppearsBelowStep384) {
  EXPECT_NEAR(s::Urg04lx::step_bearing_rad(128), std::numbers::pi / 2, 1e-12);  // α > 0: right
  EXPECT_NEAR(s::Urg04lx::step_bearing_rad(640), -std::numbers::pi / 2, 1e-12);
  Bench b;
  b.world.obstacles.cylinders = {{{0.0, 2.0}, 0.127}};  // due east of a vehicle facing north: its right
  b.make();
  b.command("MD0044072500001\n");
  b.run_ms(300);
  const auto d = data_replies(b.replies());
  ASSERT_EQ(d.size(), 1u);
  const auto v = scip_decode_values(d[0].lines, 1, 3);
  EXPECT_EQ(v[128 - 44], 1873u);
  EXPECT_EQ(v[640 - 44], s::Urg04lx::kCodeNoReturn);
  for (int step = 44; step <= 725; ++step) {
    if (v[static_cast<size_t>(step - 44)] >= 20) {
      EXPECT_LT(step, 384) << step;
    }
  }
}

TEST(HostsimLrf, EachStepIsMeasuredAtItsOwnTimeWhileMoving) {
  Bench b;
  b.params.baud = 750000;  // every revolution goes out
  b.world.speed_mps = 0.5;  // north
  b.world.obstacles.walls = {{{3.0, -10.0}, {3.0, 10.0}}};
  b.make();
  b.command("MD0044072500002\n");
  b.run_ms(400);
  const auto d = data_replies(b.replies());
  ASSERT_EQ(d.size(), 2u);
  for (const auto& r : d) {
    const double t0 = timestamp_ms(r) * 1e-3;  // the revolution's start
    const auto v = scip_decode_values(r.lines, 1, 3);
    for (int step : {300, 340, 384, 430, 468}) {
      const double ts = t0 + step * 0.1 / 1024.0;
      const double alpha = s::Urg04lx::step_bearing_rad(step);
      const double expect_mm = (3.0 - 0.5 * ts) / std::cos(alpha) * 1000.0;
      EXPECT_NEAR(static_cast<double>(v[static_cast<size_t>(step - 44)]), expect_mm, 0.5 + 1e-6) << step;
    }
  }
  // The two scans are a revolution apart: the wall is 50 mm nearer in the second.
  EXPECT_EQ(timestamp_ms(d[1]) - timestamp_ms(d[0]), 100u);
}

TEST(HostsimLrf, RangeNoiseHasTheConfiguredSigma) {
  Bench b;
  b.params.range_sigma_m = 0.010;
  b.params.baud = 750000;
  b.world.obstacles.cylinders = {{{2.0, 0.0}, 0.127}};
  b.make();
  b.command("MD0384038400000\n");
  b.run_ms(30000);
  const auto d = data_replies(b.replies());
  ASSERT_GT(d.size(), 290u);
  double sum = 0, sum2 = 0;
  for (const auto& r : d) {
    const double x = scip_decode_values(r.lines, 1, 3).at(0) - 1873.0;
    sum += x;
    sum2 += x * x;
  }
  const double n = static_cast<double>(d.size());
  EXPECT_NEAR(sum / n, 0.0, 2.0);
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 10.0, 1.5);
}

TEST(HostsimLrf, ReturnsBeyondTheReliableRangeDropOut) {
  for (const double near_face_m : {3.9, 4.2}) {
    Bench b;
    b.params.baud = 750000;
    b.world.obstacles.cylinders = {{{near_face_m + 0.127, 0.0}, 0.127}};
    b.make();
    b.command("MD0384038400000\n");
    b.run_ms(20000);
    const auto d = data_replies(b.replies());
    int dropped = 0;
    for (const auto& r : d) {
      const uint32_t v = scip_decode_values(r.lines, 1, 3).at(0);
      if (v < 20) {
        EXPECT_EQ(v, s::Urg04lx::kCodeNoReturn);
        ++dropped;
      } else {
        EXPECT_EQ(v, static_cast<uint32_t>(std::lround(near_face_m * 1000)));
      }
    }
    const double fraction = dropped / static_cast<double>(d.size());
    if (near_face_m < 4.0) {
      EXPECT_NEAR(fraction, 0.5, 0.1);  // (3.9 − 3.8) / (4.0 − 3.8)
    } else {
      EXPECT_EQ(fraction, 1.0);
    }
  }
}

TEST(HostsimLrf, GdReturnsTheLatestScanWithUnmeasurableStepsOutsideTheField) {
  Bench b;
  b.world.obstacles.cylinders = {{{2.0, 0.0}, 0.127}};
  b.make();
  b.command("GD0000076800\n");
  b.run_ms(5);
  b.command("BM\n");
  b.run_ms(250);
  b.command("GD0000076801;g\n");
  b.run_ms(300);  // 769 steps: ~2.4 kB, 210 ms at 115200
  const auto r = b.replies();
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].status, "10");  // laser off
  EXPECT_TRUE(r[0].status_sum_ok);
  EXPECT_EQ(r[1].echo, "BM");
  EXPECT_EQ(r[1].status, "00");
  EXPECT_EQ(r[2].echo, "GD0000076801;g");
  EXPECT_EQ(r[2].status, "00");
  EXPECT_TRUE(r[2].lines_sum_ok);
  const auto v = scip_decode_values(r[2].lines, 1, 3);
  ASSERT_EQ(v.size(), 769u);
  for (int step = 0; step < 44; ++step) EXPECT_EQ(v[static_cast<size_t>(step)], s::Urg04lx::kCodeNotMeasurable);
  for (int step = 726; step <= 768; ++step) EXPECT_EQ(v[static_cast<size_t>(step)], s::Urg04lx::kCodeNotMeasurable);
  EXPECT_EQ(v[384], 1873u);
  EXPECT_EQ(timestamp_ms(r[2]) % 100, 0u);
}

TEST(HostsimLrf, ClusterReportsTheSmallestRangeOfEachGroup) {
  Bench b;
  b.world.obstacles.cylinders = {{{2.0, 0.0}, 0.127}};
  b.make();
  b.command("MD0375039300001\n");
  b.run_ms(150);
  b.command("MD0375039303001\n");
  b.run_ms(150);
  const auto d = data_replies(b.replies());
  ASSERT_EQ(d.size(), 2u);
  const auto single = scip_decode_values(d[0].lines, 1, 3);
  const auto grouped = scip_decode_values(d[1].lines, 1, 3);
  ASSERT_EQ(single.size(), 19u);
  ASSERT_EQ(grouped.size(), 7u);  // ceil(19 / 3)
  for (size_t g = 0; g < grouped.size(); ++g) {
    uint32_t best = 0;
    bool have = false;
    for (size_t i = 3 * g; i < std::min<size_t>(3 * g + 3, single.size()); ++i) {
      if (single[i] >= 20 && (!have || single[i] < best)) {
        best = single[i];
        have = true;
      }
    }
    EXPECT_EQ(grouped[g], have ? best : single[3 * g]) << g;
  }
}

TEST(HostsimLrf, NumberOfScansCountsDownAndThenTheLaserGoesOff) {
  Bench b;
  b.make();
  b.command("MD0300031000003\n");
  b.run_ms(1000);
  const auto r = b.replies();
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0].echo, "MD0300031000003");
  EXPECT_EQ(r[1].echo, "MD0300031000002");
  EXPECT_EQ(r[2].echo, "MD0300031000001");
  EXPECT_EQ(r[3].echo, "MD0300031000000");
  EXPECT_FALSE(b.lrf->laser_on());
  EXPECT_EQ(timestamp_ms(r[2]) - timestamp_ms(r[1]), 100u);
}

TEST(HostsimLrf, ScanIntervalSkipsRevolutionsAndStringCharactersAreEchoed) {
  Bench b;
  b.make();
  b.command("MD0300031000203;hello\n");
  b.run_ms(1200);
  const auto d = data_replies(b.replies());
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].echo, "MD0300031000202;hello");
  EXPECT_EQ(timestamp_ms(d[1]) - timestamp_ms(d[0]), 300u);
  EXPECT_EQ(timestamp_ms(d[2]) - timestamp_ms(d[1]), 300u);
}

TEST(HostsimLrf, FullScansAt115200GoOutEveryOtherRevolution) {
  Bench b;
  b.make();
  b.command("MD0044072500000\n");
  b.run_ms(2000);
  const auto d = data_replies(b.replies());
  ASSERT_GE(d.size(), 9u);
  for (size_t i = 1; i < d.size(); ++i) EXPECT_EQ(timestamp_ms(d[i]) - timestamp_ms(d[i - 1]), 200u);
  EXPECT_GE(b.lrf->scans_skipped(), 9u);
  // One scan is 2137 bytes: 185.5 ms on the line.
  const size_t first = parse_scip(b.cap.bytes)[0].end_offset;
  const size_t last = parse_scip(b.cap.bytes)[1].end_offset - 1;
  EXPECT_EQ(last - first + 1, 2137u);
  const double on_line_ms = static_cast<double>(b.cap.times_ns[last] - b.cap.times_ns[first]) / kMs;
  EXPECT_NEAR(on_line_ms, 2136 * 10.0 / 115200 * 1000, 1.0);
}

TEST(HostsimLrf, NarrowScansOrAFasterLineKeepTenHertz) {
  for (const std::string cmd : {"MD0300046800000\n", "SS750000\nMD0044072500000\n"}) {
    Bench b;
    b.make();
    b.command(cmd);
    b.run_ms(2000);
    const auto d = data_replies(b.replies());
    ASSERT_GE(d.size(), 18u) << cmd;
    for (size_t i = 1; i < d.size(); ++i) EXPECT_EQ(timestamp_ms(d[i]) - timestamp_ms(d[i - 1]), 100u) << cmd;
    EXPECT_EQ(b.lrf->scans_skipped(), 0u);
  }
}

TEST(HostsimLrf, MsUsesTwoCharacterEncoding) {
  Bench b;
  b.world.obstacles.cylinders = {{{2.0, 0.0}, 0.127}};
  b.make();
  b.command("MS0380038800001\n");
  b.run_ms(200);
  const auto d = data_replies(b.replies());
  ASSERT_EQ(d.size(), 1u);
  const auto v = scip_decode_values(d[0].lines, 1, 2);
  ASSERT_EQ(v.size(), 9u);
  EXPECT_EQ(v[4], 1873u);
}

TEST(HostsimLrf, MalformedCommandsGetTheirStatusCodes) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"MD0044072500", "0C"},     {"MDx044072500001", "01"}, {"MD0044x72500001", "02"},
      {"MD004407250x001", "03"},  {"MD0044080000001", "04"}, {"MD0725004400001", "05"},
      {"MD0044072500x01", "06"},  {"MD00440725000x1", "07"}, {"XX", "0E"},
      {"SCIP2.0", "0E"},          {"BM;abcdefghijklmnopq", "0G"}, {"BM;bad#", "0H"},
      {"SS11a200", "01"},         {"SS123456", "02"},       {"SS115200", "03"},
      {"TM1", "01"},
  };
  for (const auto& [cmd, status] : cases) {
    Bench b;
    b.make();
    b.command(cmd + "\n");
    b.run_ms(20);
    const auto r = b.replies();
    ASSERT_EQ(r.size(), 1u) << cmd;
    EXPECT_EQ(r[0].echo, cmd);
    EXPECT_EQ(r[0].status, status) << cmd;
    EXPECT_TRUE(r[0].status_sum_ok) << cmd;
  }
}

TEST(HostsimLrf, BmQtRsAndTimeStampMode) {
  Bench b;
  b.make();
  b.command("BM\nBM\nQT\nTM0\nTM1\nTM2\nRS\n");
  b.run_ms(20);
  const auto r = b.replies();
  ASSERT_EQ(r.size(), 7u);
  EXPECT_EQ(r[0].status, "00");
  EXPECT_EQ(r[1].status, "02");  // already on
  EXPECT_EQ(r[2].status, "00");
  EXPECT_EQ(r[3].status, "00");
  EXPECT_EQ(r[4].echo, "TM1");
  EXPECT_EQ(r[4].status, "00");
  ASSERT_EQ(r[4].lines.size(), 1u);
  EXPECT_TRUE(r[4].lines_sum_ok);
  EXPECT_EQ(r[5].status, "00");
  EXPECT_EQ(r[6].echo, "RS");
  EXPECT_FALSE(b.lrf->laser_on());
}

TEST(HostsimLrf, QtStopsAStream) {
  Bench b;
  b.make();
  b.command("MD0300031000000\n");
  b.run_ms(350);
  b.command("QT\n");
  b.run_ms(500);
  const auto r = b.replies();
  ASSERT_GE(r.size(), 4u);
  EXPECT_EQ(r.back().echo, "QT");
  EXPECT_LE(data_replies(r).size(), 4u);
  EXPECT_FALSE(b.lrf->laser_on());
}

TEST(HostsimLrf, VersionAndParameterRepliesCarryLineSums) {
  Bench b;
  b.make();
  b.command("VV\nPP\nII\n");
  b.run_ms(50);
  const auto r = b.replies();
  ASSERT_EQ(r.size(), 3u);
  for (const auto& x : r) {
    EXPECT_EQ(x.status, "00");
    EXPECT_TRUE(x.lines_sum_ok) << x.echo;
  }
  ASSERT_EQ(r[1].lines.size(), 8u);
  EXPECT_EQ(r[1].lines[1], "DMIN:20;4");
  EXPECT_EQ(r[1].lines[4], "AMIN:44;7");
  EXPECT_EQ(r[1].lines[6], "AFRT:384;6");
  EXPECT_EQ(r[0].lines[3], "PROT:SCIP 2.0;N");
}

TEST(HostsimLrf, BootsInScip11UntilSwitched) {
  Bench b;
  b.params.boots_in_scip2 = false;
  b.make();
  b.command("VV\n");
  b.run_ms(20);
  EXPECT_TRUE(b.cap.bytes.empty());
  b.command("SCIP2.0\r\n");  // CR LF is one terminator
  b.run_ms(20);
  EXPECT_EQ(b.cap.bytes, "SCIP2.0\n0\n\n");
  b.command("VV\n");
  b.run_ms(20);
  const auto r = b.replies();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].echo, "VV");
  EXPECT_EQ(r[1].lines.size(), 5u);
}

TEST(HostsimLrf, RepliesStartAfterTheCommandAndArePacedAtTheBaudRate) {
  Bench b;
  b.params.baud = 19200;
  b.make();
  b.command("BM\n");  // at t = 0
  b.run_ms(20);
  ASSERT_EQ(b.cap.bytes, "BM\n00P\n\n");
  // 1 ms latency, then 10 / 19200 s per byte: byte k arrives in the millisecond after 1 + 0.521 k ms.
  for (size_t k = 0; k < b.cap.bytes.size(); ++k) {
    const double end_ms = 1.0 + (k + 1) * 10.0 / 19200 * 1000;
    EXPECT_EQ(b.cap.times_ns[k], static_cast<int64_t>(std::ceil(end_ms)) * kMs) << k;
  }
}

TEST(HostsimLrf, StallStopsTheStreamMidScan) {
  Bench b;
  b.params.fault.mode = s::LrfFault::Mode::Stall;
  b.params.fault.at_s = 0.35;
  b.make();
  b.command("MD0044072500000\n");
  b.run_ms(1000);
  ASSERT_FALSE(b.cap.times_ns.empty());
  EXPECT_LE(b.cap.times_ns.back(), 351 * kMs);
  const size_t before = b.cap.bytes.size();
  b.command("VV\n");
  b.run_ms(100);
  EXPECT_EQ(b.cap.bytes.size(), before);
}

TEST(HostsimLrf, GarbleCorruptsBytesSoSumsFail) {
  Bench b;
  b.params.fault.mode = s::LrfFault::Mode::Garble;
  b.params.fault.garble_probability = 0.001;
  b.params.baud = 750000;
  b.make();
  b.command("MD0044072500000\n");
  b.run_ms(3000);
  EXPECT_GT(b.lrf->bytes_garbled(), 20u);
  // Garbled sums or data show up as failed line sums (or as broken framing).
  int bad = 0;
  for (const auto& r : parse_scip(b.cap.bytes)) bad += (!r.lines_sum_ok || !r.status_sum_ok) ? 1 : 0;
  EXPECT_GT(bad, 5);
}

TEST(HostsimLrf, SameSeedSameBytes) {
  const auto run = [](uint64_t seed) {
    ScriptedWorld world;
    world.speed_mps = 0.3;
    world.obstacles.cylinders = {{{2.0, 0.3}, 0.127}};
    s::LrfParams p;
    p.boots_in_scip2 = true;
    s::Urg04lx lrf(p, world, w::Rng::stream(seed, "lrf"), w::Rng::stream(seed, "lrf.fault"));
    lrf.receive("MD0044072500000\n", 0);
    Capture c;
    ugv::hostsim::test::run_device(lrf, kMs, 1000 * kMs, c);
    return c.bytes;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

namespace {

// The simulation's world seen only through WorldView, so that the laser takes
// its general path: every step's pose by state_at, every ray cast.
class ViewOf final : public w::WorldView {
 public:
  explicit ViewOf(const w::World& world) : world_(world) {}
  w::VehicleState state_at(int64_t t_ns) const override { return world_.state_at(t_ns); }
  std::optional<double> cast_m(const w::Vector2d& origin, const w::Vector2d& dir, double max_range_m) const override {
    return world_.cast_m(origin, dir, max_range_m);
  }

 private:
  const w::World& world_;
};

}  // namespace

// With the simulation's world the laser samples the tick's motion and leaves
// uncast the rays that cannot meet a cylinder; it reads and sends exactly what
// the general path does, noise and drop-outs included, while the vehicle turns
// and drives among cylinders near and beyond its range.
TEST(HostsimLrf, TheSimulationsWorldGivesTheSameScansAsTheGeneralPath) {
  w::Obstacles o;
  o.cylinders = {{{2.0, 0.5}, 0.127}, {{-1.0, 3.9}, 0.3}, {{4.3, -2.0}, 0.2}, {{0.3, -0.9}, 0.1}};
  w::World world(w::TankParams{}, {0.0, 0.0, 0.2}, o);
  const ViewOf view(world);
  s::LrfParams p;
  p.boots_in_scip2 = true;
  p.baud = 750000;
  p.mount_forward_m = 0.12;
  s::Urg04lx fast(p, world, w::Rng::stream(3, "lrf"), w::Rng::stream(3, "lrf.fault"));
  s::Urg04lx general(p, view, w::Rng::stream(3, "lrf"), w::Rng::stream(3, "lrf.fault"));
  fast.receive("MD0000076801000\n", 0);
  general.receive("MD0000076801000\n", 0);
  std::vector<uint8_t> fast_bytes, general_bytes;
  int revolutions = 0;
  size_t ranges = 0;
  const w::PwmDuties phases[4] = {{1, 0, 0.4, 0}, {0.8, 0, 0.8, 0}, {0, 0, 1, 0}, {0, 0.7, 0, 0.9}};
  for (int64_t ms = 0; ms < 12'000; ++ms) {
    ugv::hostsim::test::drive_in_phases(world, ms, phases);
    world.step();
    fast.poll(world.time_ns(), fast_bytes);
    general.poll(world.time_ns(), general_bytes);
    ASSERT_EQ(fast.last_revolution_index(), general.last_revolution_index()) << "at " << ms << " ms";
    if (fast.last_revolution_index() && *fast.last_revolution_index() >= revolutions) {
      ASSERT_EQ(fast.last_revolution(), general.last_revolution()) << "revolution " << revolutions;
      for (const uint32_t v : fast.last_revolution()) ranges += v >= 20 ? 1 : 0;
      ++revolutions;
    }
  }
  EXPECT_EQ(fast_bytes, general_bytes);
  EXPECT_GT(revolutions, 100);
  EXPECT_GT(ranges, 2000u);
  EXPECT_GT(fast.scans_sent(), 100u);
}
