#pragma once
// The processor-in-the-loop link: one serial line between a node's firmware and
// the host simulation that closes its loop (world, sensors, CAN bus).
//
// Frame on the line:  COBS( type u8 | seq u8 | payload | crc16 lo | crc16 hi ) 0x00
//   - COBS (consistent overhead byte stuffing) keeps 0x00 out of the frame, so a
//     0x00 always ends one and a receiver resynchronises at the next after noise.
//   - crc16: CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over type, seq and
//     payload. A frame with a bad CRC, bad stuffing or too long is dropped and
//     counted; nothing of it reaches the node.
//   - seq counts frames in each direction modulo 256; a receiver counts every
//     gap, so a lost frame is seen even when the next one is good.
// Payload fields are little endian. At most kMaxPayload bytes, so a whole frame
// is one COBS block (≤ 254 bytes between stuffing codes).
//
// Portable (host and Cortex-M3): no heap, fixed buffers, bounded work per byte.
#include <cstddef>
#include <cstdint>

namespace ugv::boards::pil {

inline constexpr size_t kMaxPayload = 240;
inline constexpr size_t kMaxRaw = 2 + kMaxPayload + 2;   // type, seq, payload, crc
inline constexpr size_t kMaxEncoded = kMaxRaw + 2;       // one code byte, the 0x00 delimiter

// CRC-16/CCITT-FALSE; check value of "123456789" is 0x29B1.
uint16_t crc16(const uint8_t* data, size_t size, uint16_t crc = 0xFFFF);

// COBS-encodes `size` (≤ 254) bytes into `out` (room for size + 1), without the
// delimiter; returns the encoded length.
size_t cobs_encode(const uint8_t* in, size_t size, uint8_t* out);
// Decodes a COBS frame (delimiter removed) in place; returns the decoded length,
// or -1 if the stuffing is inconsistent.
int cobs_decode(uint8_t* buf, size_t size);

// --- message types -----------------------------------------------------------
// Host → node.
enum class ToNode : uint8_t {
  Param = 0x01,      // u8 id, u8 index, f64 value: a configuration value before Start
  Start = 0x02,      // u32 first_tick: the node starts, answers Started
  Bytes = 0x03,      // u8 port, bytes: received on that serial port
  CanRx = 0x04,      // u16 id, u8 dlc, u8 data[dlc], u32 time_us: a frame from the bus
  Encoders = 0x05,   // u16 left, u16 right: the quadrature counters (master)
  Tick = 0x06,       // u32 tick, u8 free_mailboxes, u8 flags: run that tick, answer TickDone
  Report = 0x07,     // answer slot statistics, counters, tracks, status, then ReportDone
};
// Tick flags.
inline constexpr uint8_t kTickProbe = 1u << 0;   // master: send a Probe after the tick
inline constexpr uint8_t kTickPoints = 1u << 1;  // master: send a newly mapped scan's points

// TickDone flags of the master.
inline constexpr uint8_t kDoneWaypointsDone = 1u << 0;   // the mission's last waypoint reached
inline constexpr uint8_t kDoneControllerStopped = 1u << 1;

// Node → host.
enum class ToHost : uint8_t {
  Hello = 0x81,      // u8 node, u8 slot_count: the link is up and the receiver enabled
  Started = 0x82,    // u32 first_tick
  CanTx = 0x83,      // u16 id, u8 dlc, u8 data[dlc]: loaded into a mailbox during the tick
  Bytes = 0x84,      // u8 port, bytes: the node sent them on that serial port
  Baud = 0x85,       // u8 port, u32 bit rate: the node set the port's rate
  Pwm = 0x86,        // f64 duty[4]
  Trace = 0x87,      // records of 9 bytes (rt::TickRecord, serialised)
  Probe = 0x88,      // master state (see pil_probe.hpp)
  Points = 0x89,     // u16 first, then (f32 x, f32 y) of the mapped scan's valid returns
  TickDone = 0x8A,   // u32 tick, u32 trace_dropped; master: u8 flags, u32 scans_mapped, u8 waypoint index
  SlotStats = 0x8B,  // u8 slot, u32 runs, u32 min_us, u32 max_us, u64 total_us, u32 overruns, u32 slips
  Counter = 0x8C,    // u8 id, u32 value
  Track = 0x8D,      // f32 x, f32 y, f32 r, u16 hits, u8 confirmed
  Text = 0x8E,       // the node's status line (in pieces)
  ReportDone = 0x8F, // u32 link_rx_dropped, u32 link_rx_gaps, u32 trace_dropped, u32 stack used, u32 stack size (bytes)
  Fault = 0x90,      // text: the node refused something (bad parameter, frame too long)
  Gaussian = 0x91,   // f64 mu_x, f64 mu_y, f64 rho: one obstacle of the master's threat map
};

// Serial ports of the nodes' PIL boards, as carried in Bytes and Baud.
enum class Port : uint8_t { Compass = 1, Gps = 2, Lrf = 3 };

// --- payload builder and reader ---------------------------------------------
class Writer {
 public:
  explicit Writer(ToNode type) { begin(static_cast<uint8_t>(type)); }
  explicit Writer(ToHost type) { begin(static_cast<uint8_t>(type)); }
  Writer& u8(uint8_t v);
  Writer& u16(uint16_t v);
  Writer& u32(uint32_t v);
  Writer& u64(uint64_t v);
  Writer& f32(float v);
  Writer& f64(double v);
  Writer& bytes(const uint8_t* data, size_t size);
  // Room left for payload bytes.
  size_t room() const { return kMaxPayload - (size_ - 2); }
  bool overflowed() const { return overflow_; }
  uint8_t type() const { return raw_[0]; }
  // Stamps `seq`, appends the CRC, stuffs and delimits into `out`; returns the
  // encoded length (0 if the payload overflowed).
  size_t encode(uint8_t seq, uint8_t (&out)[kMaxEncoded]);

