// The codec generated from the message map (machines/can/codec.hpp). The
// round trips go through every message of the map and every signal of it, at
// its range's limits, one step beyond each, the raw width's edges, half steps,
// NaN and infinities; the bits are read back with the bit-by-bit reference
// (signal_codec.hpp's get_bits/put_bits), so the generated shifts and masks are
// checked against an independent walk. A new message of the map is covered here
// as soon as codec.hpp has its struct (which it must have to compile).
#include "machines/can/codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

using namespace ugv::can;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class X, size_t I>
using FieldType = std::remove_cvref_t<decltype(std::get<I>(std::declval<X&>().fields()))>;

std::string where(const Message& m, const Signal& sg, const std::string& what) {
  return std::string(m.name) + "." + sg.name + " " + what;
}

// A value inside every signal's range, different from signal to signal, so that
// a signal written over its neighbour's bits shows.
template <class X, size_t... I>
X middle(std::index_sequence<I...>) {
  X x;
  auto fields = x.fields();
  (
      [&] {
        const Signal& sg = X::kSignals[I];
        const int64_t lo = codec::range_lo(sg);
        const int64_t hi = codec::range_hi(sg);
        const int64_t raw = lo + (hi - lo) / 3 + static_cast<int64_t>(I % 2);
        using T = FieldType<X, I>;
        if constexpr (std::is_floating_point_v<T>) {
          std::get<I>(fields) = static_cast<double>(raw) * sg.scale;
        } else {
          std::get<I>(fields) = static_cast<T>(raw);
        }
      }(),
      ...);
  return x;
}
template <class X>
X middle() {
  return middle<X>(std::make_index_sequence<codec::kSignalCount<X>>{});
}

int64_t wrapped(const Signal& sg, int64_t v) {
  const int64_t n = int64_t{1} << sg.length;
  return ((v % n) + n) % n;
}

struct Expected {
  CodecResult result;
  int64_t raw;  // what the field carries afterwards (0 when refused)
};

// What the map says becomes of a value of `steps` whole steps.
Expected expected_for(const Signal& sg, int64_t steps) {
  const int64_t lo = codec::range_lo(sg);
  const int64_t hi = codec::range_hi(sg);
  if (sg.limit == Limit::cyclic) {
    const int64_t turn = hi + 1;
    return {CodecResult::ok, ((steps % turn) + turn) % turn};
  }
  if (steps >= lo && steps <= hi) return {CodecResult::ok, steps};
  switch (sg.limit) {
    case Limit::saturate:
      return {CodecResult::clamped, steps < lo ? lo : hi};
    case Limit::wrap:
      return {CodecResult::ok, wrapped(sg, steps)};
    default:
      return {steps < lo ? CodecResult::below_min : CodecResult::above_max, 0};
  }
}

// The decode status of a frame that carries raw value `raw` in signal sg and
// middle values elsewhere.
CodecResult decoded_result(const Signal& sg, int64_t raw) {
  if (raw < codec::range_lo(sg)) return CodecResult::below_min;
  if (raw > codec::range_hi(sg)) return CodecResult::above_max;
  return CodecResult::ok;
}

// Every other signal's bits as in the reference frame.
void expect_others_kept(const Message& m, const CanFrame& f, const CanFrame& ref, uint8_t except,
                        const std::string& what) {
  for (uint8_t j = 0; j < m.signal_count; ++j) {
    if (j == except) continue;
    const Signal& o = m.signals[j];
    EXPECT_EQ(get_bits(f.data, o.start_bit, o.length), get_bits(ref.data, o.start_bit, o.length))
        << where(m, m.signals[except], what) << " changed " << o.name;
  }
}

