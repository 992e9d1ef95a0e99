// hostsim's sensor streams read by the vehicle's own parsers: the tank drives a
// gentle curve among known obstacles for eight seconds while the GPS (GGA +
// RMC), the compass (HDT, and HDG on a second unit) and the URG-04LX (MD at
// 750000 baud) stream; their bytes go, as they arrive millisecond by
// millisecond, into machines/nmea and machines/scip. Every sentence and every
// scan must come through (none rejected, none lost), and what they say must be
// the simulated truth within the sensor's configured noise. GPS positions are
// taken into NF by machines/geo, the vehicle's own geodesy, with the mapping's
// origin: the simulated GPS and the vehicle then mean the same NF.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "hostsim/sensors/compass.hpp"
#include "hostsim/sensors/geo_mapping.hpp"
#include "hostsim/sensors/gps.hpp"
#include "hostsim/sensors/lrf.hpp"
#include "hostsim/world/world.hpp"
#include "machines/geo/local_frame.hpp"
#include "machines/nmea/nmea_parser.hpp"
#include "machines/scip/scip_parser.hpp"

namespace s = ugv::hostsim::sensors;
namespace w = ugv::hostsim::world;
namespace msg = ugv::msg;
namespace nmea = ugv::nmea;
namespace scip = ugv::scip;
namespace geo = ugv::geo;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kOriginLat = 32.7299, kOriginLon = -97.1139;  // Arlington, the thesis's site
// Everything sent by 8.05 s has been delivered by then (the last GPS epoch,
// 8.0 s, is on the line from 8.02 to ~8.035 s; the next compass sentence and
// the next scan are not yet sent).
constexpr int64_t kRunNs = 8'050 * w::kNsPerMs;

double wrap_deg(double d) {
  d = std::fmod(d, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d < -180.0) d += 360.0;
  return d;
}

// Running error statistics of one quantity against its σ.
struct Errors {
  double sigma;
  size_t n = 0, beyond_4 = 0;
  double sum2 = 0.0, worst = 0.0;
  void add(double e) {
    ++n;
    sum2 += e * e;
    worst = std::max(worst, std::abs(e));
    if (std::abs(e) > 4.0 * sigma) ++beyond_4;
  }
  double rms() const { return n == 0 ? 0.0 : std::sqrt(sum2 / static_cast<double>(n)); }
};

struct NmeaLog {
  std::vector<nmea::Sentence> sentences;
  static void on(void* self, const nmea::Event& e) {
    if (e.outcome == nmea::Outcome::Accepted) static_cast<NmeaLog*>(self)->sentences.push_back(*e.sentence);
  }
};

double gps_sigma_m(const s::GpsParams& p, uint8_t quality) {
  switch (quality) {
    case 1: return p.single.sigma_m;
    case 2: return p.differential.sigma_m;
    case 5: return p.rtk_float.sigma_m;
    default: return std::max(p.fixed_static.sigma_m, p.fixed_moving.sigma_m);
  }
}

struct Drive {
  w::World world;
  s::LocalFrameMapping geo_map{kOriginLat, kOriginLon};
  s::GpsParams gps_params;
  s::CompassParams hdt_params, hdg_params;
  s::LrfParams lrf_params;
  s::Gps gps;
  s::Compass hdt;
  s::Compass hdg;
  s::Urg04lx lrf;

  nmea::NmeaParser gps_parser, hdt_parser, hdg_parser;
  NmeaLog gps_log, hdt_log, hdg_log;
  scip::ScipParser scip_parser;

  // The truth at the instants the sensors sampled.
  struct GpsEpoch {
    int64_t t_ns;
    Eigen::Vector2d antenna_m, error_m;
    double speed_mps;
  };
  std::vector<GpsEpoch> gps_truth;
  std::vector<double> hdt_truth_deg, hdg_truth_deg;  // heading + motor-current bias

  Errors lrf_errors{0.010};
  size_t lrf_scans = 0, lrf_expected_returns = 0, lrf_missing = 0;

