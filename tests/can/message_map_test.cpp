// The message map's layout and the signal codec. Expected bytes are worked out by
// hand from the Intel layout (bit k of a frame = bit k%8 of byte k/8).
#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"
#include "tests/portable/ugv_test.hpp"

using namespace ugv;
using namespace ugv::can;

namespace {
bool bytes_are(const CanFrame& f, const uint8_t (&expected)[8]) {
  for (int i = 0; i < 8; ++i) {
    if (f.data[i] != expected[i]) return false;
  }
  return true;
}
}  // namespace

// heading 123.45° → raw 12345 = 0x3039 in bits 0–15; sample time 0x12345678 in bits
// 16–47; source 1 in bits 48–49.
UGV_TEST(CanMessageMap, CompassHeadingBytes) {
  CanFrame f = make_frame(message(id::compass_heading));
  UGV_EXPECT_EQ(f.dlc, 7);
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, 123.45) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack_raw(f, compass_heading::sample_time_us, 0x12345678) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack_raw(f, compass_heading::source, 1) == PackStatus::ok);
  const uint8_t expected[8] = {0x39, 0x30, 0x78, 0x56, 0x34, 0x12, 0x01, 0x00};
  UGV_EXPECT_TRUE(bytes_are(f, expected));
  UGV_EXPECT_NEAR(unpack(f, compass_heading::heading_deg), 123.45, 1e-9);
  UGV_EXPECT_EQ(unpack_raw(f, compass_heading::sample_time_us), 0x12345678);
}

// Arlington, TX: 32.7357° N, 97.1081° W, fix parity 1. 327357000 = 0x13831248 in
// bits 0–30, parity in bit 31 (byte 3 = 0x13 | 0x80); −971081000 = 0xC61E7AD8 in two's
// complement. Sydney, 33.8688° S: −338688000 in 31 bits = 0x6BD00800, with parity 1 =
// 0xEBD00800 — the sign is bit 30, not bit 31.
UGV_TEST(CanMessageMap, GpsPositionBytesAndSign) {
  CanFrame f = make_frame(message(id::gps_position));
  UGV_EXPECT_TRUE(pack(f, gps_position::latitude_deg, 32.7357) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack_raw(f, gps_position::fix_parity, 1) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(f, gps_position::longitude_deg, -97.1081) == PackStatus::ok);
  const uint8_t expected[8] = {0x48, 0x12, 0x83, 0x93, 0xD8, 0x7A, 0x1E, 0xC6};
  UGV_EXPECT_TRUE(bytes_are(f, expected));
  UGV_EXPECT_EQ(unpack_raw(f, gps_position::longitude_deg), -971081000);
  UGV_EXPECT_NEAR(unpack(f, gps_position::longitude_deg), -97.1081, 1e-9);
  UGV_EXPECT_NEAR(unpack(f, gps_position::latitude_deg), 32.7357, 1e-9);
  CanFrame g = make_frame(message(id::gps_position));
  UGV_EXPECT_TRUE(pack(g, gps_position::latitude_deg, -33.8688) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack_raw(g, gps_position::fix_parity, 1) == PackStatus::ok);
  const uint8_t south[4] = {0x00, 0x08, 0xD0, 0xEB};
  for (int i = 0; i < 4; ++i) UGV_EXPECT_EQ(g.data[i], south[i]);
  UGV_EXPECT_EQ(unpack_raw(g, gps_position::latitude_deg), -338688000);
  UGV_EXPECT_EQ(unpack_raw(g, gps_position::fix_parity), 1);
}

// quality 4 | satellites 12 | hdop 0.87 | age 1.2 s | altitude −12.3 m | fix_seq 7:
//   byte0 = 4 | (12 & 0xF) << 4 = 0xC4; byte1 = (87 & 0x3F) << 2 = 0x5C; byte2 = 87 >> 6 = 1;
//   byte3 = 12; −123 in 20 bits = 0xFFF85 from bit 36: byte4 = 0x50, byte5 = 0xF8,
//   byte6 = 0xFF; byte7 = 7.
UGV_TEST(CanMessageMap, GpsStatusBitFields) {
  CanFrame f = make_frame(message(id::gps_status));
  UGV_EXPECT_TRUE(pack(f, gps_status::quality, 4) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(f, gps_status::satellites, 12) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(f, gps_status::hdop, 0.87) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(f, gps_status::diff_age_s, 1.2) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(f, gps_status::altitude_m, -12.3) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(f, gps_status::fix_seq, 7) == PackStatus::ok);
  const uint8_t expected[8] = {0xC4, 0x5C, 0x01, 0x0C, 0x50, 0xF8, 0xFF, 0x07};
  UGV_EXPECT_TRUE(bytes_are(f, expected));
  UGV_EXPECT_EQ(unpack_raw(f, gps_status::altitude_m), -123);
  UGV_EXPECT_NEAR(unpack(f, gps_status::altitude_m), -12.3, 1e-9);
  UGV_EXPECT_NEAR(unpack(f, gps_status::hdop), 0.87, 1e-9);
}