// Encodes x with field I set to `value`, and checks the frame's bits and the
// decoded struct against `e`.
template <class X, size_t I, class T>
void check_case(const Message& m, T value, Expected e, const std::string& what) {
  const Signal& sg = X::kSignals[I];
  const X mid = middle<X>();
  CanFrame ref = make_frame(m);
  ASSERT_TRUE(encode(mid, ref).ok()) << m.name << ": the middle values are in range";
  X x = mid;
  std::get<I>(x.fields()) = value;
  CanFrame f = make_frame(m);
  f.data[0] = 0xA5;  // encode() writes the whole payload
  const CodecStatus st = encode(x, f);
  EXPECT_EQ(result_name(st.result), std::string(result_name(e.result))) << where(m, sg, what);
  if (!st.ok()) {
    EXPECT_EQ(st.signal, I) << where(m, sg, what);
  }
  EXPECT_EQ(f.dlc, m.dlc);
  EXPECT_EQ(unpack_raw(f, sg), e.raw) << where(m, sg, what);
  expect_others_kept(m, f, ref, static_cast<uint8_t>(I), what);

  X y;
  const CodecStatus ds = decode(f, y);
  const CodecResult want = decoded_result(sg, e.raw);
  EXPECT_EQ(result_name(ds.result), std::string(result_name(want))) << where(m, sg, what) << " decoded";
  if (want != CodecResult::ok) {
    EXPECT_EQ(ds.signal, I) << where(m, sg, what);
  }
  const auto got = std::get<I>(y.fields());
  if constexpr (std::is_floating_point_v<T>) {
    EXPECT_EQ(got, static_cast<double>(e.raw) * sg.scale) << where(m, sg, what);
  } else {
    EXPECT_EQ(static_cast<int64_t>(got), e.raw) << where(m, sg, what);
  }
  // The other fields come back as they went in.
  const X back = [&] {
    X z = y;
    std::get<I>(z.fields()) = std::get<I>(mid.fields());
    return z;
  }();
  CanFrame again = make_frame(m);
  encode(back, again);
  for (uint8_t b = 0; b < 8; ++b) EXPECT_EQ(again.data[b], ref.data[b]) << where(m, sg, what) << " byte " << int{b};
}

template <class X, size_t I>
void check_signal(const Message& m) {
  const Signal& sg = X::kSignals[I];
  using T = FieldType<X, I>;
  const int64_t lo = codec::range_lo(sg);
  const int64_t hi = codec::range_hi(sg);
  const int64_t wmin = detail::type_raw_min(sg);
  const int64_t wmax = detail::type_raw_max(sg);
  const std::vector<std::pair<int64_t, const char*>> raws = {
      {lo, "min"},           {hi, "max"},          {(lo + hi) / 2, "middle"}, {lo - 1, "one step below min"},
      {hi + 1, "one step above max"}, {wmin, "raw width's lowest"}, {wmax, "raw width's highest"},
      {wmin - 1, "below the raw width"}, {wmax + 1, "above the raw width"}};
  if constexpr (std::is_floating_point_v<T>) {
    for (const auto& [raw, what] : raws) {
      check_case<X, I>(m, static_cast<double>(raw) * sg.scale, expected_for(sg, raw), what);
    }
    // Rounding to the nearest step, near the limits.
    check_case<X, I>(m, (static_cast<double>(hi) + 0.4) * sg.scale, expected_for(sg, hi), "max + 0.4 step");
    check_case<X, I>(m, (static_cast<double>(hi) + 0.6) * sg.scale, expected_for(sg, hi + 1), "max + 0.6 step");
    check_case<X, I>(m, (static_cast<double>(lo) - 0.4) * sg.scale, expected_for(sg, lo), "min - 0.4 step");
    check_case<X, I>(m, (static_cast<double>(lo) - 0.6) * sg.scale, expected_for(sg, lo - 1), "min - 0.6 step");
    const Expected refused_nan{CodecResult::not_finite, 0};
    check_case<X, I>(m, kNaN, refused_nan, "NaN");
    check_case<X, I>(m, kInf, refused_nan, "+inf");
    check_case<X, I>(m, -kInf, refused_nan, "-inf");
    // Far beyond any field: an angle of more than 2^31 steps is refused, anything
    // else is beyond its range.
    const Expected huge_hi =
        sg.limit == Limit::cyclic ? Expected{CodecResult::above_max, 0} : expected_for(sg, int64_t{1} << 62);
    const Expected huge_lo =
        sg.limit == Limit::cyclic ? Expected{CodecResult::below_min, 0} : expected_for(sg, -(int64_t{1} << 62));
    check_case<X, I>(m, 1e300, huge_hi, "1e300");
    check_case<X, I>(m, -1e300, huge_lo, "-1e300");
  } else {
    for (const auto& [raw, what] : raws) {
      if constexpr (std::is_same_v<T, bool>) {
        if (raw < 0 || raw > 1) continue;
      } else if (!std::in_range<T>(raw)) {
        continue;
      }
      check_case<X, I>(m, static_cast<T>(raw), expected_for(sg, raw), what);
    }
    if constexpr (!std::is_same_v<T, bool>) {
      constexpr T kTop = std::numeric_limits<T>::max();
      const int64_t top = std::in_range<int64_t>(kTop) ? static_cast<int64_t>(kTop) : INT64_MAX;  // beyond either way
      check_case<X, I>(m, kTop, expected_for(sg, top), "the field type's highest");
    }
  }
  // decode() of every raw value at the width's edges, put there bit by bit.
  for (const int64_t raw : {wmin, wmax}) {
    CanFrame f = make_frame(m);
    encode(middle<X>(), f);
    put_bits(f.data, sg.start_bit, sg.length, static_cast<uint64_t>(raw));
    X y;
    const CodecStatus ds = decode(f, y);
    EXPECT_EQ(result_name(ds.result), std::string(result_name(decoded_result(sg, raw)))) << where(m, sg, "decode edge");
    const auto got = std::get<I>(y.fields());
    if constexpr (std::is_floating_point_v<T>) {
      EXPECT_EQ(got, static_cast<double>(raw) * sg.scale) << where(m, sg, "decode edge");
    } else {
      EXPECT_EQ(static_cast<int64_t>(got), raw) << where(m, sg, "decode edge");
    }
  }
}

