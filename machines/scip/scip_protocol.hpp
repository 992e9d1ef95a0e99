#pragma once
// Hokuyo URG-04LX serial protocol (SCIP 2.0, and the SCIP 1.1 replies of older
// firmware): the constants, the sum rule, the character encodings, the step
// geometry, the host-to-sensor command lines and the meaning of status codes.
// machines/scip/README.md explains each with a worked example.
#include <cstddef>
#include <cstdint>
#include "msg/units.hpp"

namespace ugv::scip {

// --- Encoding -------------------------------------------------------------
// Every encoded character carries 6 bits plus 0x30, so it lies in 0x30..0x6F.
inline constexpr uint8_t kCharOffset = 0x30;
inline constexpr uint8_t kCharMask = 0x3F;
// A data block carries at most this many characters before its sum and LF.
inline constexpr uint8_t kMaxBlockChars = 64;
// String characters a command may carry after ';' (and its echo repeats).
inline constexpr uint8_t kMaxStringChars = 16;

// The SCIP 2.0 sum of a line: the byte sum of everything before the sum
// character (for VV/PP/II lines: everything before the last ';'), its low
// 6 bits, plus 0x30.
constexpr uint8_t sum_char(const uint8_t* p, size_t n) {
  uint32_t sum = 0;
  for (size_t i = 0; i < n; ++i) sum += p[i];
  return static_cast<uint8_t>((sum & kCharMask) + kCharOffset);
}

// Decodes `width` characters (2, 3 or 4); false if one lies outside 0x30..0x6F.
constexpr bool decode(const uint8_t* p, uint8_t width, uint32_t& value) {
  uint32_t v = 0;
  for (uint8_t i = 0; i < width; ++i) {
    const uint32_t d = static_cast<uint32_t>(p[i]) - kCharOffset;
    if (d > kCharMask) return false;
    v = (v << 6) | d;
  }
  value = v;
  return true;
}

// Encodes the low 6·width bits of `value` (used for command lines and
// simulated sensors; the tests build their captures with their own encoder).
constexpr void encode(uint32_t value, uint8_t width, uint8_t* out) {
  for (uint8_t i = 0; i < width; ++i) {
    const uint8_t shift = static_cast<uint8_t>(6 * (width - 1 - i));
    out[i] = static_cast<uint8_t>(((value >> shift) & kCharMask) + kCharOffset);
  }
}

// --- Geometry (URG-04LX) --------------------------------------------------
inline constexpr uint16_t kStepsPerRevolution = 1024;
inline constexpr uint16_t kFrontStep = 384;
inline constexpr uint16_t kFirstMeasurableStep = 44;
inline constexpr uint16_t kLastMeasurableStep = 725;
inline constexpr uint16_t kMaxStep = 768;  // steps 0..768 may be requested
inline constexpr uint16_t kMaxReturns = kMaxStep + 1;
inline constexpr uint32_t kRevolution_us = 100000;  // 600 rpm
// Below this a range value is one of the sensor's error codes, not a distance.
inline constexpr uint16_t kMinRange_mm = 20;
inline constexpr uint32_t kTimestampMask = 0xFFFFFF;  // the sensor's 24-bit ms timer

// One step: 2π/1024 rad (0.3516°).
inline constexpr float kStepAngle_rad = static_cast<float>(msg::kTwoPi / kStepsPerRevolution);

// Bearing of a step in the body frame (docs/design.md §4: positive to the right).
// The sensor counts steps counter-clockwise seen from above, so steps above the
// front step look left and get a negative bearing.
constexpr float bearing_rad(uint16_t step) {
  return static_cast<float>(kFrontStep - static_cast<int32_t>(step)) * kStepAngle_rad;
}

// Time from the scan's timestamp (taken at step 0) to the measurement of `step`.
constexpr uint32_t step_offset_us(uint16_t step) {
  return static_cast<uint32_t>(step) * kRevolution_us / kStepsPerRevolution;
}

// Number of values in a reply for steps first..last merged in clusters of
// `cluster` adjacent steps (0 means 1); 0 if the range is not a valid one.
constexpr uint16_t returns_for(uint16_t first, uint16_t last, uint8_t cluster) {
  if (first > last || last > kMaxStep) return 0;
  const uint16_t c = cluster == 0 ? 1 : cluster;
  return static_cast<uint16_t>((last - first) / c + 1);
}

// --- Commands and replies -------------------------------------------------
enum class Command : uint8_t {
  None,
  MD,      // continuous scans, 3-character ranges
  MS,      // continuous scans, 2-character ranges (SCIP 2.0, and SCIP 1.1 firmware)
  GD,      // latest scan, 3-character ranges
  GS,      // latest scan, 2-character ranges
  BM,      // laser on
  QT,      // laser off, stop MD/MS
  RS,      // reset settings, laser off, stop MD/MS
  Scip20,  // "SCIP2.0": switch a SCIP 1.1 sensor to SCIP 2.0
  VV,      // version lines
  PP,      // parameter lines
  II,      // status lines
  G,       // SCIP 1.1 latest scan, 2-character ranges, no sums
  SS,      // "SSbbbbbb": bit rate of the RS-232 line (6 digits, bit/s)
};
const char* command_name(Command c);
// 3 for MD/GD, 2 for MS/GS/G, 0 for commands without ranges.
uint8_t range_width(Command c);

enum class Protocol : uint8_t {
  Scip20,  // status "ss" + sum; every line of data carries a sum
  Scip11,  // status of one character, no sums anywhere
};

// A reply's status: "00", "99", "0E"… (SCIP 2.0) or "0" (SCIP 1.1), NUL-terminated.
struct Status {
  char code[3] = {0, 0, 0};
  bool is(const char* s) const {
    for (int i = 0; i < 3; ++i) {
      if (code[i] != s[i]) return false;
      if (s[i] == '\0') return true;
    }
    return true;
  }
};

// Whether `status` reports success for a reply to `command`; `data` is true for
// the replies that carry a scan (MD/MS data replies are "99", all others "00";
// BM also "02", laser already on; SS also "03", already at that rate).
bool status_ok(Command command, Protocol protocol, const Status& status, bool data);

// --- Bit rates (SS) ----------------------------------------------------------
// The RS-232 bit rates of the URG-04LX (C-42-03320B §8.7 lists 38400 as well,
// for other models; the URG-04LX's own specification does not have it).
inline constexpr uint32_t kBitrates[] = {19200, 57600, 115200, 250000, 500000, 750000};
inline constexpr uint8_t kBitrateCount = sizeof kBitrates / sizeof kBitrates[0];
// The rate after power-on and after RS (the sensor's shipping default).
inline constexpr uint32_t kPowerOnBitrate = 115200;
constexpr bool is_bitrate(uint32_t bitrate) {
  for (uint32_t r : kBitrates) {
    if (r == bitrate) return true;
  }
  return false;
}

// Host-to-sensor command lines, LF-terminated (no string characters). Return
// the length written, 0 if the arguments are out of range or `cap` is too small.
struct ScanRequest {
  Command command = Command::MD;  // MD, MS, GD or GS
  uint16_t first_step = kFirstMeasurableStep;
  uint16_t last_step = kLastMeasurableStep;
  uint8_t cluster = 1;        // 0..99 adjacent steps merged into one value
  uint8_t scan_interval = 0;  // MD/MS: 0..9 scans skipped between two sent
  uint8_t scans = 0;          // MD/MS: 0..99, 0 = until QT/RS
};
inline constexpr size_t kMaxCommandLine = 16;  // "MD0044072501000\n"
size_t format_request(const ScanRequest& request, uint8_t* out, size_t cap);
// BM, QT, RS, Scip20, VV, PP, II.
size_t format_command(Command command, uint8_t* out, size_t cap);
// "SSbbbbbb\n" for a rate of kBitrates.
size_t format_bitrate(uint32_t bitrate, uint8_t* out, size_t cap);

}  // namespace ugv::scip
