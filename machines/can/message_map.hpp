#pragma once
// The CAN message map of the vehicle: every frame on the 500 kbit/s bus, its id,
// sender, period, length and signal layout. This table is the one source in code;
// docs/ugv.dbc carries the same content for CAN tools, and
// tests/can/dbc_test.cpp fails if the two differ in any message or signal.
//
// Conventions
// - 11-bit ids; a lower id wins arbitration, so ids follow urgency:
//     0x010… heartbeats   node clocks and liveness (safety: a silent node is stale)
//     0x040… drive        PWM duties and encoder counts between the master and a
//                         plant node (bench I/O board or simulated vehicle), 50/100 Hz
//     0x100… compass      heading, 50 Hz
//     0x200… GPS          position, time, status, velocity, 20 Hz
//     0x300… laser scan   begin / data / end, 10 Hz scans
//     0x500… node status  error and overrun counters, 1 Hz
//     0x600… telemetry    the master's pose, target, commands, tracks, slot statistics
// - Signals are little-endian (Intel, DBC "@1"); start bit = bit position of the
//   least significant bit, byte k holding bits 8k…8k+7. physical = raw·scale + offset.
// - Times are a sender's free-running microsecond clock (uint32, wraps every
//   71.6 min; compare by unsigned difference). Heartbeats relate node clocks: the
//   receiver stamps each heartbeat on its own clock.
// - Counters that a receiver differences (seq, error counters) wrap; uptime saturates.
// - Ranges: each signal says what its senders do with a value whose quantised raw
//   value falls outside [min, max] (Limit): refuse it (the signal is sent as raw 0
//   and the encoder says which signal it refused), saturate at the limit, wrap
//   (counters: the low bits), or take it modulo one turn (angles: [min, max] and one
//   step more is the turn, 360.00° is sent as 0.00°). A signal with min == max == 0
//   is checked against its raw width only. machines/can/codec.hpp does all of it.
// - Quantisation: heading 0.01° (≤ 0.005° error). Latitude (int31) and longitude
//   (int32) in 1e-7°: one step is 1.106–1.117 cm along a meridian and at most
//   1.113 cm along a parallel, so rounding to the nearest step errs by at most 0.56 cm.
//
// Pairing GPS frames: one fix is sent as gps_position, gps_time and gps_status (the
// ids put them on the bus in that order). gps_time and gps_status carry the fix's
// 5-bit fix_seq; gps_position has room for its lowest bit only (latitude needs 31
// bits, longitude 32), fix_parity. A receiver keeps the latest gps_position and
// pairs it with a gps_time whose fix_seq has the same parity; otherwise the position
// is not of that fix (a frame was lost, or the next fix's position overtook this
// fix's time in a backlogged queue) and is not used with it.
//
// Laser scans (machines/can/scan_codec.hpp): scan_begin, then scan_data frames
// carrying 12-bit range codes as one little-endian bit stream, 7 bytes per frame
// (the last frame only as long as needed), then scan_end with the count and the
// CRC-32 of the stream. Each data frame carries the low 4 bits of the scan id and of
// its own index, so a lost or foreign frame is seen at once; count and CRC catch the
// rest. All three ids are adjacent and sent by one node, in order.
#include <cstddef>
#include <cstdint>