// decode() agrees with the bit-by-bit reference on frames of random bits.
template <class X, size_t... I>
void check_random_frames(const Message& m, std::index_sequence<I...>) {
  uint64_t s = 0x9E3779B97F4A7C15ull ^ m.id;
  for (int k = 0; k < 500; ++k) {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    CanFrame f = make_frame(m);
    for (uint8_t b = 0; b < m.dlc; ++b) f.data[b] = static_cast<uint8_t>(s >> (8 * b));
    X y;
    decode(f, y);
    (
        [&] {
          const Signal& sg = X::kSignals[I];
          const auto got = std::get<I>(y.fields());
          if constexpr (std::is_floating_point_v<FieldType<X, I>>) {
            EXPECT_EQ(got, unpack(f, sg)) << where(m, sg, "random frame");
          } else {
            EXPECT_EQ(static_cast<int64_t>(got), unpack_raw(f, sg)) << where(m, sg, "random frame");
          }
        }(),
        ...);
  }
}

template <class X, size_t... I>
void check_message(const Message& m, std::index_sequence<I...> seq) {
  (check_signal<X, I>(m), ...);
  check_random_frames<X>(m, seq);
  // Not this message's length: every field is still filled, and the status says so.
  CanFrame f = make_frame(m);
  encode(middle<X>(), f);
  f.dlc = static_cast<uint8_t>(m.dlc - 1);
  X y;
  EXPECT_TRUE(decode(f, y).result == CodecResult::wrong_length) << m.name;
  EXPECT_FALSE(decode(f, y).frame_ok());
}

// The layout of message m, found by its signal table.
template <class F>
bool with_layout(const Message& m, F&& f) {
  bool found = false;
  Layouts::for_each([&]<class X>() {
    if (m.signals == X::kSignals) {
      found = true;
      f.template operator()<X>();
    }
  });
  return found;
}

}  // namespace

TEST(CanCodec, EveryMessageRoundTripsAtItsLimits) {
  size_t checked = 0;
  for (const Message& m : kMessages) {
    SCOPED_TRACE(m.name);
    EXPECT_TRUE(with_layout(m, [&]<class X>() {
      check_message<X>(m, std::make_index_sequence<codec::kSignalCount<X>>{});
      ++checked;
    })) << m.name << " has no layout";
  }
  EXPECT_EQ(checked, kMessageCount);
}

TEST(CanCodec, DecodeTellsAFrameOfAnotherMessage) {
  CanFrame f = make_frame(message(id::gps_status));
  CompassHeading h;
  EXPECT_TRUE(decode(f, h).result == CodecResult::wrong_id);
  EXPECT_FALSE(decode(f, h).frame_ok());
  // One layout, three messages: any of their ids will do.
  for (const uint16_t hb_id : {id::master_heartbeat, id::compass_heartbeat, id::gps_lrf_heartbeat}) {
    CanFrame b;
    b.id = hb_id;
    EXPECT_TRUE(encode(Heartbeat{.node_time_us = 7, .mode = 1}, b).ok());
    EXPECT_EQ(b.dlc, 8);
    Heartbeat back;
    EXPECT_TRUE(decode(b, back).ok());
    EXPECT_EQ(back.node_time_us, 7u);
  }
}

// Hand-worked bytes (Intel layout: bit k of a frame is bit k%8 of byte k/8):
// heading 123.45° → raw 12345 = 0x3039 in bits 0–15; sample time 0x12345678 in
// bits 16–47; source 1 in bits 48–49.
TEST(CanCodec, CompassHeadingBytes) {
  CanFrame f = make_frame(message(id::compass_heading));
  EXPECT_TRUE(encode(CompassHeading{.heading_deg = 123.45, .sample_time_us = 0x12345678, .source = 1}, f).ok());
  const uint8_t expected[8] = {0x39, 0x30, 0x78, 0x56, 0x34, 0x12, 0x01, 0x00};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[i], expected[i]) << i;
  CompassHeading h;
  EXPECT_TRUE(decode(f, h).ok());
  EXPECT_NEAR(h.heading_deg, 123.45, 1e-9);
  EXPECT_EQ(h.sample_time_us, 0x12345678u);
  EXPECT_EQ(h.source, 1);
}

