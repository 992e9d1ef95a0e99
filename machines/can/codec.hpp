#pragma once
// Encoding a message into its frame and decoding it back, generated from the
// message map (machines/can/message_map.hpp) at compile time.
//
// Each layout of the map has a plain struct below, its fields the layout's
// signals in the map's order, named as in the map (units in the names), in
// physical units: double for a scaled signal, an integer for one whose scale is 1.
// The struct is checked against the map when it is compiled (names, order, count,
// types), and every message of the map must have one.
//
//   can::CompassHeading h{.heading_deg = 359.996, .sample_time_us = t, .source = 0};
//   can::CanFrame f = can::make_frame(can::message(can::id::compass_heading), t);
//   can::encode(h, f);    // heading raw 0: 360.00° is 0.00°
//   can::decode(f, h);    // h.heading_deg == 0.0
//
// Positions, scales and limits are constants of the templates: a signal costs a
// few constant shifts and masks of the payload word; a scaled one a
// multiplication and a rounding more. The map's tables are not read at run time
// (nor linked).
//
// encode() writes the frame's length and every byte of its payload (the id and
// time are the caller's). A signal outside its range is treated as the map's
// Limit says: saturated, wrapped, taken modulo one turn, or refused; a refused
// signal is sent as raw 0 and the status names it. NaN and infinities are
// always refused.
// decode() fills every field from the frame (bytes past its length are zero in
// every CanFrame) and says what was wrong with it: not this layout's id, not its
// length, or a raw value outside the map's range (the first such signal).
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>

#include "machines/can/can_frame.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::can {

enum class CodecResult : uint8_t {
  ok,
  clamped,       // encode: saturated at the range's limit, on purpose (Limit::saturate)
  below_min,     // encode: refused, sent as raw 0; decode: the raw value is below min
  above_max,     // encode: refused, sent as raw 0; decode: the raw value is above max
  not_finite,    // encode: NaN or infinite, refused, sent as raw 0
  wrong_id,      // decode: the frame's id is not a message of this layout
  wrong_length,  // decode: the frame's length is not the message's
};

struct CodecStatus {
  static constexpr uint8_t kNoSignal = 0xFF;
  CodecResult result = CodecResult::ok;
  uint8_t signal = kNoSignal;  // the signal's index in its layout (kSignals), if any
  constexpr bool ok() const { return result == CodecResult::ok; }
  // The frame is one of this layout's messages (decode: every field is its signal).
  constexpr bool frame_ok() const { return result != CodecResult::wrong_id && result != CodecResult::wrong_length; }
};

constexpr const char* result_name(CodecResult r) {
  constexpr const char* kNames[] = {"ok",         "clamped",  "below_min",   "above_max",
                                    "not_finite", "wrong_id", "wrong_length"};
  return kNames[static_cast<uint8_t>(r)];
}

// Inside a layout's struct: its fields in the map's order, as a tuple of
// references, and their names as written (checked against the map).
#define UGV_CAN_FIELDS(...)                                       \
  static constexpr const char* kFieldNames = #__VA_ARGS__;        \
  constexpr auto fields() { return std::tie(__VA_ARGS__); }       \
  constexpr auto fields() const { return std::tie(__VA_ARGS__); }