namespace ugv::can {

// plant: what drives the tracks and counts their encoders when they are not wired
// to the master (a bench I/O board, or `ugv plant`, the simulated vehicle).
enum class Node : uint8_t { master, compass, gps_lrf, plant };
inline constexpr uint8_t kNodeCount = 4;
inline constexpr const char* kNodeNames[kNodeCount] = {"master", "compass", "gps_lrf", "plant"};
constexpr uint8_t node_bit(Node n) { return static_cast<uint8_t>(1u << static_cast<uint8_t>(n)); }
inline constexpr uint8_t kToMaster = node_bit(Node::master);
inline constexpr uint8_t kToSensors = node_bit(Node::compass) | node_bit(Node::gps_lrf);
inline constexpr uint8_t kToPlant = node_bit(Node::plant);
inline constexpr uint8_t kToNobody = 0;  // telemetry: for loggers and tools only

enum class ByteOrder : uint8_t { intel, motorola };  // only intel is used (and supported)

// What a sender does with a value outside the signal's range (see the conventions).
enum class Limit : uint8_t { refuse, saturate, wrap, cyclic };

struct ValueName {
  int64_t raw;
  const char* name;
};

struct Signal {
  const char* name;
  uint8_t start_bit;
  uint8_t length;
  ByteOrder order;
  bool is_signed;
  double scale;
  double offset;
  double min;
  double max;
  const char* unit;
  const char* comment;
  const ValueName* values = nullptr;
  uint8_t value_count = 0;
  Limit limit = Limit::refuse;
};

struct Message {
  uint16_t id;
  const char* name;
  Node sender;
  uint8_t receivers;   // node_bit() set; kToNobody for telemetry
  uint16_t period_ms;  // 0: sent on an event (per scan, per track, per slot)
  uint8_t dlc;         // the length every frame of this message has (scan_data: at most)
  const Signal* signals;
  uint8_t signal_count;
  const char* comment;
};

namespace detail {
constexpr Signal u(const char* name, uint8_t start, uint8_t length, double scale, double min,
                   double max, const char* unit, const char* comment) {
  return Signal{name, start, length, ByteOrder::intel, false, scale, 0.0, min, max, unit, comment};
}
constexpr Signal s(const char* name, uint8_t start, uint8_t length, double scale, double min,
                   double max, const char* unit, const char* comment) {
  return Signal{name, start, length, ByteOrder::intel, true, scale, 0.0, min, max, unit, comment};
}
template <size_t N>
constexpr Signal with_values(Signal sig, const ValueName (&values)[N]) {
  sig.values = values;
  sig.value_count = static_cast<uint8_t>(N);
  return sig;
}
constexpr Signal with_limit(Signal sig, Limit limit) {
  sig.limit = limit;
  return sig;
}
constexpr Signal saturating(Signal sig) { return with_limit(sig, Limit::saturate); }
constexpr Signal wrapping(Signal sig) { return with_limit(sig, Limit::wrap); }
constexpr Signal cyclic(Signal sig) { return with_limit(sig, Limit::cyclic); }
template <size_t N>
constexpr Message message(uint16_t id, const char* name, Node sender, uint8_t receivers,
                          uint16_t period_ms, uint8_t dlc, const Signal (&signals)[N],
                          const char* comment) {
  return Message{id, name, sender, receivers, period_ms, dlc, signals, static_cast<uint8_t>(N), comment};
}
constexpr bool same(const char* a, const char* b) {
  size_t i = 0;
  while (a[i] != '\0' && a[i] == b[i]) ++i;
  return a[i] == b[i];
}
// A reference to the signal named `name`; a name that is not in the table makes the
// constant evaluation read past the array, which fails to compile.
template <size_t N>
constexpr const Signal& find(const Signal (&signals)[N], const char* name) {
  size_t i = 0;
  while (i < N && !same(signals[i].name, name)) ++i;
  return signals[i];
}
inline constexpr double kU32Max = 4294967295.0;
}  // namespace detail

#define UGV_CAN_SIGNAL(sig) inline constexpr const Signal& sig = ::ugv::can::detail::find(kSignals, #sig)

// ── heartbeats (one layout, three senders) ─────────────────────────────────────────
namespace heartbeat {
inline constexpr ValueName kModes[] = {{0, "starting"}, {1, "running"}, {2, "degraded"}, {3, "fault"}};
inline constexpr Signal kSignals[] = {
    detail::u("node_time_us", 0, 32, 1, 0, detail::kU32Max, "us",
              "sender clock when the frame was queued"),
    detail::saturating(detail::u("uptime_s", 32, 16, 1, 0, 65535, "s", "seconds since start, saturating")),
    detail::wrapping(detail::u("seq", 48, 8, 1, 0, 255, "", "heartbeat counter, wraps")),
    detail::with_values(detail::u("mode", 56, 4, 1, 0, 3, "", "node mode"), kModes),
};
UGV_CAN_SIGNAL(node_time_us);
UGV_CAN_SIGNAL(uptime_s);
UGV_CAN_SIGNAL(seq);
UGV_CAN_SIGNAL(mode);
}  // namespace heartbeat

// ── drive (master ↔ plant) ─────────────────────────────────────────────────────────
// The four duties of the H-bridges (machines/pwm channel order) and the tracks'
// quadrature counters, for a vehicle whose motors and encoders are not wired to
// the master. Each direction carries a sequence number: a receiver tells a lost
// frame (a gap) from a repeated one, and a silent sender by the frames' age.
namespace plant_pwm {
inline constexpr Signal kSignals[] = {
    detail::saturating(detail::u("right_forward", 0, 14, 0.0001, 0, 1, "",
                                 "duty of the right track's forward channel")),
    detail::saturating(detail::u("right_back", 14, 14, 0.0001, 0, 1, "",
                                 "duty of the right track's reverse channel")),
    detail::saturating(detail::u("left_forward", 28, 14, 0.0001, 0, 1, "",
                                 "duty of the left track's forward channel")),
    detail::saturating(detail::u("left_back", 42, 14, 0.0001, 0, 1, "",
                                 "duty of the left track's reverse channel")),
    detail::wrapping(detail::u("seq", 56, 8, 1, 0, 255, "", "frame counter, wraps")),
};
UGV_CAN_SIGNAL(right_forward);
UGV_CAN_SIGNAL(right_back);
UGV_CAN_SIGNAL(left_forward);
UGV_CAN_SIGNAL(left_back);
UGV_CAN_SIGNAL(seq);
}  // namespace plant_pwm

namespace plant_encoders {
inline constexpr Signal kSignals[] = {
    detail::wrapping(detail::u("left_count", 0, 16, 1, 0, 65535, "",
                               "left track's free-running quadrature counter, wraps")),
    detail::wrapping(detail::u("right_count", 16, 16, 1, 0, 65535, "",
                               "right track's free-running quadrature counter, wraps")),
    detail::wrapping(detail::u("seq", 32, 8, 1, 0, 255, "", "frame counter, wraps: a gap is a lost frame")),
};
UGV_CAN_SIGNAL(left_count);
UGV_CAN_SIGNAL(right_count);
UGV_CAN_SIGNAL(seq);
}  // namespace plant_encoders

// ── compass ────────────────────────────────────────────────────────────────────────
namespace compass_heading {
inline constexpr ValueName kSources[] = {{0, "hdt"}, {1, "hdg_sentence_variation"}, {2, "hdg_configured_variation"}};
inline constexpr Signal kSignals[] = {
    detail::cyclic(detail::u("heading_deg", 0, 16, 0.01, 0, 359.99, "deg",
                             "true heading, clockwise from true north; 360.00 is sent as 0.00")),
    detail::u("sample_time_us", 16, 32, 1, 0, detail::kU32Max, "us",
              "compass node clock when the sentence's first byte arrived"),
    detail::with_values(detail::u("source", 48, 2, 1, 0, 2, "", "how the true heading was obtained"), kSources),
};
UGV_CAN_SIGNAL(heading_deg);
UGV_CAN_SIGNAL(sample_time_us);
UGV_CAN_SIGNAL(source);
}  // namespace compass_heading

// ── GPS ────────────────────────────────────────────────────────────────────────────
namespace gps_position {
inline constexpr Signal kSignals[] = {
    detail::saturating(detail::s("latitude_deg", 0, 31, 1e-7, -90, 90, "deg",
                                 "WGS84 latitude, north positive")),
    detail::wrapping(detail::u("fix_parity", 31, 1, 1, 0, 1, "",
                               "lowest bit of the fix's fix_seq (gps_time, gps_status)")),
    detail::saturating(detail::s("longitude_deg", 32, 32, 1e-7, -180, 180, "deg",
                                 "WGS84 longitude, east positive")),
};
UGV_CAN_SIGNAL(latitude_deg);
UGV_CAN_SIGNAL(fix_parity);
UGV_CAN_SIGNAL(longitude_deg);
}  // namespace gps_position

namespace gps_time {
inline constexpr Signal kSignals[] = {
    detail::u("sample_time_us", 0, 32, 1, 0, detail::kU32Max, "us",
              "gps_lrf node clock when the GGA sentence's first byte arrived"),
    detail::u("utc_time_s", 32, 27, 0.001, 0, 86400.999, "s", "UTC time of day of the fix (86400.x: leap second)"),
    detail::wrapping(detail::u("fix_seq", 59, 5, 1, 0, 31, "",
                               "fix counter, wraps; equal in gps_time and gps_status of one fix")),
};
UGV_CAN_SIGNAL(sample_time_us);
UGV_CAN_SIGNAL(utc_time_s);
UGV_CAN_SIGNAL(fix_seq);
}  // namespace gps_time

namespace gps_status {
inline constexpr ValueName kQualities[] = {{0, "invalid"},   {1, "gps"},       {2, "dgps"},
                                           {3, "pps"},       {4, "rtk_fixed"}, {5, "rtk_float"},
                                           {6, "estimated"}, {7, "manual"},    {8, "simulation"}};
inline constexpr Signal kSignals[] = {
    detail::with_values(detail::u("quality", 0, 4, 1, 0, 8, "", "GGA fix quality"), kQualities),
    detail::saturating(detail::u("satellites", 4, 6, 1, 0, 63, "", "satellites in use")),
    detail::saturating(detail::u("hdop", 10, 14, 0.01, 0, 163.83, "", "horizontal dilution of precision")),
    detail::saturating(detail::u("diff_age_s", 24, 12, 0.1, 0, 409.5, "s",
                                 "age of differential corrections, 0 without")),
    detail::saturating(detail::s("altitude_m", 36, 20, 0.1, -1000, 18000, "m",
                                 "antenna altitude above mean sea level")),
    detail::wrapping(detail::u("fix_seq", 56, 5, 1, 0, 31, "", "fix counter, as in gps_time")),
};
UGV_CAN_SIGNAL(quality);
UGV_CAN_SIGNAL(satellites);
UGV_CAN_SIGNAL(hdop);
UGV_CAN_SIGNAL(diff_age_s);
UGV_CAN_SIGNAL(altitude_m);
UGV_CAN_SIGNAL(fix_seq);
}  // namespace gps_status

namespace gps_velocity {
inline constexpr Signal kSignals[] = {
    detail::saturating(detail::u("speed_mps", 0, 16, 0.01, 0, 655.35, "m/s", "speed over ground (RMC)")),
    detail::cyclic(detail::u("course_deg", 16, 16, 0.01, 0, 359.99, "deg",
                             "true course over ground, clockwise from north")),
    detail::u("sample_time_us", 32, 32, 1, 0, detail::kU32Max, "us",
              "gps_lrf node clock when the RMC sentence's first byte arrived"),
};
UGV_CAN_SIGNAL(speed_mps);
UGV_CAN_SIGNAL(course_deg);
UGV_CAN_SIGNAL(sample_time_us);
}  // namespace gps_velocity

// ── laser scan ─────────────────────────────────────────────────────────────────────
namespace scan_begin {
inline constexpr Signal kSignals[] = {
    detail::wrapping(detail::u("scan_id", 0, 8, 1, 0, 255, "", "scan counter, wraps")),
    detail::u("start_time_us", 8, 32, 1, 0, detail::kU32Max, "us",
              "gps_lrf node clock when the mirror passed step 0; step s was measured at "
              "start_time_us + s * 100000 / 1024"),
    detail::u("first_step", 40, 10, 1, 0, 768, "", "first step (URG-04LX: 0..768, front 384)"),
    detail::u("last_step", 50, 10, 1, 0, 768, "", "last step"),
    detail::u("cluster", 60, 4, 1, 1, 15, "", "steps per range; count = ceil((last-first+1)/cluster)"),
};
UGV_CAN_SIGNAL(scan_id);
UGV_CAN_SIGNAL(start_time_us);
UGV_CAN_SIGNAL(first_step);
UGV_CAN_SIGNAL(last_step);
UGV_CAN_SIGNAL(cluster);
}  // namespace scan_begin

namespace scan_data {
inline constexpr Signal kSignals[] = {
    detail::wrapping(detail::u("scan_id", 0, 4, 1, 0, 15, "", "low 4 bits of the scan id")),
    detail::wrapping(detail::u("frame_index", 4, 4, 1, 0, 15, "",
                               "low 4 bits of this frame's index in the scan")),
    detail::u("payload", 8, 56, 1, 0, 0, "",
              "7 bytes of the scan's bit stream: 12-bit range codes, LSB first; code c < 2048 "
              "is c mm (values < 20 are sensor error codes), c >= 2048 is 2048 + 2(c - 2048) mm"),
};
UGV_CAN_SIGNAL(scan_id);
UGV_CAN_SIGNAL(frame_index);
UGV_CAN_SIGNAL(payload);
}  // namespace scan_data

namespace scan_end {
inline constexpr Signal kSignals[] = {
    detail::wrapping(detail::u("scan_id", 0, 8, 1, 0, 255, "", "as in scan_begin")),
    detail::u("count", 8, 10, 1, 1, 769, "", "ranges in the scan"),
    detail::u("crc32", 24, 32, 1, 0, detail::kU32Max, "",
              "CRC-32 (IEEE 802.3) of the scan's bit stream, ceil(12 * count / 8) bytes"),
};
UGV_CAN_SIGNAL(scan_id);
UGV_CAN_SIGNAL(count);
UGV_CAN_SIGNAL(crc32);
}  // namespace scan_end

// ── node status (one layout, three senders) ────────────────────────────────────────
namespace node_status {
inline constexpr Signal kSignals[] = {
    detail::wrapping(detail::u("input_errors", 0, 16, 1, 0, 65535, "",
                               "sensor input rejected (sentences, responses), wraps")),
    detail::wrapping(detail::u("can_tx_dropped", 16, 16, 1, 0, 65535, "",
                               "frames dropped by the transmit queue, wraps")),
    detail::wrapping(detail::u("can_rx_lost", 32, 16, 1, 0, 65535, "",
                               "received frames lost to a full receive ring, wraps")),
    detail::wrapping(detail::u("slot_overruns", 48, 16, 1, 0, 65535, "",
                               "slot releases over budget, all slots, wraps")),
};
UGV_CAN_SIGNAL(input_errors);
UGV_CAN_SIGNAL(can_tx_dropped);
UGV_CAN_SIGNAL(can_rx_lost);
UGV_CAN_SIGNAL(slot_overruns);
}  // namespace node_status

// ── master telemetry ───────────────────────────────────────────────────────────────
namespace telemetry_pose {
inline constexpr Signal kSignals[] = {
    detail::saturating(detail::s("x_m", 0, 24, 0.001, -8388.608, 8388.607, "m",
                                 "vehicle position X (true north) in NF")),
    detail::saturating(detail::s("y_m", 24, 24, 0.001, -8388.608, 8388.607, "m",
                                 "vehicle position Y (east) in NF")),
    detail::cyclic(detail::u("heading_deg", 48, 16, 0.01, 0, 359.99, "deg",
                             "vehicle heading, clockwise from true north")),
};
UGV_CAN_SIGNAL(x_m);
UGV_CAN_SIGNAL(y_m);
UGV_CAN_SIGNAL(heading_deg);
}  // namespace telemetry_pose

namespace telemetry_motion {
inline constexpr Signal kSignals[] = {
    detail::saturating(detail::s("speed_mps", 0, 16, 0.001, -32.768, 32.767, "m/s",
                                 "vehicle speed, forward positive")),
    detail::saturating(detail::s("yaw_rate_dps", 16, 16, 0.01, -327.68, 327.67, "deg/s",
                                 "heading rate, clockwise positive")),
    detail::u("pose_time_us", 32, 32, 1, 0, detail::kU32Max, "us", "master clock of the pose"),
};
UGV_CAN_SIGNAL(speed_mps);
UGV_CAN_SIGNAL(yaw_rate_dps);
UGV_CAN_SIGNAL(pose_time_us);
}  // namespace telemetry_motion

namespace telemetry_target {
inline constexpr ValueName kModes[] = {{0, "pursue"}, {1, "contour"}, {2, "escape"}, {3, "stopped"}};
inline constexpr Signal kSignals[] = {
    detail::saturating(detail::s("vt_x_m", 0, 24, 0.001, -8388.608, 8388.607, "m", "virtual target X in NF")),
    detail::saturating(detail::s("vt_y_m", 24, 24, 0.001, -8388.608, 8388.607, "m", "virtual target Y in NF")),
    detail::u("waypoint_index", 48, 8, 1, 0, 255, "", "waypoint the virtual target runs to"),
    detail::u("stop", 56, 1, 1, 0, 1, "", "stop flag raised (last waypoint reached or safety)"),
    detail::u("vt_waiting", 57, 1, 1, 0, 1, "", "virtual target waits on a waypoint"),
    detail::with_values(detail::u("guidance_mode", 58, 3, 1, 0, 3, "", "target follower rule in force"), kModes),
};
UGV_CAN_SIGNAL(vt_x_m);
UGV_CAN_SIGNAL(vt_y_m);
UGV_CAN_SIGNAL(waypoint_index);
UGV_CAN_SIGNAL(stop);
UGV_CAN_SIGNAL(vt_waiting);
UGV_CAN_SIGNAL(guidance_mode);
}  // namespace telemetry_target

namespace telemetry_command {
inline constexpr Signal kSignals[] = {
    detail::cyclic(detail::u("cmd_heading_deg", 0, 16, 0.01, 0, 359.99, "deg", "commanded heading")),
    detail::saturating(detail::s("cmd_speed_mps", 16, 16, 0.001, -32.768, 32.767, "m/s", "commanded speed")),
    detail::saturating(detail::s("wheel_left_radps", 32, 16, 0.01, -327.68, 327.67, "rad/s",
                                 "commanded left sprocket speed")),
    detail::saturating(detail::s("wheel_right_radps", 48, 16, 0.01, -327.68, 327.67, "rad/s",
                                 "commanded right sprocket speed")),
};
UGV_CAN_SIGNAL(cmd_heading_deg);
UGV_CAN_SIGNAL(cmd_speed_mps);
UGV_CAN_SIGNAL(wheel_left_radps);
UGV_CAN_SIGNAL(wheel_right_radps);
}  // namespace telemetry_command

namespace telemetry_track {
inline constexpr Signal kSignals[] = {
    detail::wrapping(detail::u("track_id", 0, 8, 1, 0, 255, "", "obstacle track id")),
    detail::saturating(detail::s("centre_x_m", 8, 20, 0.01, -5242.88, 5242.87, "m", "obstacle centre X in NF")),
    detail::saturating(detail::s("centre_y_m", 28, 20, 0.01, -5242.88, 5242.87, "m",
                                 "obstacle centre Y in NF")),
    detail::saturating(detail::u("radius_m", 48, 12, 0.001, 0, 4.095, "m", "obstacle radius")),
    detail::saturating(detail::u("hits", 60, 4, 1, 0, 15, "", "observations of the track, saturating")),
};
UGV_CAN_SIGNAL(track_id);
UGV_CAN_SIGNAL(centre_x_m);
UGV_CAN_SIGNAL(centre_y_m);
UGV_CAN_SIGNAL(radius_m);
UGV_CAN_SIGNAL(hits);
}  // namespace telemetry_track

namespace telemetry_slot {
inline constexpr Signal kSignals[] = {
    detail::u("slot", 0, 8, 1, 0, 255, "", "slot index in the master's schedule"),
    detail::saturating(detail::u("max_us", 8, 16, 1, 0, 65535, "us",
                                 "longest release since start, saturating")),
    detail::saturating(detail::u("mean_us", 24, 16, 1, 0, 65535, "us",
                                 "mean release time since start, saturating")),
    detail::wrapping(detail::u("overruns", 40, 16, 1, 0, 65535, "", "releases over budget, wraps")),
    detail::wrapping(detail::u("slips", 56, 8, 1, 0, 255, "", "late releases, wraps")),
};
UGV_CAN_SIGNAL(slot);
UGV_CAN_SIGNAL(max_us);
UGV_CAN_SIGNAL(mean_us);
UGV_CAN_SIGNAL(overruns);
UGV_CAN_SIGNAL(slips);
}  // namespace telemetry_slot

#undef UGV_CAN_SIGNAL

// ── ids ────────────────────────────────────────────────────────────────────────────
namespace id {
inline constexpr uint16_t master_heartbeat = 0x010;
inline constexpr uint16_t compass_heartbeat = 0x011;
inline constexpr uint16_t gps_lrf_heartbeat = 0x012;
inline constexpr uint16_t plant_pwm = 0x040;
inline constexpr uint16_t plant_encoders = 0x041;
inline constexpr uint16_t compass_heading = 0x100;
inline constexpr uint16_t gps_position = 0x200;
inline constexpr uint16_t gps_time = 0x201;
inline constexpr uint16_t gps_status = 0x202;
inline constexpr uint16_t gps_velocity = 0x203;
inline constexpr uint16_t scan_begin = 0x300;
inline constexpr uint16_t scan_data = 0x301;
inline constexpr uint16_t scan_end = 0x302;
inline constexpr uint16_t master_status = 0x500;
inline constexpr uint16_t compass_status = 0x501;
inline constexpr uint16_t gps_lrf_status = 0x502;
inline constexpr uint16_t telemetry_pose = 0x600;
inline constexpr uint16_t telemetry_motion = 0x601;
inline constexpr uint16_t telemetry_target = 0x602;
inline constexpr uint16_t telemetry_command = 0x603;
inline constexpr uint16_t telemetry_track = 0x604;
inline constexpr uint16_t telemetry_slot = 0x605;
}  // namespace id

// ── the map ────────────────────────────────────────────────────────────────────────
inline constexpr Message kMessages[] = {
    detail::message(id::master_heartbeat, "master_heartbeat", Node::master, kToSensors, 100, 8,
                    heartbeat::kSignals, "master liveness and clock"),
    detail::message(id::compass_heartbeat, "compass_heartbeat", Node::compass, kToMaster, 100, 8,
                    heartbeat::kSignals, "compass node liveness and clock"),
    detail::message(id::gps_lrf_heartbeat, "gps_lrf_heartbeat", Node::gps_lrf, kToMaster, 100, 8,
                    heartbeat::kSignals, "gps_lrf node liveness and clock"),
    detail::message(id::plant_pwm, "plant_pwm", Node::master, kToPlant, 20, 8, plant_pwm::kSignals,
                    "the four H-bridge duties, sent on every control release"),
    detail::message(id::plant_encoders, "plant_encoders", Node::plant, kToMaster, 10, 5,
                    plant_encoders::kSignals, "the tracks' encoder counters, latched every 10 ms"),
    detail::message(id::compass_heading, "compass_heading", Node::compass, kToMaster, 20, 7,
                    compass_heading::kSignals, "true heading from the compass (HDT, or HDG corrected)"),
    detail::message(id::gps_position, "gps_position", Node::gps_lrf, kToMaster, 50, 8,
                    gps_position::kSignals, "GGA position; pairs with the gps_time of matching fix parity"),
    detail::message(id::gps_time, "gps_time", Node::gps_lrf, kToMaster, 50, 8, gps_time::kSignals,
                    "sample time and UTC time of the fix"),
    detail::message(id::gps_status, "gps_status", Node::gps_lrf, kToMaster, 50, 8, gps_status::kSignals,
                    "GGA quality of the fix"),
    detail::message(id::gps_velocity, "gps_velocity", Node::gps_lrf, kToMaster, 50, 8,
                    gps_velocity::kSignals, "RMC speed and course, sent when RMC is valid"),
    detail::message(id::scan_begin, "scan_begin", Node::gps_lrf, kToMaster, 100, 8, scan_begin::kSignals,
                    "opens a laser scan"),
    detail::message(id::scan_data, "scan_data", Node::gps_lrf, kToMaster, 0, 8, scan_data::kSignals,
                    "ranges of the open scan; the last frame of a scan may be shorter"),
    detail::message(id::scan_end, "scan_end", Node::gps_lrf, kToMaster, 100, 7, scan_end::kSignals,
                    "closes a laser scan"),
    detail::message(id::master_status, "master_status", Node::master, kToNobody, 1000, 8,
                    node_status::kSignals, "master error counters"),
    detail::message(id::compass_status, "compass_status", Node::compass, kToMaster, 1000, 8,
                    node_status::kSignals, "compass node error counters"),
    detail::message(id::gps_lrf_status, "gps_lrf_status", Node::gps_lrf, kToMaster, 1000, 8,
                    node_status::kSignals, "gps_lrf node error counters"),
    detail::message(id::telemetry_pose, "telemetry_pose", Node::master, kToNobody, 1000, 8,
                    telemetry_pose::kSignals, "pose estimate"),
    detail::message(id::telemetry_motion, "telemetry_motion", Node::master, kToNobody, 1000, 8,
                    telemetry_motion::kSignals, "speed and turn rate of the pose estimate"),
    detail::message(id::telemetry_target, "telemetry_target", Node::master, kToNobody, 1000, 8,
                    telemetry_target::kSignals, "virtual target and guidance state"),
    detail::message(id::telemetry_command, "telemetry_command", Node::master, kToNobody, 1000, 8,
                    telemetry_command::kSignals, "commanded heading, speed and sprocket speeds"),
    detail::message(id::telemetry_track, "telemetry_track", Node::master, kToNobody, 0, 8,
                    telemetry_track::kSignals, "one obstacle track; one frame per track per report"),
    detail::message(id::telemetry_slot, "telemetry_slot", Node::master, kToNobody, 0, 8,
                    telemetry_slot::kSignals, "one slot's statistics; one frame per slot per report"),
};
inline constexpr size_t kMessageCount = sizeof(kMessages) / sizeof(kMessages[0]);

// What message() returns for an id that is not in the map: an id no frame can have
// (so CanTx refuses a frame made from it), no signals.
inline constexpr Message kUnknownMessage{0xFFFF, "unknown", Node::master, 0, 0, 0, nullptr, 0,
                                         "not in the message map"};
namespace detail {
// Not constexpr: reaching it in a constant expression is a compile error.
inline void id_not_in_message_map() {}
}  // namespace detail

// The message with this id, or nullptr.
constexpr const Message* find_message(uint16_t frame_id) {
  for (const Message& m : kMessages) {
    if (m.id == frame_id) return &m;
  }
  return nullptr;
}
// The message with this id; an id that is not in the map fails to compile where the
// id is a constant, and gives kUnknownMessage at run time.
constexpr const Message& message(uint16_t frame_id) {
  for (const Message& m : kMessages) {
    if (m.id == frame_id) return m;
  }
  detail::id_not_in_message_map();
  return kUnknownMessage;
}

// ── checks of the table itself ─────────────────────────────────────────────────────
namespace detail {
constexpr int64_t round_to_int(double x) {
  return x >= 0 ? static_cast<int64_t>(x + 0.5) : -static_cast<int64_t>(-x + 0.5);
}
constexpr double abs_of(double x) { return x < 0 ? -x : x; }
constexpr int64_t type_raw_min(const Signal& sg) {
  return sg.is_signed ? -(int64_t{1} << (sg.length - 1)) : 0;
}
constexpr int64_t type_raw_max(const Signal& sg) {
  return sg.is_signed ? (int64_t{1} << (sg.length - 1)) - 1 : (int64_t{1} << sg.length) - 1;
}
constexpr bool unchecked_range(const Signal& sg) { return sg.min == 0 && sg.max == 0; }
// min and max must be whole raw steps, so that range checks are exact integer tests.
constexpr bool whole_step(const Signal& sg, double physical) {
  const double raw = (physical - sg.offset) / sg.scale;
  return abs_of(raw - static_cast<double>(round_to_int(raw))) < 1e-6;
}
constexpr bool signal_ok(const Signal& sg, uint8_t dlc) {
  if (sg.order != ByteOrder::intel) return false;
  if (sg.length == 0 || sg.length > 63) return false;
  if (sg.start_bit + sg.length > dlc * 8) return false;
  if (!(sg.scale > 0)) return false;
  // A counter wraps over its whole width; an angle's turn begins at 0.
  if (sg.limit == Limit::wrap &&
      (sg.is_signed || sg.scale != 1 || sg.offset != 0 || sg.min != 0 || sg.max != type_raw_max(sg))) {
    return false;
  }
  if (sg.limit == Limit::cyclic && (sg.min != 0 || sg.offset != 0 || unchecked_range(sg))) return false;
  if (unchecked_range(sg)) return true;
  if (!(sg.min <= sg.max) || !whole_step(sg, sg.min) || !whole_step(sg, sg.max)) return false;
  const int64_t lo = round_to_int((sg.min - sg.offset) / sg.scale);
  const int64_t hi = round_to_int((sg.max - sg.offset) / sg.scale);
  if (lo < type_raw_min(sg) || hi > type_raw_max(sg)) return false;
  for (uint8_t v = 0; v < sg.value_count; ++v) {
    if (sg.values[v].raw < lo || sg.values[v].raw > hi) return false;
  }
  return true;
}
constexpr bool message_ok(const Message& m) {
  if (m.id > 0x7FF || m.dlc > 8 || m.signal_count == 0) return false;
  if ((m.receivers & node_bit(m.sender)) != 0) return false;
  uint64_t used = 0;
  for (uint8_t i = 0; i < m.signal_count; ++i) {
    const Signal& sg = m.signals[i];
    if (!signal_ok(sg, m.dlc)) return false;
    const uint64_t bits = ((uint64_t{1} << sg.length) - 1) << sg.start_bit;
    if ((used & bits) != 0) return false;  // overlapping signals
    used |= bits;
    for (uint8_t j = 0; j < i; ++j) {
      if (same(m.signals[j].name, sg.name)) return false;
    }
  }
  return true;
}
constexpr bool map_ok() {
  for (size_t i = 0; i < kMessageCount; ++i) {
    if (!message_ok(kMessages[i])) return false;
    if (i > 0 && kMessages[i].id <= kMessages[i - 1].id) return false;  // sorted, unique
    for (size_t j = 0; j < i; ++j) {
      if (same(kMessages[j].name, kMessages[i].name)) return false;
    }
  }
  return true;
}
}  // namespace detail

static_assert(detail::map_ok(),
              "message map: id order, dlc, signal bounds, overlaps, ranges, limits or names are wrong");

}  // namespace ugv::can
