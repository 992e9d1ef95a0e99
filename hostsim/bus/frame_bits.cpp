#include "hostsim/bus/frame_bits.hpp"

#include <array>
#include <cstring>

#include "machines/can/bit_length.hpp"

namespace ugv::hostsim::bus {
namespace {

// Stuffing state after SOF: bit 2 the last bit, bits 0..1 its run length − 1;
// one bit through the stuffing rule of can::detail::BitWalker.
constexpr uint8_t stuff_step(uint8_t state, bool bit, uint16_t& stuff) {
  can::detail::BitWalker w;
  w.last = (state >> 2) != 0;
  w.run = static_cast<uint8_t>((state & 3u) + 1);
  w.stuff = stuff;
  w.stuffing(bit);
  stuff = w.stuff;
  return static_cast<uint8_t>((w.last ? 4u : 0u) | (w.run - 1u));
}

// Per state and group of `width` bits (MSB first): the next state (bits 0..2)
// and the stuff bits (bits 3..).
template <unsigned width>
constexpr std::array<uint8_t, (8u << width)> make_stuffing() {
  std::array<uint8_t, (8u << width)> t{};
  for (unsigned s = 0; s < 8; ++s) {
    for (unsigned b = 0; b < (1u << width); ++b) {
      uint16_t stuff = 0;
      uint8_t state = static_cast<uint8_t>(s);
      for (int i = static_cast<int>(width) - 1; i >= 0; --i) state = stuff_step(state, ((b >> i) & 1u) != 0, stuff);
      t[(s << width) | b] = static_cast<uint8_t>(state | (stuff << 3));
    }
  }
  return t;
}

constexpr std::array<uint16_t, 256> make_crc15() {
  std::array<uint16_t, 256> t{};
  for (unsigned x = 0; x < 256; ++x) {
    uint16_t crc = static_cast<uint16_t>(x << 7);
    for (int i = 0; i < 8; ++i) crc = can::crc15_step(crc, false);
    t[x] = crc;
  }
  return t;
}

// Per id: the CRC register (bits 0..14), the stuffing state (bits 16..18) and
// the stuff bits (bits 20..) after SOF, id, RTR, IDE and r0.
constexpr std::array<uint32_t, 2048> make_heads() {
  std::array<uint32_t, 2048> t{};
  for (unsigned id = 0; id < 2048; ++id) {
    uint16_t crc = can::crc15_step(0, false);  // SOF
    uint16_t stuff = 0;
    uint8_t state = 0;  // SOF: a run of one dominant bit
    for (int i = 13; i >= 0; --i) {  // the id, then RTR, IDE, r0 (dominant)
      const bool bit = i >= 3 && ((id >> (i - 3)) & 1u) != 0;
      crc = can::crc15_step(crc, bit);
      state = stuff_step(state, bit, stuff);
    }
    t[id] = crc | (static_cast<uint32_t>(state) << 16) | (static_cast<uint32_t>(stuff) << 20);
  }
  return t;
}

constexpr auto kHeads = make_heads();
constexpr auto kCrc15 = make_crc15();

// The CRC register after `bytes` zero bytes.
constexpr uint16_t crc15_zero_bytes(uint16_t crc, unsigned bytes) {
  for (unsigned i = 0; i < bytes; ++i) crc = static_cast<uint16_t>(((crc << 8) & 0x7FFFu) ^ kCrc15[(crc >> 7) & 0xFFu]);
  return crc;
}

// The same after the 4 DLC bits as well, per id and DLC field (id · 16 + DLC),
// the CRC register taken on through as many zero bytes as the payload has: the
// CRC is linear, so the payload's bytes then add their own parts (kCrcOfByte).
constexpr std::array<uint32_t, 2048 * 16> make_headers() {
  std::array<uint32_t, 2048 * 16> t{};
  for (unsigned id = 0; id < 2048; ++id) {
    for (unsigned dlc = 0; dlc < 16; ++dlc) {
      const uint32_t head = kHeads[id];
      uint16_t crc = static_cast<uint16_t>(head & 0x7FFFu);
      uint8_t state = static_cast<uint8_t>((head >> 16) & 7u);
      uint16_t stuff = static_cast<uint16_t>(head >> 20);
      for (int i = 3; i >= 0; --i) {
        const bool bit = ((dlc >> i) & 1u) != 0;
        crc = can::crc15_step(crc, bit);
        state = stuff_step(state, bit, stuff);
      }
      crc = crc15_zero_bytes(crc, dlc > can::kMaxDlc ? can::kMaxDlc : dlc);
      t[id * 16 + dlc] = crc | (static_cast<uint32_t>(state) << 16) | (static_cast<uint32_t>(stuff) << 20);
    }
  }
  return t;
}

// [k · 256 + b]: what byte b adds to the CRC register when k bytes follow it.
constexpr std::array<uint16_t, can::kMaxDlc * 256> make_crc_of_byte() {
  std::array<uint16_t, can::kMaxDlc * 256> t{};
  for (unsigned k = 0; k < can::kMaxDlc; ++k) {
    for (unsigned b = 0; b < 256; ++b) t[k * 256 + b] = crc15_zero_bytes(kCrc15[b], k);
  }
  return t;
}

constexpr auto kHeaders = make_headers();
constexpr auto kCrcOfByte = make_crc_of_byte();
constexpr auto kStuff8 = make_stuffing<8>();
constexpr auto kStuff7 = make_stuffing<7>();

// kStuff8 laid out for the payload loop: the next state already in place as
// the row of the next lookup (bits 8..10) and the stuff bits at bit 16, so
// that the entries can simply be summed (eight rows add up to less than 2^16).
constexpr std::array<uint32_t, 8 * 256> make_payload_stuffing() {
  std::array<uint32_t, 8 * 256> t{};
  for (unsigned i = 0; i < t.size(); ++i) t[i] = ((kStuff8[i] & 7u) << 8) | (static_cast<uint32_t>(kStuff8[i] >> 3) << 16);
  return t;
}

constexpr auto kPayloadStuffing = make_payload_stuffing();

}  // namespace

uint16_t bus_bits(const can::CanFrame& f) {
  const unsigned n = f.dlc > can::kMaxDlc ? can::kMaxDlc : f.dlc;
  const unsigned dlc_field = f.dlc > 15 ? 15 : f.dlc;
  const uint32_t head = kHeaders[(f.id & can::kMaxStandardId) * 16u + dlc_field];
  unsigned crc = head & 0x7FFFu;
  unsigned row = ((head >> 16) & 7u) << 8;
  uint32_t sum = 0;
  unsigned crc_row = (n - 1) * 256;  // of the byte with n - 1 - i bytes after it
  for (unsigned i = 0; i < n; ++i, crc_row -= 256) {
    const uint8_t b = f.data[i];
    crc ^= kCrcOfByte[crc_row | b];
    const uint32_t e = kPayloadStuffing[row | b];
    row = e & 0x700u;
    sum += e;
  }
  const unsigned state = row >> 8;
  unsigned stuff = (head >> 20) + (sum >> 16);
  // The CRC sequence is stuffed too: its top 8 bits, then the other 7.
  const uint8_t s8 = kStuff8[(state << 8) | (crc >> 7)];
  const uint8_t s7 = kStuff7[((s8 & 7u) << 7) | (crc & 0x7Fu)];
  stuff += (s8 >> 3) + (s7 >> 3);
  return static_cast<uint16_t>(can::unstuffed_frame_bits(static_cast<uint8_t>(n)) + stuff + can::kIntermissionBits);
}

uint16_t BusBitsMemo::operator()(const can::CanFrame& f) {
  const unsigned n = f.dlc > can::kMaxDlc ? can::kMaxDlc : f.dlc;
  uint64_t payload;  // the bytes sent, in memory order
  static_assert(sizeof f.data == sizeof payload);
  std::memcpy(&payload, f.data, sizeof payload);
  if (n < can::kMaxDlc) payload &= (uint64_t{1} << (8 * n)) - 1;
  const uint32_t key = (f.id & can::kMaxStandardId) | (static_cast<uint32_t>(f.dlc) << 11) | (1u << 31);
  const uint64_t hash = (payload ^ (static_cast<uint64_t>(key) << 32)) * 0x9E3779B97F4A7C15ull;
  Entry& e = entries_[static_cast<size_t>(hash >> (64 - kIndexBits))];
  if (e.key != key || e.payload != payload) {
    e.payload = payload;
    e.key = key;
    e.bits = hostsim::bus::bus_bits(f);
  }
  return e.bits;
}

}  // namespace ugv::hostsim::bus