  static w::Obstacles obstacles() {
    w::Obstacles o;
    o.cylinders = {{{2.5, 0.6}, 0.127}, {{1.5, -1.2}, 0.2}};
    o.walls = {{{-3.0, 3.0}, {6.0, 3.0}}, {{-3.0, -2.5}, {6.0, -2.5}}, {{6.0, -2.5}, {6.0, 3.0}}};
    return o;
  }
  static s::GpsParams gps_p() {
    s::GpsParams p;
    p.minute_decimals = 7;  // 0.19 mm: the decoded error is the model's, not the print's
    return p;
  }
  static s::CompassParams hdt_p() { return s::CompassParams{}; }
  static s::CompassParams hdg_p() {
    s::CompassParams p;
    p.sentence = s::CompassParams::Sentence::Hdg;
    p.deviation_deg = -1.5;
    return p;
  }
  static s::LrfParams lrf_p() {
    s::LrfParams p;
    p.baud = 750000;
    p.boots_in_scip2 = true;
    p.mount_forward_m = 0.2;
    return p;
  }

  Drive()
      : world(w::TankParams{}, msg::Pose{0.0, 0.0, 10.0 * kDeg}, obstacles()),
        gps_params(gps_p()),
        hdt_params(hdt_p()),
        hdg_params(hdg_p()),
        lrf_params(lrf_p()),
        gps(gps_params, world, geo_map, w::Rng::stream(5, "gps")),
        hdt(hdt_params, world, w::Rng::stream(5, "compass")),
        hdg(hdg_params, world, w::Rng::stream(5, "compass.hdg")),
        lrf(lrf_params, world, w::Rng::stream(5, "lrf"), w::Rng::stream(5, "lrf.fault")),
        scip_parser("streams.scip") {
    gps_parser.connect(&NmeaLog::on, &gps_log);
    hdt_parser.connect(&NmeaLog::on, &hdt_log);
    hdg_parser.connect(&NmeaLog::on, &hdg_log);
    scip::Listener l;
    l.context = this;
    l.scan = &Drive::on_scan;
    scip_parser.connect(l);
    // A gentle right curve (about 7°/s: the RTK fix holds).
    world.set_duties({0.7, 0.0, 0.8, 0.0});
    lrf.receive("MD0044072501000\n", 0);
  }

  // Every range of the scan against a ray cast from the pose at its step's instant.
  static void on_scan(void* self, const scip::Scan& scan) {
    auto* r = static_cast<Drive*>(self);
    ++r->lrf_scans;
    const int64_t rev_start_ns = static_cast<int64_t>(scan.timestamp_ms) * w::kNsPerMs;  // phase 0, timer at 0
    for (uint16_t i = 0; i < scan.count; ++i) {
      const int step = scan.step(i);
      // The sensor's own step instant: start + step · 100 ms / 1024, to the ns.
      const int64_t t = rev_start_ns + (static_cast<int64_t>(step) * 100'000'000 * 4 / 1024 + 2) / 4;
      const w::VehicleState v = r->world.state_at(t);
      const double bearing = v.pose.heading_rad + s::Urg04lx::step_bearing_rad(step);
      const Eigen::Vector2d dir(std::cos(bearing), std::sin(bearing));
      const Eigen::Vector2d origin = v.pose.position_m() + r->lrf_params.mount_forward_m *
                                                             Eigen::Vector2d(std::cos(v.pose.heading_rad),
                                                                             std::sin(v.pose.heading_rad));
      const std::optional<double> hit = r->world.cast_m(origin, dir, r->lrf_params.max_range_m);
      // Short of the range where returns start to drop out, every step must
      // return, within the noise.
      if (!hit || *hit > r->lrf_params.reliable_range_m - 0.1 || *hit < 0.05) continue;
      ++r->lrf_expected_returns;
      if (!scan.valid(i)) {
        ++r->lrf_missing;
        continue;
      }
      r->lrf_errors.add(scan.range_mm[i] * 1e-3 - *hit);
    }
  }

  static void feed(nmea::NmeaParser& p, const std::vector<uint8_t>& bytes) {
    for (const uint8_t b : bytes) p.feed(b);
  }