// Range checks act on the quantised value; a refused value leaves the frame alone.
UGV_TEST(CanMessageMap, RangeChecks) {
  CanFrame f = make_frame(message(id::compass_heading));
  pack(f, compass_heading::heading_deg, 10.0);
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, 359.994) == PackStatus::ok);  // 35999
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, 359.996) == PackStatus::above_max);  // 36000
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, 360.0) == PackStatus::above_max);
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, -0.004) == PackStatus::ok);  // rounds to 0
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, -0.006) == PackStatus::below_min);
  UGV_EXPECT_EQ(unpack_raw(f, compass_heading::heading_deg), 0);
  pack(f, compass_heading::heading_deg, 10.0);
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, 0.0 / 0.0) == PackStatus::not_finite);
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, 1.0 / 0.0) == PackStatus::not_finite);
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, 1e30) == PackStatus::above_max);
  UGV_EXPECT_TRUE(pack(f, compass_heading::heading_deg, -1e30) == PackStatus::below_min);
  UGV_EXPECT_EQ(unpack_raw(f, compass_heading::heading_deg), 1000);

  CanFrame g = make_frame(message(id::gps_position));
  UGV_EXPECT_TRUE(pack(g, gps_position::latitude_deg, 90.00000004) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(g, gps_position::latitude_deg, 90.0000001) == PackStatus::above_max);
  UGV_EXPECT_TRUE(pack(g, gps_position::longitude_deg, -180.0) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(g, gps_position::longitude_deg, -180.0000001) == PackStatus::below_min);

  // 4-bit quality: 9 fits the field but not the map's range 0…8.
  CanFrame s = make_frame(message(id::gps_status));
  UGV_EXPECT_TRUE(pack_raw(s, gps_status::quality, 9) == PackStatus::above_max);
  UGV_EXPECT_TRUE(pack_raw(s, gps_status::quality, -1) == PackStatus::below_min);
  // The unchecked 56-bit payload takes any 56-bit value and nothing wider.
  CanFrame d = make_frame(message(id::scan_data));
  UGV_EXPECT_TRUE(pack_raw(d, scan_data::payload, (int64_t{1} << 56) - 1) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack_raw(d, scan_data::payload, int64_t{1} << 56) == PackStatus::above_max);
}

// Angles wrap: 359.996° rounds to 360.00°, which is 0.00°; −90° is 270°; 725.5° is 5.5°.
UGV_TEST(CanMessageMap, CyclicAngles) {
  CanFrame f = make_frame(message(id::compass_heading));
  UGV_EXPECT_TRUE(pack_cyclic(f, compass_heading::heading_deg, 359.996, 360.0) == PackStatus::ok);
  UGV_EXPECT_EQ(unpack_raw(f, compass_heading::heading_deg), 0);
  UGV_EXPECT_TRUE(pack_cyclic(f, compass_heading::heading_deg, 359.994, 360.0) == PackStatus::ok);
  UGV_EXPECT_EQ(unpack_raw(f, compass_heading::heading_deg), 35999);
  UGV_EXPECT_TRUE(pack_cyclic(f, compass_heading::heading_deg, -90.0, 360.0) == PackStatus::ok);
  UGV_EXPECT_EQ(unpack_raw(f, compass_heading::heading_deg), 27000);
  UGV_EXPECT_TRUE(pack_cyclic(f, compass_heading::heading_deg, 725.5, 360.0) == PackStatus::ok);
  UGV_EXPECT_EQ(unpack_raw(f, compass_heading::heading_deg), 550);
  UGV_EXPECT_TRUE(pack_cyclic(f, compass_heading::heading_deg, 360.0, 360.0) == PackStatus::ok);
  UGV_EXPECT_EQ(unpack_raw(f, compass_heading::heading_deg), 0);
  UGV_EXPECT_TRUE(pack_cyclic(f, compass_heading::heading_deg, 1.0 / 0.0, 360.0) == PackStatus::not_finite);
}