namespace codec {

// ── bits: the payload as one little-endian 64-bit word ──────────────────────────
// A field is a constant shift and mask of the word (a run-time bit position walks
// the field a bit at a time: 24 instructions a bit on the Cortex-M3); the word
// goes to and from the frame in two 32-bit moves.
constexpr uint64_t load(const uint8_t* data) {
  if (std::is_constant_evaluated() || std::endian::native != std::endian::little) {
    uint64_t word = 0;
    for (int i = 7; i >= 0; --i) word = (word << 8) | data[i];
    return word;
  }
  uint64_t word = 0;
  __builtin_memcpy(&word, data, sizeof word);
  return word;
}
constexpr void store(uint8_t* data, uint64_t word) {
  if (std::is_constant_evaluated() || std::endian::native != std::endian::little) {
    for (int i = 0; i < 8; ++i) data[i] = static_cast<uint8_t>(word >> (8 * i));
    return;
  }
  __builtin_memcpy(data, &word, sizeof word);
}

template <uint8_t Length>
using Raw = std::conditional_t<(Length <= 32), uint32_t, uint64_t>;
template <uint8_t Length>
inline constexpr uint64_t kLowBits = Length == 64 ? ~uint64_t{0} : (uint64_t{1} << Length) - 1;

// The low Length bits of `raw` at Start.
template <uint8_t Start, uint8_t Length, class U>
constexpr uint64_t place(U raw) {
  static_assert(Length >= 1 && Start + Length <= 64, "signal outside the frame");
  return (static_cast<uint64_t>(static_cast<Raw<Length>>(raw)) & kLowBits<Length>) << Start;
}
// The field's bits, sign-extended when Signed.
template <uint8_t Start, uint8_t Length, bool Signed>
constexpr auto take(uint64_t word) {
  using U = Raw<Length>;
  using S = std::make_signed_t<U>;
  const auto raw = static_cast<U>((word >> Start) & kLowBits<Length>);
  if constexpr (!Signed) {
    return raw;
  } else if constexpr (Length == sizeof(U) * 8) {
    return static_cast<S>(raw);
  } else {
    constexpr U kSign = U{1} << (Length - 1);
    return static_cast<S>((raw ^ kSign) - kSign);  // two's complement of Length bits
  }
}

// ── one signal ───────────────────────────────────────────────────────────────────
constexpr bool integral(const Signal& sg) { return sg.scale == 1 && sg.offset == 0; }
constexpr int64_t range_lo(const Signal& sg) {
  return detail::unchecked_range(sg) ? detail::type_raw_min(sg) : detail::round_to_int((sg.min - sg.offset) / sg.scale);
}
constexpr int64_t range_hi(const Signal& sg) {
  return detail::unchecked_range(sg) ? detail::type_raw_max(sg) : detail::round_to_int((sg.max - sg.offset) / sg.scale);
}

// Whether every value of T lies in [lo, hi] (then no check is needed).
template <class T>
constexpr bool within(int64_t lo, int64_t hi) {
  if constexpr (std::is_same_v<T, bool>) {
    return lo <= 0 && hi >= 1;
  } else {
    return std::cmp_less_equal(lo, std::numeric_limits<T>::min()) &&
           std::cmp_greater_equal(hi, std::numeric_limits<T>::max());
  }
}
// Whether T holds every raw value of the field's width (what decode() may meet).
template <class T>
constexpr bool holds(const Signal& sg) {
  if constexpr (std::is_same_v<T, bool>) {
    return !sg.is_signed && sg.length == 1;
  } else {
    return std::in_range<T>(detail::type_raw_min(sg)) && std::in_range<T>(detail::type_raw_max(sg));
  }
}
template <class T>
constexpr bool field_fits(const Signal& sg) {
  if constexpr (std::is_integral_v<T>) {
    return integral(sg) && holds<T>(sg);
  } else {
    return !integral(sg) && std::is_same_v<T, double>;
  }
}

// A raw value in [Lo, Hi] as the signal's limit says (wrapping needs no check:
// the field takes the low bits). Integer in, integer out.
template <Limit L, int64_t Lo, int64_t Hi, class T>
constexpr CodecResult bound(T& raw) {
  if constexpr (L == Limit::wrap || within<T>(Lo, Hi)) {
    return CodecResult::ok;
  } else {
    if (std::cmp_less(raw, Lo)) {
      if constexpr (L == Limit::saturate) {
        raw = static_cast<T>(Lo);
        return CodecResult::clamped;
      }
      return CodecResult::below_min;
    }
    if (std::cmp_greater(raw, Hi)) {
      if constexpr (L == Limit::saturate) {
        raw = static_cast<T>(Hi);
        return CodecResult::clamped;
      }
      return CodecResult::above_max;
    }
    return CodecResult::ok;
  }
}

// IEEE 754 binary64: the biased exponent tells NaN and infinities (2047) and
// values of 2^62 and more (too many steps for any field) with one integer test.
constexpr uint32_t exponent(double x) { return static_cast<uint32_t>(std::bit_cast<uint64_t>(x) >> 52) & 0x7FFu; }
constexpr bool negative(double x) { return (std::bit_cast<uint64_t>(x) >> 63) != 0; }
inline constexpr uint32_t kExpNotFinite = 0x7FF;
inline constexpr uint32_t kExpTooLarge = 1023 + 62;
inline constexpr uint32_t kExpInt32 = 1023 + 31;  // 2^31 and more

// The nearest whole number of steps, halves away from zero: detail::round_to_int
// to the bit (x − 0.5 is −(−x + 0.5) exactly), the sign taken from the sign bit
// (no comparison of doubles).
constexpr int64_t round_steps(double steps) { return static_cast<int64_t>(steps + (negative(steps) ? -0.5 : 0.5)); }

// A raw value and what became of it, in one word: returned in two registers (a
// struct of two would go through memory on the Cortex-M3).
using Quantised = uint64_t;
constexpr Quantised quantised(CodecResult r, int32_t raw = 0) {
  return uint64_t{static_cast<uint8_t>(r)} << 32 | static_cast<uint32_t>(raw);
}
constexpr CodecResult result_of(Quantised q) { return static_cast<CodecResult>(q >> 32); }
constexpr int32_t raw_of(Quantised q) { return static_cast<int32_t>(static_cast<uint32_t>(q)); }

// The raw value of a physical one: the nearest whole number of steps, or the
// limit it passed (below_min, above_max, with that limit as the raw value for a
// signal that saturates), or not_finite with raw 0. The signal's constants are
// arguments: one copy in an image serves every scaled signal (the map's scaled
// signals have 32-bit ranges).
constexpr Quantised quantise(double value, double steps_per_unit, int32_t lo, int32_t hi) {
  const double steps = value * steps_per_unit;
  const uint32_t e = exponent(steps);
  if (e == kExpNotFinite) return quantised(CodecResult::not_finite);
  const int64_t r = e >= kExpTooLarge ? (negative(steps) ? int64_t{lo} - 1 : int64_t{hi} + 1) : round_steps(steps);
  if (r < lo) return quantised(CodecResult::below_min, lo);
  if (r > hi) return quantised(CodecResult::above_max, hi);
  return quantised(CodecResult::ok, static_cast<int32_t>(r));
}

// An angle: rounded to the nearest step, then taken modulo one turn (turn_steps,
// from 0): 359.996° rounds to 360.00°, which is 0.00°; −90° is 270°. Beyond
// ±2^31 steps (21 million degrees in 0.01° steps) an angle is refused.
constexpr Quantised quantise_turn(double value, double steps_per_unit, int32_t turn_steps) {
  const double steps = value * steps_per_unit;
  const uint32_t e = exponent(steps);
  if (e == kExpNotFinite) return quantised(CodecResult::not_finite);
  if (e >= kExpInt32) return quantised(negative(steps) ? CodecResult::below_min : CodecResult::above_max);
  auto r = static_cast<int32_t>(round_steps(steps));
  if (r < 0 || r >= turn_steps) {
    r %= turn_steps;
    if (r < 0) r += turn_steps;
  }
  return quantised(CodecResult::ok, r);
}

template <const Signal& S>
constexpr Quantised quantise(double value) {
  constexpr double kStepsPerUnit = 1.0 / S.scale;  // 1e7, 100, 10: a product is cheaper than a quotient
  constexpr int64_t kLo = range_lo(S);
  constexpr int64_t kHi = range_hi(S);
  static_assert(std::in_range<int32_t>(kLo) && std::in_range<int32_t>(kHi), "a scaled signal beyond 32 bits");
  if constexpr (S.offset != 0) value -= S.offset;
  if constexpr (S.limit == Limit::cyclic) {
    return quantise_turn(value, kStepsPerUnit, static_cast<int32_t>(kHi + 1));  // [0, max] and one step
  } else {
    const Quantised q = quantise(value, kStepsPerUnit, static_cast<int32_t>(kLo), static_cast<int32_t>(kHi));
    if constexpr (S.limit == Limit::saturate) {
      const CodecResult r = result_of(q);
      if (r == CodecResult::below_min || r == CodecResult::above_max) return quantised(CodecResult::clamped, raw_of(q));
    }
    return q;
  }
}

template <const Signal& S, class T>
constexpr CodecResult encode_signal(T value, uint64_t& word) {
  static_assert(field_fits<T>(S), "field type does not fit its signal (double if scaled, else an integer)");
  static_assert(S.limit != Limit::cyclic || !integral(S), "a cyclic signal must be scaled (an angle in steps)");
  if constexpr (std::is_floating_point_v<T>) {
    const Quantised q = quantise<S>(value);
    const CodecResult r = result_of(q);
    // A refused value's raw is 0, a saturated one's the limit: either goes in.
    if (S.limit == Limit::saturate || r == CodecResult::ok) word |= place<S.start_bit, S.length>(raw_of(q));
    return r;
  } else {
    const CodecResult r = bound<S.limit, range_lo(S), range_hi(S)>(value);
    if (r == CodecResult::ok || r == CodecResult::clamped) word |= place<S.start_bit, S.length>(value);
    return r;
  }
}

template <const Signal& S, class T>
constexpr CodecResult decode_signal(uint64_t word, T& value) {
  static_assert(field_fits<T>(S), "field type does not fit its signal (double if scaled, else an integer)");
  const auto raw = take<S.start_bit, S.length, S.is_signed>(word);
  if constexpr (std::is_floating_point_v<T>) {
    value = S.offset == 0 ? static_cast<double>(raw) * S.scale : static_cast<double>(raw) * S.scale + S.offset;
  } else {
    value = static_cast<T>(raw);
  }
  constexpr int64_t kLo = range_lo(S);
  constexpr int64_t kHi = range_hi(S);
  if constexpr (kLo > detail::type_raw_min(S)) {
    if (std::cmp_less(raw, kLo)) return CodecResult::below_min;
  }
  if constexpr (kHi < detail::type_raw_max(S)) {
    if (std::cmp_greater(raw, kHi)) return CodecResult::above_max;
  }
  return CodecResult::ok;
}

// The first refusal, else the first clamp (inline: gone where nobody reads it).
[[gnu::always_inline]] constexpr void note(CodecStatus& status, CodecResult r, uint8_t signal) {
  if (r == CodecResult::ok) return;
  if (status.result == CodecResult::ok || (status.result == CodecResult::clamped && r != CodecResult::clamped)) {
    status = CodecStatus{r, signal};
  }
}

// ── one layout ───────────────────────────────────────────────────────────────────
template <class X>
inline constexpr size_t kSignalCount = std::extent_v<std::remove_reference_t<decltype(X::kSignals)>>;

template <class X>
constexpr bool names_match() {
  const char* p = X::kFieldNames;
  size_t k = 0;
  while (*p != '\0') {
    while (*p == ' ' || *p == ',') ++p;
    if (*p == '\0') break;
    if (k == kSignalCount<X>) return false;
    const char* name = X::kSignals[k].name;
    size_t i = 0;
    while (name[i] != '\0' && p[i] == name[i]) ++i;
    if (name[i] != '\0' || !(p[i] == ',' || p[i] == ' ' || p[i] == '\0')) return false;
    p += i;
    ++k;
  }
  return k == kSignalCount<X>;
}

// Whether message m has layout X: the same signals, by name and place. (Not by
// the address of the table: GCC cannot compare the addresses of two distinct
// arrays as a constant under the address sanitizer.)
template <class X>
constexpr bool has_layout(const Message& m) {
  if (m.signal_count != kSignalCount<X>) return false;
  for (size_t i = 0; i < kSignalCount<X>; ++i) {
    const Signal& a = m.signals[i];
    const Signal& b = X::kSignals[i];
    if (!detail::same(a.name, b.name) || a.start_bit != b.start_bit || a.length != b.length) return false;
  }
  return true;
}

// The messages whose layout X is, and their common length.
template <class X>
constexpr size_t id_count() {
  size_t n = 0;
  for (const Message& m : kMessages) n += has_layout<X>(m) ? 1 : 0;
  return n;
}
template <class X>
struct Ids {
  uint16_t id[id_count<X>()] = {};
  uint8_t dlc = 0;
  bool same_dlc = true;
  constexpr Ids() {
    size_t n = 0;
    for (const Message& m : kMessages) {
      if (!has_layout<X>(m)) continue;
      if (n != 0 && m.dlc != dlc) same_dlc = false;
      dlc = m.dlc;
      id[n++] = m.id;
    }
  }
};
template <class X>
inline constexpr Ids<X> kIds{};

template <class X, size_t... I>
constexpr bool has_id(uint16_t id, std::index_sequence<I...>) {
  return ((id == kIds<X>.id[I]) || ...);
}

template <class X>
constexpr bool layout_ok() {
  static_assert(names_match<X>(), "a layout's fields are not its signals, in the map's order and names");
  static_assert(id_count<X>() > 0, "a layout that no message of the map has");
  static_assert(kIds<X>.same_dlc, "the messages of one layout differ in length");
  return true;
}

template <class X, size_t... I>
constexpr CodecStatus encode_fields(const X& x, uint64_t& word, std::index_sequence<I...>) {
  CodecStatus status;
  const auto values = x.fields();
  (note(status, encode_signal<X::kSignals[I]>(std::get<I>(values), word), static_cast<uint8_t>(I)), ...);
  return status;
}
template <class X, size_t... I>
constexpr CodecStatus decode_fields(uint64_t word, X& x, std::index_sequence<I...>) {
  CodecStatus status;
  auto values = x.fields();
  (note(status, decode_signal<X::kSignals[I]>(word, std::get<I>(values)), static_cast<uint8_t>(I)), ...);
  return status;
}

}  // namespace codec