  void run() {
    std::vector<uint8_t> bytes;
    while (world.time_ns() < kRunNs) {
      world.step();
      const int64_t t = world.time_ns();
      const uint64_t epochs = gps.epochs_sent();
      bytes.clear();
      gps.poll(t, bytes);
      if (gps.epochs_sent() != epochs) {
        // One epoch per millisecond at most (10 Hz): it is the one just sampled.
        const int64_t te = std::llround(static_cast<double>(epochs) * 1e9 / gps_params.rate_hz);
        const w::VehicleState v = world.state_at(te);
        gps_truth.push_back({te, w::to_world(v.pose, {gps_params.antenna_forward_m, 0.0}), gps.last_error_m(),
                             v.speed_mps});
      }
      feed(gps_parser, bytes);
      sample_compass(hdt, hdt_params, hdt_truth_deg, t, hdt_parser);
      sample_compass(hdg, hdg_params, hdg_truth_deg, t, hdg_parser);
      bytes.clear();
      lrf.poll(t, bytes);
      scip_parser.feed(bytes.data(), bytes.size());
    }
  }

  void sample_compass(s::Compass& c, const s::CompassParams& p, std::vector<double>& truth, int64_t t,
                      nmea::NmeaParser& parser) {
    std::vector<uint8_t> bytes;
    const uint64_t before = c.sentences_sent();
    c.poll(t, bytes);
    for (uint64_t k = before; k < c.sentences_sent(); ++k) {
      const int64_t ts = std::llround(static_cast<double>(k) * 1e9 / p.rate_hz);
      const w::VehicleState v = world.state_at(ts);
      truth.push_back(v.pose.heading_rad / kDeg + p.current_bias_deg_per_a * v.motor_current_a);
    }
    feed(parser, bytes);
  }
};

}  // namespace