 private:
  void begin(uint8_t type);
  uint8_t raw_[kMaxRaw];
  size_t size_ = 0;
  bool overflow_ = false;
};

class Reader {
 public:
  Reader(const uint8_t* data, size_t size) : p_(data), end_(data + size) {}
  uint8_t u8();
  uint16_t u16();
  uint32_t u32();
  uint64_t u64();
  float f32();
  double f64();
  // Reading past the end yields zeros and sets this.
  bool overrun() const { return overrun_; }
  size_t left() const { return static_cast<size_t>(end_ - p_); }
  const uint8_t* here() const { return p_; }
  void skip(size_t n);

 private:
  bool take(size_t n);
  const uint8_t* p_;
  const uint8_t* end_;
  bool overrun_ = false;
};

struct LinkStats {
  uint32_t frames = 0;       // good frames
  uint32_t crc_errors = 0;
  uint32_t cobs_errors = 0;
  uint32_t too_long = 0;     // more than kMaxEncoded bytes before a delimiter
  uint32_t too_short = 0;    // fewer than type, seq and CRC
  uint32_t seq_gaps = 0;     // frames missing between two good ones
  uint32_t dropped() const { return crc_errors + cobs_errors + too_long + too_short; }
};

// Byte-fed receiver: feed() returns true when a good frame is complete; its
// type, seq and payload are then valid until the next feed().
class Decoder {
 public:
  bool feed(uint8_t byte);
  uint8_t type() const { return buf_[0]; }
  uint8_t seq() const { return buf_[1]; }
  const uint8_t* payload() const { return buf_ + 2; }
  size_t payload_size() const { return payload_size_; }
  Reader reader() const { return Reader(payload(), payload_size_); }
  const LinkStats& stats() const { return stats_; }
  void reset_sequence() { have_seq_ = false; }

 private:
  uint8_t buf_[kMaxEncoded];
  size_t n_ = 0;
  bool discarding_ = false;
  size_t payload_size_ = 0;
  bool have_seq_ = false;
  uint8_t next_seq_ = 0;
  LinkStats stats_{};
};

}  // namespace ugv::boards::pil
