#pragma once
// A node's transmit side held to a bus's bit rate. A virtual bus (vcan) takes
// frames as fast as a node writes them, so a node that queues a laser scan
// would put 147 frames on it within a tick, which no 500 kbit/s bus carries;
// a real controller sends them one after the other at the bus's rate. Each
// tick adds the bits the bus carries in a tick; a frame leaves when its bits
// (stuff bits and intermission included, can::bus_bits) are there; what an
// idle node saves is capped at one tick and one frame, so it cannot burst.
// The node's CanTx keeps what is refused and sends it, most urgent first, at
// the next tick. On a real bus (can0) the limit is never the tighter one.
#include <algorithm>
#include <cstdint>

#include "machines/can/bit_length.hpp"
#include "machines/can/can_frame.hpp"

namespace ugv::boards::host {

class TxRateLimit {
 public:
  // bitrate 0: no limit.
  TxRateLimit(uint32_t bitrate, uint32_t tick_us)
      : bits_per_tick_(static_cast<uint32_t>(uint64_t{bitrate} * tick_us / 1000000u)),
        cap_(bits_per_tick_ + can::worst_case_bus_bits(8)),
        credit_(cap_) {}

  void tick() { credit_ = std::min(cap_, credit_ + bits_per_tick_); }
  bool take(const can::CanFrame& f) {
    if (bits_per_tick_ == 0) return true;
    const uint32_t bits = can::bus_bits(f);
    if (credit_ < bits) {
      ++refused_;
      return false;
    }
    credit_ -= bits;
    return true;
  }
  void give_back(const can::CanFrame& f) {
    if (bits_per_tick_ != 0) credit_ = std::min(cap_, credit_ + can::bus_bits(f));
  }
  uint64_t refused() const { return refused_; }

 private:
  uint32_t bits_per_tick_;
  uint32_t cap_;
  uint32_t credit_;
  uint64_t refused_ = 0;
};

}  // namespace ugv::boards::host