TEST(StreamsParse, HostsimStreamsReadByTheVehiclesParsers) {
  const auto run = std::make_unique<Drive>();
  Drive& r = *run;
  r.run();

  // The vehicle moved: a curve of about two metres and a half.
  const w::VehicleState end = r.world.state_at(r.world.time_ns());
  EXPECT_GT(end.pose.position_m().norm(), 1.5);
  EXPECT_FALSE(r.world.collided());
  EXPECT_GT(std::abs(end.pose.heading_rad - 10.0 * kDeg), 20.0 * kDeg);

  // --- GPS: GGA + RMC, every epoch, positions back in NF -----------------------
  EXPECT_EQ(r.gps_parser.rejected(), 0u);
  EXPECT_EQ(r.gps_parser.skipped(), 0u);
  const uint64_t epochs = r.gps.epochs_sent();
  EXPECT_EQ(epochs, 81u);  // 0 … 8.0 s at 10 Hz
  EXPECT_EQ(r.gps_parser.accepted(nmea::SentenceType::Gga), epochs);
  EXPECT_EQ(r.gps_parser.accepted(nmea::SentenceType::Rmc), epochs);
  ASSERT_EQ(r.gps_truth.size(), epochs);
  geo::LocalFrame vehicle_frame;
  ASSERT_EQ(vehicle_frame.set_origin(kOriginLat, kOriginLon), geo::GeoStatus::Ok);
  size_t gga = 0, rmc = 0;
  double worst_vs_model_m = 0.0;
  Errors speed{r.gps_params.speed_sigma_mps};
  for (const nmea::Sentence& st : r.gps_log.sentences) {
    if (st.type == nmea::SentenceType::Gga) {
      ASSERT_LT(gga, r.gps_truth.size());
      const auto& truth = r.gps_truth[gga++];
      ASSERT_TRUE(st.gga.has_position);
      Eigen::Vector2d nf;
      ASSERT_EQ(vehicle_frame.to_nf(st.gga.lat_deg, st.gga.lon_deg, nf), geo::GeoStatus::Ok);
      // The position is the truth plus the receiver's error, to the printed
      // digits: the two mappings agree exactly on NF.
      worst_vs_model_m = std::max(worst_vs_model_m, (nf - (truth.antenna_m + truth.error_m)).norm());
      // And the error is within the noise of the fix quality the sentence states.
      const double sigma = gps_sigma_m(r.gps_params, st.gga.quality);
      EXPECT_LE(std::abs(nf.x() - truth.antenna_m.x()), 4.0 * sigma) << "epoch " << gga;
      EXPECT_LE(std::abs(nf.y() - truth.antenna_m.y()), 4.0 * sigma) << "epoch " << gga;
      EXPECT_EQ(st.gga.quality, 4) << "epoch " << gga;  // RTK fixed all the way at 7°/s
    } else if (st.type == nmea::SentenceType::Rmc) {
      ASSERT_LT(rmc, r.gps_truth.size());
      const auto& truth = r.gps_truth[rmc++];
      ASSERT_TRUE(st.rmc.fix() && st.rmc.has_speed);
      speed.add(st.rmc.speed_kn * 1852.0 / 3600.0 - std::abs(truth.speed_mps));
    }
  }
  EXPECT_LT(worst_vs_model_m, 0.001);
  EXPECT_EQ(speed.beyond_4, 0u) << "worst " << speed.worst;

  // --- Compass: HDT and HDG, every sentence, heading within 4σ -------------------
  for (const bool is_hdg : {false, true}) {
    const s::Compass& c = is_hdg ? r.hdg : r.hdt;
    const nmea::NmeaParser& p = is_hdg ? r.hdg_parser : r.hdt_parser;
    const NmeaLog& log = is_hdg ? r.hdg_log : r.hdt_log;
    const std::vector<double>& truth = is_hdg ? r.hdg_truth_deg : r.hdt_truth_deg;
    const s::CompassParams& params = is_hdg ? r.hdg_params : r.hdt_params;
    EXPECT_EQ(p.rejected(), 0u) << is_hdg;
    EXPECT_EQ(p.skipped(), 0u) << is_hdg;
    EXPECT_EQ(c.sentences_sent(), 161u) << is_hdg;  // 0 … 8.0 s at 20 Hz
    EXPECT_EQ(p.accepted(is_hdg ? nmea::SentenceType::Hdg : nmea::SentenceType::Hdt), c.sentences_sent());
    ASSERT_EQ(log.sentences.size(), truth.size()) << is_hdg;
    // σ of the white noise, plus the print's half digit (0.05°) as a uniform error.
    Errors heading{std::hypot(params.noise_sigma_deg, 0.05 / std::sqrt(3.0))};
    for (size_t k = 0; k < log.sentences.size(); ++k) {
      double h = 0.0;
      if (is_hdg) {
        ASSERT_TRUE(log.sentences[k].hdg.true_heading_deg(0.0, h));
        EXPECT_NEAR(log.sentences[k].hdg.deviation_deg, params.deviation_deg, 1e-9);
        EXPECT_NEAR(log.sentences[k].hdg.variation_deg, params.variation_deg, 1e-9);
      } else {
        ASSERT_TRUE(log.sentences[k].hdt.has_heading);
        h = log.sentences[k].hdt.heading_deg;
      }
      heading.add(wrap_deg(h - truth[k]));
    }
    EXPECT_EQ(heading.beyond_4, 0u) << is_hdg << " worst " << heading.worst;
    EXPECT_NEAR(heading.rms(), heading.sigma, 0.25 * heading.sigma) << is_hdg;
  }

  // --- LRF: every MD scan, ranges against the ray cast ---------------------------
  const scip::ParserCounters& sc = r.scip_parser.counters();
  EXPECT_EQ(sc.errors(), 0u);
  EXPECT_EQ(sc.replies, 1u);  // the MD acknowledgement
  EXPECT_EQ(r.lrf.scans_sent(), 80u);  // revolutions 0 … 7.9 s, at 750000 each one
  EXPECT_EQ(r.lrf.scans_skipped(), 0u);
  EXPECT_EQ(sc.scans, r.lrf.scans_sent());
  EXPECT_EQ(r.lrf_scans, r.lrf.scans_sent());
  EXPECT_EQ(r.lrf_missing, 0u);
  EXPECT_GT(r.lrf_expected_returns, 80u * 200u);  // the walls and posts fill much of the view
  // Gaussian σ 10 mm (and 0.3 mm of rounding to the millimetre): tens of
  // thousands of samples, so the 4σ tail (6·10⁻⁵) is counted, not forbidden.
  const Errors& e = r.lrf_errors;
  EXPECT_LE(static_cast<double>(e.beyond_4), 3e-4 * static_cast<double>(e.n)) << e.beyond_4 << " of " << e.n;
  EXPECT_LT(e.worst, 5.5 * e.sigma);
  EXPECT_NEAR(e.rms(), e.sigma, 0.05 * e.sigma);
  std::printf("streams: %zu GGA, %zu RMC, %zu HDT, %zu HDG; %zu scans, %zu ranges, rms %.2f mm, worst %.1f mm\n", gga,
              rmc, r.hdt_log.sentences.size(), r.hdg_log.sentences.size(), r.lrf_scans, e.n, e.rms() * 1e3,
              e.worst * 1e3);
}
