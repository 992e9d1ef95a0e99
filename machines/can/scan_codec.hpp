#pragma once
// How a laser scan travels over CAN (the frames are in message_map.hpp):
//
//   scan_begin   scan_id, start_time_us, first_step, last_step, cluster
//   scan_data ×N byte 0 = scan_id & 0xF | (frame_index & 0xF) << 4, bytes 1… = 7 bytes
//                of the scan's bit stream (the last frame only as long as needed)
//   scan_end     scan_id, count, CRC-32 of the bit stream
//
// The bit stream holds one 12-bit code per range, code i in stream bits 12i…12i+11,
// least significant bit first, stream bit b in bit b%8 of byte b/8; pad bits are 0.
// Codes are companded so that 12 bits cover the URG-04LX's 20…5600 mm exactly where
// it matters:
//   code c < 2048   →  c mm        exact; 0…19 are the sensor's error codes
//   code c ≥ 2048   →  2048 + 2(c − 2048) mm, up to 6142 mm; ±1 mm, far below the
//                      sensor's ±1 % accuracy at that range
// A full 682-step scan (44…725) is 1023 stream bytes: 146 frames of 8 bytes and one
// of 2 — 7 ranges per 7 payload bytes instead of the thesis's one frame per point.
#include <cstdint>

#include "machines/can/can_frame.hpp"

namespace ugv::can {

inline constexpr uint16_t kMaxRanges = 769;  // URG-04LX steps 0…768
inline constexpr uint16_t kMaxStep = 768;
inline constexpr uint8_t kMaxCluster = 15;
inline constexpr uint8_t kCodeBits = 12;
inline constexpr uint8_t kStreamBytesPerFrame = 7;
inline constexpr uint16_t kCompandKneeMm = 2048;
inline constexpr uint16_t kMaxCode = 4095;
inline constexpr uint16_t kMaxEncodedMm = kCompandKneeMm + 2 * (kMaxCode - kCompandKneeMm);  // 6142
inline constexpr uint8_t kEndDlc = 7;

constexpr uint16_t encode_range(uint16_t range_mm) {
  if (range_mm < kCompandKneeMm) return range_mm;
  if (range_mm >= kMaxEncodedMm) return kMaxCode;
  // Nearest step; a range exactly between two steps goes up.
  return static_cast<uint16_t>(kCompandKneeMm + (range_mm - kCompandKneeMm + 1) / 2);
}
constexpr uint16_t decode_range(uint16_t code) {
  code &= kMaxCode;
  if (code < kCompandKneeMm) return code;
  return static_cast<uint16_t>(kCompandKneeMm + 2 * (code - kCompandKneeMm));
}

// Ranges the sensor returns for a step range and cluster (SCIP: ceil).
constexpr uint16_t range_count(uint16_t first_step, uint16_t last_step, uint8_t cluster) {
  if (cluster == 0 || last_step < first_step) return 0;
  return static_cast<uint16_t>((last_step - first_step + cluster) / cluster);
}
constexpr uint16_t stream_bytes(uint16_t count) {
  return static_cast<uint16_t>((count * kCodeBits + 7) / 8);
}
constexpr uint16_t data_frame_count(uint16_t count) {
  return static_cast<uint16_t>((stream_bytes(count) + kStreamBytesPerFrame - 1) / kStreamBytesPerFrame);
}
// DLC of data frame `index` of a scan of `count` ranges.
constexpr uint8_t data_frame_dlc(uint16_t count, uint16_t index) {
  const uint16_t left = static_cast<uint16_t>(stream_bytes(count) - index * kStreamBytesPerFrame);
  return static_cast<uint8_t>(1 + (left < kStreamBytesPerFrame ? left : kStreamBytesPerFrame));
}
constexpr uint8_t data_header(uint8_t scan_id, uint16_t index) {
  return static_cast<uint8_t>((scan_id & 0x0Fu) | ((index & 0x0Fu) << 4));
}

// CRC-32 as in IEEE 802.3 / zlib (reflected 0x04C11DB7, init and final xor
// 0xFFFFFFFF; check value of "123456789" is 0xCBF43926), a byte at a time from
// a 256-entry table: 1 KiB of flash in each node that sends or receives scans,
// for half the instructions of two nibble steps a byte.
namespace detail {
struct Crc32Table {
  uint32_t entry[256];
};
constexpr Crc32Table make_crc32_table() {
  Crc32Table t{};
  for (uint32_t b = 0; b < 256; ++b) {
    uint32_t c = b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? (c >> 1) ^ 0xEDB88320u : c >> 1;
    t.entry[b] = c;
  }
  return t;
}
inline constexpr Crc32Table kCrc32Table = make_crc32_table();
}  // namespace detail

inline constexpr uint32_t kCrc32Init = 0xFFFFFFFFu;
constexpr uint32_t crc32_update(uint32_t state, uint8_t byte) {
  return (state >> 8) ^ detail::kCrc32Table.entry[(state ^ byte) & 0xFFu];
}
constexpr uint32_t crc32_final(uint32_t state) { return state ^ 0xFFFFFFFFu; }
constexpr uint32_t crc32(const uint8_t* bytes, uint32_t n) {
  uint32_t state = kCrc32Init;
  for (uint32_t i = 0; i < n; ++i) state = crc32_update(state, bytes[i]);
  return crc32_final(state);
}

// One scan, as the sender hands it over and as the receiver delivers it.
struct LaserScan {
  uint8_t scan_id = 0;         // assigned by the sender
  uint8_t cluster = 1;         // steps per range
  uint16_t first_step = 0;
  uint16_t last_step = 0;
  uint16_t count = 0;          // = range_count(first_step, last_step, cluster)
  uint32_t start_time_us = 0;  // sender's clock at step 0 (see scan_begin.start_time_us)
  uint32_t begin_rx_us = 0;    // receiver's clock: when scan_begin and scan_end arrived
  uint32_t end_rx_us = 0;
  // range_mm[i] belongs to steps first_step + i·cluster …; values < 20 are error codes.
  uint16_t range_mm[kMaxRanges] = {};
};

// What a scan must satisfy to be sent.
constexpr bool well_formed(uint16_t first_step, uint16_t last_step, uint8_t cluster, uint16_t count) {
  return cluster >= 1 && cluster <= kMaxCluster && first_step <= last_step && last_step <= kMaxStep &&
         count >= 1 && count <= kMaxRanges && count == range_count(first_step, last_step, cluster);
}

}  // namespace ugv::can
