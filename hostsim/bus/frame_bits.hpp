#pragma once
// can::bus_bits() by tables, for the simulated bus, which counts every frame it
// carries (some 1 600 a second): the same figure, a byte of payload at a time
// instead of a bit.
//
// - The 19 bits before the payload (SOF, id, RTR, IDE, r0, DLC) depend on the id
//   and the DLC field only: their CRC-15 register, stuffing state and stuff bits
//   are a table of 2048 × 16 entries, computed at compile time.
// - Each payload byte advances the CRC-15 by the usual byte table and the
//   stuffing state (the last bit and its run of 1..4; a fifth equal bit makes a
//   stuff bit, which begins the next run) by a table of 8 states × 256 bytes.
// - The 15 CRC bits are stuffed by the same table (8 bits) and one for 7 bits.
// tests/hostsim/frame_bits_test.cpp checks it against can::count_frame_bits().
#include <cstdint>

#include "machines/can/can_frame.hpp"

namespace ugv::hostsim::bus {

// Bits the frame occupies on the bus, stuff bits and the intermission included:
// can::bus_bits(frame), for any id and DLC (a DLC above 8 sends 8 bytes).
uint16_t bus_bits(const can::CanFrame& frame);

}  // namespace ugv::hostsim::bus