// An empty frame of message `m`: its id and length, all signals zero.
constexpr CanFrame make_frame(const Message& m, uint32_t time_us = 0) {
  CanFrame f;
  f.id = m.id;
  f.dlc = m.dlc;
  f.time_us = time_us;
  return f;
}

// The message's frame from x: length and payload. The id and time are the
// caller's (make_frame(), or a node's own id for the layouts of several senders).
template <class X>
constexpr CodecStatus encode(const X& x, CanFrame& f) {
  static_assert(codec::layout_ok<X>());
  f.dlc = codec::kIds<X>.dlc;
  uint64_t word = 0;  // the bits past the message's length stay 0
  const CodecStatus status = codec::encode_fields(x, word, std::make_index_sequence<codec::kSignalCount<X>>{});
  codec::store(f.data, word);
  return status;
}

// Every field of x from the frame, and the first thing wrong with it.
template <class X>
[[gnu::always_inline]] constexpr CodecStatus decode(const CanFrame& f, X& x) {
  static_assert(codec::layout_ok<X>());
  const CodecStatus status =
      codec::decode_fields(codec::load(f.data), x, std::make_index_sequence<codec::kSignalCount<X>>{});
  if (!codec::has_id<X>(f.id, std::make_index_sequence<codec::id_count<X>()>{})) return {CodecResult::wrong_id};
  if (f.dlc != codec::kIds<X>.dlc) return {CodecResult::wrong_length};
  return status;
}