UGV_TEST(CanMessageMap, Saturation) {
  CanFrame f = make_frame(message(id::gps_status));
  UGV_EXPECT_TRUE(pack_saturated(f, gps_status::altitude_m, 20000.0) == PackStatus::clamped);
  UGV_EXPECT_NEAR(unpack(f, gps_status::altitude_m), 18000.0, 1e-9);
  UGV_EXPECT_TRUE(pack_saturated(f, gps_status::altitude_m, -1e30) == PackStatus::clamped);
  UGV_EXPECT_NEAR(unpack(f, gps_status::altitude_m), -1000.0, 1e-9);
  UGV_EXPECT_TRUE(pack_saturated(f, gps_status::altitude_m, 250.04) == PackStatus::ok);
  UGV_EXPECT_EQ(unpack_raw(f, gps_status::altitude_m), 2500);
  UGV_EXPECT_TRUE(pack_saturated(f, gps_status::altitude_m, 0.0 / 0.0) == PackStatus::not_finite);
}

// 1e-7° of latitude is 2π·6 378 137 m/360 · 1e-7 ≈ 1.113 cm on the sphere of the
// equatorial radius (the meridian's 1.106–1.117 cm); rounding errs by half of that.
UGV_TEST(CanMessageMap, PositionQuantisation) {
  const double step_deg = gps_position::latitude_deg.scale;
  const double step_m = step_deg * 3.141592653589793 / 180.0 * 6378137.0;
  UGV_EXPECT_NEAR(step_m, 0.01113, 0.00001);
  UGV_EXPECT_TRUE(step_m / 2 < 0.011);
  uint32_t x = 7u;
  for (int i = 0; i < 1000; ++i) {
    x = x * 1664525u + 1013904223u;
    const double lat = -90.0 + 180.0 * (x / 4294967296.0);
    CanFrame f = make_frame(message(id::gps_position));
    UGV_ASSERT_TRUE(pack(f, gps_position::latitude_deg, lat) == PackStatus::ok);
    const double err = unpack(f, gps_position::latitude_deg) - lat;
    UGV_ASSERT_TRUE(err <= 0.5e-7 + 1e-12 && err >= -0.5e-7 - 1e-12);
  }
  // Heading: 0.01° steps.
  UGV_EXPECT_NEAR(compass_heading::heading_deg.scale, 0.01, 0.0);
}

// Duties right forward 0.5 → raw 5000 = 0x1388 in bits 0–13, left forward 1.0 →
// 10000 = 0x2710 in bits 28–41 (bytes 3–5: 0x00 0x71 0x02), seq 0xAB in byte 7.
// Encoders: left 0xFFFE, right 0x0102, seq 7 in a 5-byte frame.
UGV_TEST(CanMessageMap, PlantFramesBytes) {
  CanFrame p = make_frame(message(id::plant_pwm));
  UGV_EXPECT_EQ(p.dlc, 8);
  UGV_EXPECT_TRUE(pack(p, plant_pwm::right_forward, 0.5) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(p, plant_pwm::right_back, 0.0) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(p, plant_pwm::left_forward, 1.0) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack(p, plant_pwm::left_back, 0.0) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack_raw(p, plant_pwm::seq, 0xAB) == PackStatus::ok);
  const uint8_t pwm_bytes[8] = {0x88, 0x13, 0x00, 0x00, 0x71, 0x02, 0x00, 0xAB};
  UGV_EXPECT_TRUE(bytes_are(p, pwm_bytes));
  UGV_EXPECT_TRUE(pack(p, plant_pwm::left_back, 1.0001) == PackStatus::above_max);
  UGV_EXPECT_NEAR(unpack(p, plant_pwm::left_forward), 1.0, 0.0);

  CanFrame e = make_frame(message(id::plant_encoders));
  UGV_EXPECT_EQ(e.dlc, 5);
  UGV_EXPECT_TRUE(pack_raw(e, plant_encoders::left_count, 0xFFFE) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack_raw(e, plant_encoders::right_count, 0x0102) == PackStatus::ok);
  UGV_EXPECT_TRUE(pack_raw(e, plant_encoders::seq, 7) == PackStatus::ok);
  const uint8_t enc_bytes[8] = {0xFE, 0xFF, 0x02, 0x01, 0x07, 0x00, 0x00, 0x00};
  UGV_EXPECT_TRUE(bytes_are(e, enc_bytes));
  UGV_EXPECT_TRUE(message(id::plant_encoders).sender == Node::plant);
  UGV_EXPECT_EQ(message(id::plant_encoders).receivers, kToMaster);
  UGV_EXPECT_EQ(message(id::plant_pwm).receivers, kToPlant);
}

