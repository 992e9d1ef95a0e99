#include "boards/pil/link.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace pil = ugv::boards::pil;

namespace {

std::vector<uint8_t> encode(pil::Writer w, uint8_t seq) {
  uint8_t out[pil::kMaxEncoded];
  const size_t n = w.encode(seq, out);
  return std::vector<uint8_t>(out, out + n);
}

// Feeds bytes; returns the payloads of the good frames.
std::vector<std::vector<uint8_t>> feed(pil::Decoder& d, const std::vector<uint8_t>& bytes) {
  std::vector<std::vector<uint8_t>> frames;
  for (uint8_t b : bytes) {
    if (d.feed(b)) frames.emplace_back(d.payload(), d.payload() + d.payload_size());
  }
  return frames;
}

}  // namespace

TEST(PilLink, Crc16CcittFalseCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(pil::crc16(reinterpret_cast<const uint8_t*>(s), 9), 0x29B1);
}

TEST(PilLink, CobsRoundTripRemovesEveryZero) {
  for (size_t len : {0u, 1u, 2u, 7u, 100u, 244u}) {
    std::vector<uint8_t> in(len);
    for (size_t i = 0; i < len; ++i) in[i] = static_cast<uint8_t>((i * 37) % 5 == 0 ? 0 : i * 13 + 1);
    std::vector<uint8_t> enc(len + 1);
    const size_t n = pil::cobs_encode(in.data(), len, enc.data());
    ASSERT_EQ(n, len + 1);
    for (size_t i = 0; i < n; ++i) EXPECT_NE(enc[i], 0) << "at " << i;
    const int m = pil::cobs_decode(enc.data(), n);
    ASSERT_EQ(m, static_cast<int>(len));
    EXPECT_TRUE(std::equal(in.begin(), in.end(), enc.begin()));
  }
}

TEST(PilLink, FieldsRoundTripLittleEndian) {
  pil::Writer w(pil::ToNode::Param);
  w.u8(0xAB).u16(0x1234).u32(0xDEADBEEF).u64(0x0102030405060708ull).f32(-1.5f).f64(3.14159265358979);
  const auto bytes = encode(w, 7);
  pil::Decoder d;
  const auto frames = feed(d, bytes);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(d.type(), static_cast<uint8_t>(pil::ToNode::Param));
  EXPECT_EQ(d.seq(), 7);
  ASSERT_EQ(frames[0].size(), 1u + 2 + 4 + 8 + 4 + 8);
  EXPECT_EQ(frames[0][1], 0x34);  // little endian
  pil::Reader r = d.reader();
  EXPECT_EQ(r.u8(), 0xAB);
  EXPECT_EQ(r.u16(), 0x1234);
  EXPECT_EQ(r.u32(), 0xDEADBEEFu);
  EXPECT_EQ(r.u64(), 0x0102030405060708ull);
  EXPECT_EQ(r.f32(), -1.5f);
  EXPECT_EQ(r.f64(), 3.14159265358979);
  EXPECT_FALSE(r.overrun());
  EXPECT_EQ(r.u8(), 0);
  EXPECT_TRUE(r.overrun());
}

TEST(PilLink, PayloadOverflowRefusesToEncode) {
  pil::Writer w(pil::ToHost::Bytes);
  std::vector<uint8_t> big(pil::kMaxPayload + 1, 0x55);
  w.bytes(big.data(), big.size());
  EXPECT_TRUE(w.overflowed());
  uint8_t out[pil::kMaxEncoded];
  EXPECT_EQ(w.encode(0, out), 0u);
  pil::Writer full(pil::ToHost::Bytes);
  full.bytes(big.data(), pil::kMaxPayload);
  EXPECT_FALSE(full.overflowed());
  EXPECT_EQ(full.encode(0, out), pil::kMaxEncoded);
}

TEST(PilLink, EveryCorruptedByteIsDroppedAndCounted) {
  pil::Writer w(pil::ToNode::Bytes);
  const uint8_t data[] = {0, 1, 2, 0, 0, 0x7F, 0xFF, 0};
  w.u8(3).bytes(data, sizeof data);
  const auto good = encode(w, 1);
  // Flip each bit of each byte but the delimiter: never accepted.
  int dropped_frames = 0;
  for (size_t i = 0; i + 1 < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto bad = good;
      bad[i] ^= static_cast<uint8_t>(1u << bit);
      pil::Decoder d;
      const auto frames = feed(d, bad);
      EXPECT_TRUE(frames.empty()) << "byte " << i << " bit " << bit;
      // A flip that makes a 0x00 splits the frame in two pieces, each dropped.
      EXPECT_GE(d.stats().dropped(), 1u) << "byte " << i << " bit " << bit;
      dropped_frames += d.stats().dropped() >= 1 ? 1 : 0;
      // The receiver is in step again for the next frame.
      const auto after = feed(d, good);
      ASSERT_EQ(after.size(), 1u);
      EXPECT_EQ(after[0][0], 3);
    }
  }
  EXPECT_EQ(dropped_frames, static_cast<int>((good.size() - 1) * 8));
}

TEST(PilLink, SequenceGapsCountLostFrames) {
  pil::Decoder d;
  std::vector<uint8_t> line;
  for (uint8_t seq : {250, 251, 252, 255, 0, 3}) {  // 253, 254 and 1, 2 lost; 255 → 0 wraps
    const auto f = encode(pil::Writer(pil::ToHost::TickDone), seq);
    line.insert(line.end(), f.begin(), f.end());
  }
  EXPECT_EQ(feed(d, line).size(), 6u);
  EXPECT_EQ(d.stats().seq_gaps, 4u);
  EXPECT_EQ(d.stats().dropped(), 0u);
}

TEST(PilLink, OverlongAndShortFramesAreDropped) {
  pil::Decoder d;
  std::vector<uint8_t> noise(400, 0x11);
  noise.push_back(0);
  const auto good = encode(pil::Writer(pil::ToHost::Hello).u8(2), 0);
  noise.insert(noise.end(), good.begin(), good.end());
  const uint8_t tiny[] = {0x02, 0x05, 0x00};  // two bytes: no room for the CRC
  noise.insert(noise.end(), tiny, tiny + 3);
  noise.push_back(0);  // idle delimiters are not frames
  const auto frames = feed(d, noise);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0][0], 2);
  EXPECT_EQ(d.stats().too_long, 1u);
  EXPECT_EQ(d.stats().too_short, 1u);
  EXPECT_EQ(d.stats().frames, 1u);
}

TEST(PilLink, GarbageBetweenFramesLosesNoGoodFrame) {
  // Random bytes on the line between good frames: the good frames all arrive.
  pil::Decoder d;
  std::vector<uint8_t> line;
  uint32_t state = 12345;
  int sent = 0;
  for (int i = 0; i < 200; ++i) {
    const auto f = encode(pil::Writer(pil::ToNode::Tick).u32(static_cast<uint32_t>(i)), static_cast<uint8_t>(i));
    line.insert(line.end(), f.begin(), f.end());
    ++sent;
    const int junk = static_cast<int>(state % 20);
    for (int k = 0; k < junk; ++k) {
      state = state * 1103515245u + 12345u;
      line.push_back(static_cast<uint8_t>(state >> 16));
    }
    line.push_back(0);
  }
  const auto frames = feed(d, line);
  int matched = 0;
  for (const auto& f : frames) {
    if (f.size() == 4 && d.stats().frames > 0) ++matched;
  }
  EXPECT_GE(matched, sent);
  EXPECT_GT(d.stats().dropped(), 0u);
}