// ── the layouts ──────────────────────────────────────────────────────────────────
// Counters and saturating values are 32-bit fields: the codec wraps or saturates
// them at the signal's width, as the map says.

// master_heartbeat, compass_heartbeat, gps_lrf_heartbeat
struct Heartbeat {
  static constexpr const auto& kSignals = heartbeat::kSignals;
  uint32_t node_time_us = 0;
  uint32_t uptime_s = 0;  // saturates
  uint32_t seq = 0;       // wraps
  uint8_t mode = 0;
  UGV_CAN_FIELDS(node_time_us, uptime_s, seq, mode)
};

struct PlantPwm {
  static constexpr const auto& kSignals = plant_pwm::kSignals;
  double right_forward = 0;
  double right_back = 0;
  double left_forward = 0;
  double left_back = 0;
  uint32_t seq = 0;
  UGV_CAN_FIELDS(right_forward, right_back, left_forward, left_back, seq)
};

struct PlantEncoders {
  static constexpr const auto& kSignals = plant_encoders::kSignals;
  uint32_t left_count = 0;
  uint32_t right_count = 0;
  uint32_t seq = 0;
  UGV_CAN_FIELDS(left_count, right_count, seq)
};

struct CompassHeading {
  static constexpr const auto& kSignals = compass_heading::kSignals;
  double heading_deg = 0;
  uint32_t sample_time_us = 0;
  uint8_t source = 0;
  UGV_CAN_FIELDS(heading_deg, sample_time_us, source)
};

