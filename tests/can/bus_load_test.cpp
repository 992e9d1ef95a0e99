// Bus load of the 500 kbit/s vehicle bus (docs/design.md §8), counted with the real bit
// length of every frame as packed: one second of traffic is built frame by frame —
// ten full 682-step scans of a room through ScanSender, twenty GPS fixes, fifty
// compass headings, the heartbeats — and each frame's bus_bits() (stuff bits and the
// 3-bit intermission included) summed. The worst case counts every frame at the most
// bits its DLC can take: the textbook bound, and the true maximum over all payloads
// (tests/can/stuffing_search_test.cpp). The test fails at 50 % or more.
//
// It also prints what the thesis's layout — one 8-byte frame per laser point, counted
// as 64 bits — really costs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "machines/can/bit_length.hpp"
#include "machines/can/can_tx.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/scan_codec.hpp"
#include "machines/can/scan_sender.hpp"
#include "machines/can/signal_codec.hpp"
#include "tests/can/scan_fixtures.hpp"

using namespace ugv::can;

namespace {

constexpr double kBitRate = 500000.0;
// The most bits a frame of each DLC can take, intermission included: 44 + 8n + the
// true maximum of stuff bits (6, 7, 9, 12, 14, 15, 18, 21, 22) + 3.
constexpr int kTrueWorstBusBits[9] = {53, 62, 72, 83, 93, 102, 113, 124, 133};

struct Category {
  std::string name;
  std::vector<CanFrame> frames;  // one second of them
};

struct Load {
  double real = 0, bound = 0, true_worst = 0;  // bits per second
  size_t frames = 0;
};

Load load_of(const std::vector<Category>& cats, bool print) {
  Load total;
  if (print) {
    std::printf("  %-22s %8s %10s %10s %8s %8s %8s\n", "traffic", "frames/s", "bits/frame", "bits/s",
                "load %", "bound %", "worst %");
  }
  for (const Category& c : cats) {
    Load l;
    for (const CanFrame& f : c.frames) {
      l.real += bus_bits(f);
      l.bound += worst_case_bus_bits(f.dlc);
      l.true_worst += kTrueWorstBusBits[f.dlc];
    }
    l.frames = c.frames.size();
    if (print) {
      std::printf("  %-22s %8zu %10.1f %10.0f %8.2f %8.2f %8.2f\n", c.name.c_str(), l.frames,
                  l.frames == 0 ? 0.0 : l.real / l.frames, l.real, 100 * l.real / kBitRate,
                  100 * l.bound / kBitRate, 100 * l.true_worst / kBitRate);
    }
    total.real += l.real;
    total.bound += l.bound;
    total.true_worst += l.true_worst;
    total.frames += l.frames;
  }
  if (print) {
    std::printf("  %-22s %8zu %10.1f %10.0f %8.2f %8.2f %8.2f\n", "total", total.frames,
                total.real / total.frames, total.real, 100 * total.real / kBitRate,
                100 * total.bound / kBitRate, 100 * total.true_worst / kBitRate);
  }
  return total;
}

// ── one second of each kind of traffic ───────────────────────────────────────────

std::vector<CanFrame>* g_sink = nullptr;
bool capture(void*, const CanFrame& f) {
  g_sink->push_back(f);
  return true;
}

// Ten scans of the room through the real sender (different noise each time).
Category scans() {
  Category c{"scan 682 steps @ 10 Hz", {}};
  g_sink = &c.frames;
  static CanFrame storage[32];
  static CanTx tx(storage, CanPort{nullptr, &capture}, "load.tx");
  static ScanSender sender(&tx, "load.sender");
  static LaserScan scan;
  uint32_t tick = 0;
  for (uint32_t k = 0; k < 10; ++k) {
    test::room_scan(scan, 1 + k);
    scan.start_time_us = 1000000u + 100000u * k;
    EXPECT_TRUE(sender.submit(scan));
    for (int n = 0; n < 1000 && (sender.busy() || tx.queued() != 0); ++n, ++tick) {
      sender.step(tick);
      tx.step(tick);
    }
  }
  return c;
}

// Twenty RTK fixes of a vehicle driving north-east at 0.5 m/s near Arlington, TX.
Category gps() {
  Category c{"GPS @ 20 Hz", {}};
  for (int k = 0; k < 20; ++k) {
    const double t = k * 0.05;
    const uint32_t now = 2000000u + 50000u * k;
    CanFrame p = make_frame(message(id::gps_position), now);
    pack(p, gps_position::latitude_deg, 32.7357123 + 0.5 * t * 0.7071 / 110900.0);
    pack_raw(p, gps_position::fix_parity, k & 1);
    pack(p, gps_position::longitude_deg, -97.1081456 + 0.5 * t * 0.7071 / 93500.0);
    CanFrame tm = make_frame(message(id::gps_time), now);
    pack_raw(tm, gps_time::sample_time_us, now - 3100);
    pack(tm, gps_time::utc_time_s, 64800.0 + t);
    pack_raw(tm, gps_time::fix_seq, k % 32);
    CanFrame st = make_frame(message(id::gps_status), now);
    pack_raw(st, gps_status::quality, 4);
    pack_raw(st, gps_status::satellites, 14);
    pack(st, gps_status::hdop, 0.8);
    pack(st, gps_status::diff_age_s, 1.0 + t);
    pack(st, gps_status::altitude_m, 183.4);
    pack_raw(st, gps_status::fix_seq, k % 32);
    CanFrame v = make_frame(message(id::gps_velocity), now);
    pack(v, gps_velocity::speed_mps, 0.5 + 0.01 * (k % 3));
    pack(v, gps_velocity::course_deg, 45.0 + 0.1 * k);
    pack_raw(v, gps_velocity::sample_time_us, now - 2900);
    c.frames.insert(c.frames.end(), {p, tm, st, v});
  }
  return c;
}

// Fifty headings of a slowly turning vehicle.
Category compass() {
  Category c{"compass @ 50 Hz", {}};
  for (int k = 0; k < 50; ++k) {
    CanFrame f = make_frame(message(id::compass_heading));
    pack(f, compass_heading::heading_deg, std::fmod(30.0 + 0.37 * k, 360.0));
    pack_raw(f, compass_heading::sample_time_us, 3000000u + 20000u * k + 17u * (k % 7));
    pack_raw(f, compass_heading::source, 0);
    c.frames.push_back(f);
  }
  return c;
}

Category heartbeats() {
  Category c{"heartbeats 3 @ 10 Hz", {}};
  const uint16_t ids[3] = {id::master_heartbeat, id::compass_heartbeat, id::gps_lrf_heartbeat};
  for (int k = 0; k < 10; ++k) {
    for (int n = 0; n < 3; ++n) {
      CanFrame f = make_frame(message(ids[n]));
      pack_raw(f, heartbeat::node_time_us, 123456789u * (n + 1) + 100000u * k);
      pack_raw(f, heartbeat::uptime_s, 600 + k / 10);
      pack_raw(f, heartbeat::seq, (37 * n + k) % 256);
      pack_raw(f, heartbeat::mode, 1);
      c.frames.push_back(f);
    }
  }
  return c;
}

Category status_frames() {
  Category c{"node status 3 @ 1 Hz", {}};
  const uint16_t ids[3] = {id::master_status, id::compass_status, id::gps_lrf_status};
  for (uint16_t i : ids) {
    CanFrame f = make_frame(message(i));
    pack_raw(f, node_status::input_errors, 3);
    pack_raw(f, node_status::slot_overruns, 1);
    c.frames.push_back(f);
  }
  return c;
}

// The master's 1 Hz report: pose, motion, target, command, 16 tracks, 6 slots.
Category telemetry() {
  Category c{"telemetry @ 1 Hz", {}};
  CanFrame pose = make_frame(message(id::telemetry_pose));
  pack(pose, telemetry_pose::x_m, 12.345);
  pack(pose, telemetry_pose::y_m, -3.21);
  pack(pose, telemetry_pose::heading_deg, 47.5);
  CanFrame motion = make_frame(message(id::telemetry_motion));
  pack(motion, telemetry_motion::speed_mps, 0.42);
  pack(motion, telemetry_motion::yaw_rate_dps, -3.5);
  pack_raw(motion, telemetry_motion::pose_time_us, 45678901);
  CanFrame target = make_frame(message(id::telemetry_target));
  pack(target, telemetry_target::vt_x_m, 13.1);
  pack(target, telemetry_target::vt_y_m, -2.9);
  pack_raw(target, telemetry_target::waypoint_index, 2);
  CanFrame command = make_frame(message(id::telemetry_command));
  pack(command, telemetry_command::cmd_heading_deg, 50.0);
  pack(command, telemetry_command::cmd_speed_mps, 0.4);
  pack(command, telemetry_command::wheel_left_radps, 6.1);
  pack(command, telemetry_command::wheel_right_radps, 5.2);
  c.frames.insert(c.frames.end(), {pose, motion, target, command});
  for (int k = 0; k < 16; ++k) {
    CanFrame t = make_frame(message(id::telemetry_track));
    pack_raw(t, telemetry_track::track_id, k);
    pack(t, telemetry_track::centre_x_m, 5.0 + 0.7 * k);
    pack(t, telemetry_track::centre_y_m, -1.0 + 0.3 * k);
    pack(t, telemetry_track::radius_m, 0.127);
    pack_raw(t, telemetry_track::hits, k % 16);
    c.frames.push_back(t);
  }
  for (int k = 0; k < 6; ++k) {
    CanFrame s = make_frame(message(id::telemetry_slot));
    pack_raw(s, telemetry_slot::slot, k);
    pack_raw(s, telemetry_slot::max_us, 40 + 300 * k);
    pack_raw(s, telemetry_slot::mean_us, 20 + 100 * k);
    c.frames.push_back(s);
  }
  return c;
}

// The thesis's layout: every laser point in its own 8-byte frame (angle in 0.01°
// and range in mm, two int32), one scan id, 682 points at 10 Hz.
Category thesis_scans() {
  Category c{"thesis: frame per point", {}};
  static LaserScan scan;
  for (uint32_t k = 0; k < 10; ++k) {
    test::room_scan(scan, 1 + k);
    for (uint16_t i = 0; i < scan.count; ++i) {
      CanFrame f;
      f.id = id::scan_data;
      f.dlc = 8;
      const int32_t angle = static_cast<int32_t>(std::lround(-(scan.first_step + i - 384) * 36000.0 / 1024.0));
      const int32_t range = scan.range_mm[i];
      for (int b = 0; b < 4; ++b) {
        f.data[b] = static_cast<uint8_t>(static_cast<uint32_t>(angle) >> (8 * b));
        f.data[4 + b] = static_cast<uint8_t>(static_cast<uint32_t>(range) >> (8 * b));
      }
      c.frames.push_back(f);
    }
  }
  return c;
}

}  // namespace