// What the senders did by hand before the codec, kept bit for bit.
TEST(CanCodec, TheSendersLimits) {
  CanFrame f = make_frame(message(id::compass_heading));
  const auto heading_raw = [&](double deg) {
    const CodecStatus st = encode(CompassHeading{.heading_deg = deg}, f);
    EXPECT_TRUE(st.ok()) << deg;
    return unpack_raw(f, compass_heading::heading_deg);
  };
  EXPECT_EQ(heading_raw(359.994), 35999);
  EXPECT_EQ(heading_raw(359.996), 0);  // rounds to 360.00°: 0.00°
  EXPECT_EQ(heading_raw(360.0), 0);
  EXPECT_EQ(heading_raw(-90.0), 27000);
  EXPECT_EQ(heading_raw(725.5), 550);
  EXPECT_EQ(heading_raw(-0.004), 0);

  CanFrame hb = make_frame(message(id::compass_heartbeat));
  EXPECT_TRUE(encode(Heartbeat{.node_time_us = 1, .uptime_s = 70000, .seq = 257, .mode = 1}, hb).result ==
              CodecResult::clamped);
  EXPECT_EQ(unpack_raw(hb, heartbeat::uptime_s), 65535);  // saturates
  EXPECT_EQ(unpack_raw(hb, heartbeat::seq), 1);           // wraps
  CanFrame st = make_frame(message(id::gps_lrf_status));
  EXPECT_TRUE(encode(NodeStatus{.input_errors = 65537, .slot_overruns = 0xFFFFFFFFu}, st).ok());
  EXPECT_EQ(unpack_raw(st, node_status::input_errors), 1);  // counters wrap at 16 bits
  EXPECT_EQ(unpack_raw(st, node_status::slot_overruns), 0xFFFF);

  // A GGA quality beyond the map's is refused: sent as 0, "invalid".
  CanFrame gs = make_frame(message(id::gps_status));
  const CodecStatus q = encode(GpsStatus{.quality = 9, .satellites = 70, .hdop = 200.0}, gs);
  EXPECT_TRUE(q.result == CodecResult::above_max);
  EXPECT_EQ(q.signal, 0);
  EXPECT_EQ(unpack_raw(gs, gps_status::quality), 0);
  EXPECT_EQ(unpack_raw(gs, gps_status::satellites), 63);
  EXPECT_EQ(unpack_raw(gs, gps_status::hdop), 16383);

  // A NaN duty is sent as 0 (off), an infinite one too; a wild one saturates.
  CanFrame p = make_frame(message(id::plant_pwm));
  const CodecStatus d = encode(PlantPwm{.right_forward = kNaN, .right_back = kInf, .left_forward = 2.0}, p);
  EXPECT_TRUE(d.result == CodecResult::not_finite);
  EXPECT_EQ(d.signal, 0);
  EXPECT_EQ(unpack_raw(p, plant_pwm::right_forward), 0);
  EXPECT_EQ(unpack_raw(p, plant_pwm::right_back), 0);
  EXPECT_EQ(unpack_raw(p, plant_pwm::left_forward), 10000);

  // Telemetry: hits saturate at 15, the track id wraps at 8 bits.
  CanFrame t = make_frame(message(id::telemetry_track));
  EXPECT_TRUE(encode(TelemetryTrack{.track_id = 0x1FF, .radius_m = 1.0, .hits = 200}, t).result ==
              CodecResult::clamped);
  EXPECT_EQ(unpack_raw(t, telemetry_track::track_id), 0xFF);
  EXPECT_EQ(unpack_raw(t, telemetry_track::hits), 15);
}

// The quantisation multiplies by the whole number of steps per unit; the scales
// of the map are reciprocals of whole numbers, so it is exact there.
TEST(CanCodec, StepsPerUnitAreWholeNumbers) {
  for (const Message& m : kMessages) {
    for (uint8_t i = 0; i < m.signal_count; ++i) {
      const double per_unit = 1.0 / m.signals[i].scale;
      EXPECT_EQ(per_unit, std::round(per_unit)) << m.name << "." << m.signals[i].name;
    }
  }
  // One turn of the cyclic signals is 360°.
  EXPECT_EQ(static_cast<double>(codec::range_hi(compass_heading::heading_deg) + 1) * compass_heading::heading_deg.scale,
            360.0);
}