struct GpsPosition {
  static constexpr const auto& kSignals = gps_position::kSignals;
  double latitude_deg = 0;
  uint8_t fix_parity = 0;
  double longitude_deg = 0;
  UGV_CAN_FIELDS(latitude_deg, fix_parity, longitude_deg)
};

struct GpsTime {
  static constexpr const auto& kSignals = gps_time::kSignals;
  uint32_t sample_time_us = 0;
  double utc_time_s = 0;
  uint32_t fix_seq = 0;
  UGV_CAN_FIELDS(sample_time_us, utc_time_s, fix_seq)
};

struct GpsStatus {
  static constexpr const auto& kSignals = gps_status::kSignals;
  uint8_t quality = 0;
  uint32_t satellites = 0;
  double hdop = 0;
  double diff_age_s = 0;
  double altitude_m = 0;
  uint32_t fix_seq = 0;
  UGV_CAN_FIELDS(quality, satellites, hdop, diff_age_s, altitude_m, fix_seq)
};

struct GpsVelocity {
  static constexpr const auto& kSignals = gps_velocity::kSignals;
  double speed_mps = 0;
  double course_deg = 0;
  uint32_t sample_time_us = 0;
  UGV_CAN_FIELDS(speed_mps, course_deg, sample_time_us)
};