// Lower id wins arbitration: heartbeats, then the drive frames, compass, GPS,
// scan, status, telemetry.
UGV_TEST(CanMessageMap, PriorityFollowsUrgency) {
  const uint16_t order[] = {id::master_heartbeat, id::compass_heartbeat, id::gps_lrf_heartbeat,
                            id::plant_pwm,        id::plant_encoders,
                            id::compass_heading,  id::gps_position,      id::gps_time,
                            id::gps_status,       id::gps_velocity,      id::scan_begin,
                            id::scan_data,        id::scan_end,          id::master_status,
                            id::compass_status,   id::gps_lrf_status,    id::telemetry_pose,
                            id::telemetry_motion, id::telemetry_target,  id::telemetry_command,
                            id::telemetry_track,  id::telemetry_slot};
  UGV_ASSERT_EQ(sizeof(order) / sizeof(order[0]), kMessageCount);
  for (size_t i = 0; i < kMessageCount; ++i) {
    UGV_EXPECT_EQ(kMessages[i].id, order[i]);
    if (i > 0) {
      UGV_EXPECT_TRUE(order[i - 1] < order[i]);
    }
  }
  // The drive loop's frames win over every sensor frame: a stop must not wait
  // behind a laser scan.
  for (const Message& m : kMessages) {
    if (m.sender == Node::compass || m.sender == Node::gps_lrf) {
      if (m.id >= 0x100) {
        UGV_EXPECT_TRUE(m.id > id::plant_encoders);
      }
    }
  }
  // Every telemetry frame loses to every sensor frame.
  for (const Message& m : kMessages) {
    if (m.sender == Node::master && m.id >= 0x600) {
      UGV_EXPECT_TRUE(m.id > id::gps_lrf_status);
    }
  }
}

UGV_TEST(CanMessageMap, PeriodsAndSenders) {
  UGV_EXPECT_EQ(message(id::compass_heading).period_ms, 20);  // 50 Hz
  UGV_EXPECT_EQ(message(id::gps_position).period_ms, 50);     // 20 Hz
  UGV_EXPECT_EQ(message(id::gps_status).period_ms, 50);
  UGV_EXPECT_EQ(message(id::scan_begin).period_ms, 100);      // 10 Hz scans
  UGV_EXPECT_EQ(message(id::scan_data).period_ms, 0);         // per scan
  UGV_EXPECT_EQ(message(id::master_heartbeat).period_ms, 100);
  UGV_EXPECT_TRUE(message(id::compass_heading).sender == Node::compass);
  UGV_EXPECT_TRUE(message(id::scan_end).sender == Node::gps_lrf);
  UGV_EXPECT_TRUE(message(id::telemetry_pose).sender == Node::master);
  UGV_EXPECT_EQ(message(id::telemetry_pose).receivers, kToNobody);
  UGV_EXPECT_TRUE(find_message(0x7FF) == nullptr);
  volatile uint16_t unknown = 0x7FF;  // not a constant: the run-time path
  UGV_EXPECT_TRUE(&message(unknown) == &kUnknownMessage);
  UGV_EXPECT_FALSE(valid(make_frame(message(unknown))));
  UGV_EXPECT_TRUE(find_message(id::gps_time) == &message(id::gps_time));
}

// Handles are looked up by name in the table at compile time.
UGV_TEST(CanMessageMap, NamedHandles) {
  UGV_EXPECT_EQ(scan_end::crc32.start_bit, 24);
  UGV_EXPECT_EQ(scan_end::crc32.length, 32);
  UGV_EXPECT_EQ(gps_time::fix_seq.start_bit, 59);
  UGV_EXPECT_EQ(gps_status::fix_seq.start_bit, 56);
  UGV_EXPECT_EQ(gps_status::fix_seq.length, gps_time::fix_seq.length);
  UGV_EXPECT_EQ(heartbeat::mode.value_count, 4);
  UGV_EXPECT_TRUE(detail::same(gps_status::quality.values[4].name, "rtk_fixed"));
}

UGV_TEST(CanMessageMap, BitFieldsAcrossBytes) {
  uint8_t d[8] = {};
  put_bits(d, 5, 9, 0x1FF);
  UGV_EXPECT_EQ(d[0], 0xE0);
  UGV_EXPECT_EQ(d[1], 0x3F);
  UGV_EXPECT_EQ(get_bits(d, 5, 9), 0x1FFu);
  put_bits(d, 6, 2, 0);
  UGV_EXPECT_EQ(d[0], 0x20);
  UGV_EXPECT_EQ(get_bits(d, 0, 64), 0x3F20u);
}
