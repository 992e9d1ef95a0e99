#include "boards/pil/link.hpp"

#include <cstring>

namespace ugv::boards::pil {

uint16_t crc16(const uint8_t* data, size_t size, uint16_t crc) {
  for (size_t i = 0; i < size; ++i) {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(data[i]) << 8));
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x8000u) != 0 ? static_cast<uint16_t>((crc << 1) ^ 0x1021u) : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

size_t cobs_encode(const uint8_t* in, size_t size, uint8_t* out) {
  // Frames are shorter than one 254-byte block: no 0xFF codes to handle.
  size_t code_at = 0;
  size_t o = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < size; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    } else {
      out[o++] = in[i];
      ++code;
    }
  }
  out[code_at] = code;
  return o;
}

int cobs_decode(uint8_t* buf, size_t size) {
  size_t in = 0, out = 0;
  while (in < size) {
    const uint8_t code = buf[in++];
    if (code == 0 || in + code - 1 > size) return -1;
    for (uint8_t k = 1; k < code; ++k) {
      if (buf[in] == 0) return -1;
      buf[out++] = buf[in++];
    }
    if (code != 0xFF && in < size) buf[out++] = 0;
  }
  return static_cast<int>(out);
}

// --- Writer ---
void Writer::begin(uint8_t type) {
  raw_[0] = type;
  raw_[1] = 0;
  size_ = 2;
}

Writer& Writer::bytes(const uint8_t* data, size_t size) {
  if (size > room()) {
    overflow_ = true;
    return *this;
  }
  std::memcpy(raw_ + size_, data, size);
  size_ += size;
  return *this;
}

Writer& Writer::u8(uint8_t v) { return bytes(&v, 1); }
Writer& Writer::u16(uint16_t v) {
  const uint8_t b[2] = {static_cast<uint8_t>(v), static_cast<uint8_t>(v >> 8)};
  return bytes(b, 2);
}
Writer& Writer::u32(uint32_t v) {
  const uint8_t b[4] = {static_cast<uint8_t>(v), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v >> 16),
                        static_cast<uint8_t>(v >> 24)};
  return bytes(b, 4);
}
Writer& Writer::u64(uint64_t v) {
  u32(static_cast<uint32_t>(v));
  return u32(static_cast<uint32_t>(v >> 32));
}
Writer& Writer::f32(float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  return u32(u);
}
Writer& Writer::f64(double v) {
  uint64_t u;
  std::memcpy(&u, &v, 8);
  return u64(u);
}

size_t Writer::encode(uint8_t seq, uint8_t (&out)[kMaxEncoded]) {
  if (overflow_) return 0;
  raw_[1] = seq;
  const uint16_t crc = crc16(raw_, size_);
  uint8_t frame[kMaxRaw];
  std::memcpy(frame, raw_, size_);
  frame[size_] = static_cast<uint8_t>(crc);
  frame[size_ + 1] = static_cast<uint8_t>(crc >> 8);
  const size_t n = cobs_encode(frame, size_ + 2, out);
  out[n] = 0;
  return n + 1;
}

// --- Reader ---
bool Reader::take(size_t n) {
  if (static_cast<size_t>(end_ - p_) < n) {
    overrun_ = true;
    p_ = end_;
    return false;
  }
  return true;
}
void Reader::skip(size_t n) {
  if (take(n)) p_ += n;
}
uint8_t Reader::u8() {
  if (!take(1)) return 0;
  return *p_++;
}
uint16_t Reader::u16() {
  if (!take(2)) return 0;
  const uint16_t v = static_cast<uint16_t>(p_[0] | (p_[1] << 8));
  p_ += 2;
  return v;
}
uint32_t Reader::u32() {
  if (!take(4)) return 0;
  const uint32_t v = static_cast<uint32_t>(p_[0]) | (static_cast<uint32_t>(p_[1]) << 8) |
                     (static_cast<uint32_t>(p_[2]) << 16) | (static_cast<uint32_t>(p_[3]) << 24);
  p_ += 4;
  return v;
}
uint64_t Reader::u64() {
  const uint64_t lo = u32();
  const uint64_t hi = u32();
  return lo | (hi << 32);
}
float Reader::f32() {
  const uint32_t u = u32();
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}
double Reader::f64() {
  const uint64_t u = u64();
  double v;
  std::memcpy(&v, &u, 8);
  return v;
}

// --- Decoder ---
bool Decoder::feed(uint8_t byte) {
  if (byte != 0) {
    if (discarding_) return false;
    if (n_ == sizeof buf_) {
      ++stats_.too_long;
      discarding_ = true;
      n_ = 0;
      return false;
    }
    buf_[n_++] = byte;
    return false;
  }
  // A delimiter: the end of a frame (or of the discarded rest of one).
  const size_t encoded = n_;
  n_ = 0;
  if (discarding_) {
    discarding_ = false;
    return false;
  }
  if (encoded == 0) return false;  // back-to-back delimiters: idle fill
  const int size = cobs_decode(buf_, encoded);
  if (size < 0) {
    ++stats_.cobs_errors;
    return false;
  }
  if (size < 4) {
    ++stats_.too_short;
    return false;
  }
  const size_t body = static_cast<size_t>(size) - 2;
  const uint16_t crc = static_cast<uint16_t>(buf_[body] | (buf_[body + 1] << 8));
  if (crc16(buf_, body) != crc) {
    ++stats_.crc_errors;
    return false;
  }
  if (have_seq_) stats_.seq_gaps += static_cast<uint8_t>(buf_[1] - next_seq_);
  have_seq_ = true;
  next_seq_ = static_cast<uint8_t>(buf_[1] + 1);
  payload_size_ = body - 2;
  ++stats_.frames;
  return true;
}

}  // namespace ugv::boards::pil