struct ScanBegin {
  static constexpr const auto& kSignals = scan_begin::kSignals;
  uint32_t scan_id = 0;
  uint32_t start_time_us = 0;
  uint16_t first_step = 0;
  uint16_t last_step = 0;
  uint8_t cluster = 0;
  UGV_CAN_FIELDS(scan_id, start_time_us, first_step, last_step, cluster)
};

// A full data frame; machines/can/scan_codec.hpp packs the stream itself.
struct ScanData {
  static constexpr const auto& kSignals = scan_data::kSignals;
  uint32_t scan_id = 0;
  uint32_t frame_index = 0;
  uint64_t payload = 0;
  UGV_CAN_FIELDS(scan_id, frame_index, payload)
};

struct ScanEnd {
  static constexpr const auto& kSignals = scan_end::kSignals;
  uint32_t scan_id = 0;
  uint16_t count = 0;
  uint32_t crc32 = 0;
  UGV_CAN_FIELDS(scan_id, count, crc32)
};

// master_status, compass_status, gps_lrf_status
struct NodeStatus {
  static constexpr const auto& kSignals = node_status::kSignals;
  uint32_t input_errors = 0;
  uint32_t can_tx_dropped = 0;
  uint32_t can_rx_lost = 0;
  uint32_t slot_overruns = 0;
  UGV_CAN_FIELDS(input_errors, can_tx_dropped, can_rx_lost, slot_overruns)
};

struct TelemetryPose {
  static constexpr const auto& kSignals = telemetry_pose::kSignals;
  double x_m = 0;
  double y_m = 0;
  double heading_deg = 0;
  UGV_CAN_FIELDS(x_m, y_m, heading_deg)
};

struct TelemetryMotion {
  static constexpr const auto& kSignals = telemetry_motion::kSignals;
  double speed_mps = 0;
  double yaw_rate_dps = 0;
  uint32_t pose_time_us = 0;
  UGV_CAN_FIELDS(speed_mps, yaw_rate_dps, pose_time_us)
};

struct TelemetryTarget {
  static constexpr const auto& kSignals = telemetry_target::kSignals;
  double vt_x_m = 0;
  double vt_y_m = 0;
  uint8_t waypoint_index = 0;
  bool stop = false;
  bool vt_waiting = false;
  uint8_t guidance_mode = 0;
  UGV_CAN_FIELDS(vt_x_m, vt_y_m, waypoint_index, stop, vt_waiting, guidance_mode)
};

struct TelemetryCommand {
  static constexpr const auto& kSignals = telemetry_command::kSignals;
  double cmd_heading_deg = 0;
  double cmd_speed_mps = 0;
  double wheel_left_radps = 0;
  double wheel_right_radps = 0;
  UGV_CAN_FIELDS(cmd_heading_deg, cmd_speed_mps, wheel_left_radps, wheel_right_radps)
};

struct TelemetryTrack {
  static constexpr const auto& kSignals = telemetry_track::kSignals;
  uint32_t track_id = 0;
  double centre_x_m = 0;
  double centre_y_m = 0;
  double radius_m = 0;
  uint32_t hits = 0;
  UGV_CAN_FIELDS(track_id, centre_x_m, centre_y_m, radius_m, hits)
};

struct TelemetrySlot {
  static constexpr const auto& kSignals = telemetry_slot::kSignals;
  uint8_t slot = 0;
  uint32_t max_us = 0;
  uint32_t mean_us = 0;
  uint32_t overruns = 0;
  uint32_t slips = 0;
  UGV_CAN_FIELDS(slot, max_us, mean_us, overruns, slips)
};

// Every layout, for code that goes through all of them (the codec's tests).
template <class... X>
struct LayoutList {
  template <class F>
  static constexpr void for_each(F&& f) {
    (f.template operator()<X>(), ...);
  }
  static constexpr bool covers(const Message& m) { return (codec::has_layout<X>(m) || ...); }
};
using Layouts = LayoutList<Heartbeat, PlantPwm, PlantEncoders, CompassHeading, GpsPosition, GpsTime, GpsStatus,
                           GpsVelocity, ScanBegin, ScanData, ScanEnd, NodeStatus, TelemetryPose, TelemetryMotion,
                           TelemetryTarget, TelemetryCommand, TelemetryTrack, TelemetrySlot>;

namespace codec {
constexpr bool every_message_has_a_layout() {
  for (const Message& m : kMessages) {
    if (!Layouts::covers(m)) return false;
  }
  return true;
}
static_assert(every_message_has_a_layout(), "a message of the map has no layout struct in codec.hpp");
}  // namespace codec

}  // namespace ugv::can
