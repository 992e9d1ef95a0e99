#pragma once
// can::bus_bits() by tables, for the simulated bus, which counts every frame it
// carries (some 1 600 a second): the same figure, a byte of payload at a time
// instead of a bit.
//
// - The 19 bits before the payload (SOF, id, RTR, IDE, r0, DLC) depend on the id
//   and the DLC field only: their CRC-15 register, stuffing state and stuff bits
//   are a table of 2048 × 16 entries, computed at compile time.
// - The CRC is linear: the header's register is kept as it would be after as
//   many zero bytes as the payload has, and each payload byte adds its part
//   (a table per position: 8 × 256 entries).
// - Each payload byte advances the stuffing state (the last bit and its run of
//   1..4; a fifth equal bit makes a stuff bit, which begins the next run) by a
//   table of 8 states × 256 bytes.
// - The 15 CRC bits are stuffed by the same table (8 bits) and one for 7 bits.
// tests/hostsim/frame_bits_test.cpp checks it against can::count_frame_bits().
#include <cstddef>
#include <cstdint>
#include <vector>

#include "machines/can/can_frame.hpp"

namespace ugv::hostsim::bus {

// Bits the frame occupies on the bus, stuff bits and the intermission included:
// can::bus_bits(frame), for any id and DLC (a DLC above 8 sends 8 bytes).
uint16_t bus_bits(const can::CanFrame& frame);

// bus_bits() remembered by the frame's whole content (id, DLC and the payload
// bytes it sends): nine frames in ten on the simulated bus have been sent
// before in the same bits (scans of empty space, status that did not change).
// Direct-mapped; a frame not held, or held where another now goes, is counted.
class BusBitsMemo {
 public:
  BusBitsMemo() : entries_(kEntries) {}
  uint16_t operator()(const can::CanFrame& frame);

 private:
  static constexpr unsigned kIndexBits = 12;
  static constexpr size_t kEntries = size_t{1} << kIndexBits;
  struct Entry {
    uint64_t payload = 0;
    uint32_t key = 0;  // id, DLC and a bit that marks the entry used
    uint16_t bits = 0;
  };
  std::vector<Entry> entries_;
};

}  // namespace ugv::hostsim::bus
