#pragma once
// One signal of the message map at a time, its position and range read from the
// Signal at run time and its bits walked one by one. Frames are encoded and
// decoded whole with machines/can/codec.hpp, generated from the map at compile
// time; this slower, independent walk is what the codec's tests read its frames
// back with, and what tests build odd frames with.
//
// Raw functions work on integers only; the physical ones scale (dividing by the
// step), round to the nearest step and check the range of the message map. A
// value that does not fit is refused and the frame is left as it was;
// pack_saturated() clips on purpose and says so.
#include <cstdint>

#include "machines/can/can_frame.hpp"
#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::can {

enum class PackStatus : uint8_t {
  ok,
  clamped,     // pack_saturated(): the value was outside the range and was clipped
  below_min,   // refused: quantised value below the signal's min (or its raw range)
  above_max,   // refused: above max
  not_finite,  // refused: NaN or infinite
};

// Intel (little-endian) bit field: bit k of the frame is bit k%8 of byte k/8.
constexpr void put_bits(uint8_t* data, uint8_t start_bit, uint8_t length, uint64_t raw) {
  for (uint8_t i = 0; i < length; ++i) {
    const uint8_t bit = static_cast<uint8_t>(start_bit + i);
    const uint8_t mask = static_cast<uint8_t>(1u << (bit & 7u));
    if (((raw >> i) & 1u) != 0) {
      data[bit >> 3] = static_cast<uint8_t>(data[bit >> 3] | mask);
    } else {
      data[bit >> 3] = static_cast<uint8_t>(data[bit >> 3] & ~mask);
    }
  }
}

constexpr uint64_t get_bits(const uint8_t* data, uint8_t start_bit, uint8_t length) {
  uint64_t raw = 0;
  for (uint8_t i = 0; i < length; ++i) {
    const uint8_t bit = static_cast<uint8_t>(start_bit + i);
    if (((data[bit >> 3] >> (bit & 7u)) & 1u) != 0) raw |= uint64_t{1} << i;
  }
  return raw;
}

// The raw limits pack() enforces: the map's [min, max] in steps, or the field's width.
constexpr int64_t raw_min(const Signal& sg) {
  return detail::unchecked_range(sg) ? detail::type_raw_min(sg)
                                     : detail::round_to_int((sg.min - sg.offset) / sg.scale);
}
constexpr int64_t raw_max(const Signal& sg) {
  return detail::unchecked_range(sg) ? detail::type_raw_max(sg)
                                     : detail::round_to_int((sg.max - sg.offset) / sg.scale);
}

constexpr PackStatus pack_raw(CanFrame& f, const Signal& sg, int64_t raw) {
  if (raw < raw_min(sg)) return PackStatus::below_min;
  if (raw > raw_max(sg)) return PackStatus::above_max;
  put_bits(f.data, sg.start_bit, sg.length, static_cast<uint64_t>(raw));
  return PackStatus::ok;
}

// Sign-extended for signed signals.
constexpr int64_t unpack_raw(const CanFrame& f, const Signal& sg) {
  const uint64_t raw = get_bits(f.data, sg.start_bit, sg.length);
  if (sg.is_signed && ((raw >> (sg.length - 1)) & 1u) != 0) {
    return static_cast<int64_t>(raw | (~uint64_t{0} << sg.length));
  }
  return static_cast<int64_t>(raw);
}

// The raw value nearest to a physical value (halves away from zero).
constexpr PackStatus quantise(const Signal& sg, double value, int64_t& raw) {
  if (!(value - value == 0.0)) return PackStatus::not_finite;  // NaN or infinite
  const double steps = (value - sg.offset) / sg.scale;
  // Beyond ±2^62 steps nothing fits any field; refuse before the integer conversion.
  if (steps >= 4.6e18) return PackStatus::above_max;
  if (steps <= -4.6e18) return PackStatus::below_min;
  raw = detail::round_to_int(steps);
  return PackStatus::ok;
}

constexpr PackStatus pack(CanFrame& f, const Signal& sg, double value) {
  int64_t raw = 0;
  const PackStatus q = quantise(sg, value, raw);
  if (q != PackStatus::ok) return q;
  return pack_raw(f, sg, raw);
}

constexpr PackStatus pack_saturated(CanFrame& f, const Signal& sg, double value) {
  int64_t raw = 0;
  PackStatus q = quantise(sg, value, raw);
  if (q == PackStatus::not_finite) return q;
  const bool low = q == PackStatus::below_min || (q == PackStatus::ok && raw < raw_min(sg));
  const bool high = q == PackStatus::above_max || (q == PackStatus::ok && raw > raw_max(sg));
  if (low) raw = raw_min(sg);
  if (high) raw = raw_max(sg);
  pack_raw(f, sg, raw);
  return low || high ? PackStatus::clamped : PackStatus::ok;
}

// For angles: the value is taken modulo `period` (360 for degrees) before
// quantising, and a value that rounds up to the full period is sent as 0 — so
// 359.996° goes out as 0.00°, not refused as above 359.99°.
constexpr PackStatus pack_cyclic(CanFrame& f, const Signal& sg, double value, double period) {
  if (!(value - value == 0.0) || !(period > 0)) return PackStatus::not_finite;
  if (value >= period || value < 0) {
    const double turns = value / period;
    if (turns > 4.6e18 || turns < -4.6e18) return PackStatus::not_finite;
    int64_t whole = static_cast<int64_t>(turns);
    if (static_cast<double>(whole) > turns) --whole;  // floor
    value -= static_cast<double>(whole) * period;
  }
  int64_t raw = 0;
  const PackStatus q = quantise(sg, value, raw);
  if (q != PackStatus::ok) return q;
  if (raw >= detail::round_to_int(period / sg.scale)) raw = 0;
  return pack_raw(f, sg, raw);
}

constexpr double physical(const Signal& sg, int64_t raw) {
  return static_cast<double>(raw) * sg.scale + sg.offset;
}
constexpr double unpack(const CanFrame& f, const Signal& sg) { return physical(sg, unpack_raw(f, sg)); }

}  // namespace ugv::can