TEST(CanBusLoad, FullScanGpsCompassHeartbeatsUnderHalfTheBus) {
  const Category scan = scans();
  ASSERT_EQ(scan.frames.size(), 10u * (1 + 147 + 1));
  const std::vector<Category> required = {scan, gps(), compass(), heartbeats()};
  std::printf("\nCAN bus load at 500 kbit/s, one second of traffic (bits per frame include stuff bits "
              "and the 3-bit intermission)\n");
  const Load r = load_of(required, true);
  std::printf("  load %.2f %% with these payloads; worst case %.2f %% (textbook stuffing bound on every "
              "frame), %.2f %% (most stuff bits any payload can have)\n",
              100 * r.real / kBitRate, 100 * r.bound / kBitRate, 100 * r.true_worst / kBitRate);
  EXPECT_LT(r.real / kBitRate, 0.5);
  EXPECT_LT(r.bound / kBitRate, 0.5);
  // Sanity: between the unstuffed and the worst length.
  EXPECT_GT(r.real, 0.0);
  EXPECT_LE(r.real, r.true_worst);
  EXPECT_LE(r.true_worst, r.bound);
}

TEST(CanBusLoad, WholeBusWithStatusAndTelemetry) {
  const std::vector<Category> all = {scans(), gps(), compass(), heartbeats(), status_frames(), telemetry()};
  std::printf("\nThe whole bus, with node status and the master's telemetry\n");
  const Load a = load_of(all, true);
  EXPECT_LT(a.real / kBitRate, 0.5);
  EXPECT_LT(a.bound / kBitRate, 0.5);
}

TEST(CanBusLoad, ThesisLayoutCannotCarryFullScans) {
  const Category t = thesis_scans();
  ASSERT_EQ(t.frames.size(), 6820u);
  const double counted = 64.0 * t.frames.size();
  double real = 0;
  for (const CanFrame& f : t.frames) real += bus_bits(f);
  const double unstuffed = 111.0 * t.frames.size(), bound = 135.0 * t.frames.size();
  std::printf("\nThe thesis's layout, one 8-byte frame per point, 682 points at 10 Hz = %zu frames/s:\n"
              "  counted as 64 bits a frame: %.0f bit/s = %.1f %% of 500 kbit/s\n"
              "  true length of these frames: %.1f bits on average, %.0f bit/s = %.1f %%\n"
              "  (111 bits unstuffed: %.1f %%; 135 at the stuffing bound: %.1f %%)\n",
              t.frames.size(), counted, 100 * counted / kBitRate, real / t.frames.size(), real,
              100 * real / kBitRate, 100 * unstuffed / kBitRate, 100 * bound / kBitRate);
  EXPECT_GT(real / kBitRate, 1.0);  // more than the bus can carry, with no other traffic
  EXPECT_LT(counted / kBitRate, 1.0);  // while the 64-bit count makes it look possible
}
