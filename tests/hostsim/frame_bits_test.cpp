// The bus's table-driven frame length equals can::bus_bits(), the bit-by-bit
// count that tests/can/bit_length_test.cpp works out by hand.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hostsim/bus/frame_bits.hpp"
#include "machines/can/bit_length.hpp"

namespace can = ugv::can;

namespace {

// splitmix64: enough for test payloads.
struct Bits {
  uint64_t x;
  uint64_t next() {
    uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
};

can::CanFrame filled(uint16_t id, uint8_t dlc, uint8_t fill) {
  can::CanFrame f;
  f.id = id;
  f.dlc = dlc;
  for (uint8_t i = 0; i < 8; ++i) f.data[i] = fill;
  return f;
}

}  // namespace

// Every id and DLC 0..15 with the payloads that stuff most and least.
TEST(FrameBits, EveryIdAndDlcWithUniformPayloads) {
  for (uint16_t id = 0; id <= can::kMaxStandardId; ++id) {
    for (uint8_t dlc = 0; dlc <= 15; ++dlc) {
      for (const uint8_t fill : {0x00, 0xFF, 0x55, 0x0F, 0xE0}) {
        const can::CanFrame f = filled(id, dlc, fill);
        ASSERT_EQ(ugv::hostsim::bus::bus_bits(f), can::bus_bits(f))
            << "id " << id << " dlc " << int{dlc} << " fill " << int{fill};
      }
    }
  }
}

// Random payloads: every byte value after every stuffing state.
TEST(FrameBits, RandomFrames) {
  Bits rng{20261214};
  for (int k = 0; k < 200'000; ++k) {
    can::CanFrame f;
    const uint64_t r = rng.next();
    f.id = static_cast<uint16_t>(r & can::kMaxStandardId);
    f.dlc = static_cast<uint8_t>((r >> 11) % 9);
    const uint64_t d = rng.next();
    for (int i = 0; i < 8; ++i) f.data[i] = static_cast<uint8_t>(d >> (8 * i));
    // Long runs of equal bits too, which is where stuffing happens.
    if ((r >> 20) % 4 == 0) f.data[(r >> 24) % 8] = (r >> 27) % 2 != 0 ? 0xFF : 0x00;
    ASSERT_EQ(ugv::hostsim::bus::bus_bits(f), can::bus_bits(f)) << "frame " << k;
  }
}

// The memo gives can::bus_bits() for frames it holds, frames it never saw and
// frames whose slot another has taken since; bytes past the DLC do not count.
TEST(FrameBits, MemoEqualsTheBitByBitCount) {
  ugv::hostsim::bus::BusBitsMemo memo;
  Bits rng{20261219};
  std::vector<can::CanFrame> seen;
  for (int k = 0; k < 200'000; ++k) {
    const uint64_t r = rng.next();
    can::CanFrame f;
    if (!seen.empty() && r % 3 != 0) {
      f = seen[(r >> 8) % seen.size()];  // a frame sent before
    } else {
      f.id = static_cast<uint16_t>(r & can::kMaxStandardId);
      f.dlc = static_cast<uint8_t>((r >> 11) % 9);
      const uint64_t d = rng.next();
      for (int i = 0; i < 8; ++i) f.data[i] = static_cast<uint8_t>(d >> (8 * i));
      if (seen.size() < 20'000) seen.push_back(f);
    }
    if ((r >> 40) % 5 == 0) {  // the same frame with other bytes past its DLC
      for (int i = f.dlc; i < 8; ++i) f.data[i] = static_cast<uint8_t>(rng.next());
    }
    ASSERT_EQ(memo(f), can::bus_bits(f)) << "frame " << k;
  }
}
