#pragma once
// SLCAN (Lawicel) text framing of CAN frames, for boards without a CAN
// controller on the emulated machine: each frame leaves a serial line as
// "tIIILDD..\r" — 't' (standard 11-bit id), three hex digits of id, one digit
// of length, two hex digits per data byte, CR. A serial-line CAN adapter or
// `slcand` on the host turns these lines back into bus frames.
//
// The formatting is header only (the host tests check it); the UART side is in
// slcan.cpp (Cortex-M3 board only).
#include <cstddef>
#include <cstdint>

#include "machines/can/can_frame.hpp"
#include "machines/can/can_tx.hpp"

namespace ugv::boards::slcan {

// 't' + 3 + 1 + 16 + '\r'
inline constexpr size_t kMaxLine = 22;

// Writes the line for `frame` into `out` (no NUL) and returns its length, or 0
// if the frame is not a valid standard frame.
constexpr size_t format(const can::CanFrame& frame, char (&out)[kMaxLine]) {
  constexpr char kHex[] = "0123456789ABCDEF";
  if (!can::valid(frame)) return 0;
  size_t n = 0;
  out[n++] = 't';
  out[n++] = kHex[(frame.id >> 8) & 0xF];
  out[n++] = kHex[(frame.id >> 4) & 0xF];
  out[n++] = kHex[frame.id & 0xF];
  out[n++] = static_cast<char>('0' + frame.dlc);
  for (uint8_t i = 0; i < frame.dlc; ++i) {
    out[n++] = kHex[frame.data[i] >> 4];
    out[n++] = kHex[frame.data[i] & 0xF];
  }
  out[n++] = '\r';
  return n;
}

}  // namespace ugv::boards::slcan

#if defined(__arm__)
namespace ugv::boards::mps2 {

// A CanPort whose "mailboxes" are a 128-byte transmit buffer (five lines) in front of UART
// `uart`: try_send() takes a frame only if its whole line fits (so the node's
// CanTx sees back-pressure as from a busy bus), and slcan_drain() moves at most
// `max_bytes` of it to the UART per call — about the line rate when called once
// per tick (115200 baud: 11 bytes per ms). Sets the UART up for transmitting at
// `baud` (a disabled CMSDK UART drops what is written to it).
can::CanPort slcan_port(unsigned uart, uint32_t baud = 115200);
void slcan_drain(size_t max_bytes);
uint32_t slcan_frames_written();

}  // namespace ugv::boards::mps2
#endif
