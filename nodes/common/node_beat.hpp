#pragma once
// NodeBeat: the liveness side of a sensor node. At every release of its slot it
// sends the node's heartbeat (clock, uptime, sequence, mode), and every
// `status_every`-th release also the node's status frame (error counters). The
// node supplies the counters and the mode through Hooks, because only the node
// knows which of its machines count as input errors.
//
//   ┌──────────┐ first_beat ┌─────────┐
//   │ Starting │───────────▶│ Running │◀─┐ beat
//   └──────────┘            └─────────┘──┘
//
// The first heartbeat carries mode "starting", so the master sees a node that
// has (re)booted even when the sequence happens to continue where it was.
// Shared by every node (registered in nodes/common/node_common.cpp).
#include <cstddef>
#include <cstdint>
#include <utility>

#include "machines/can/can_tx.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"
#include "runtime/machine.hpp"
#include "msg/units.hpp"

namespace ugv::nodes {

namespace detail {
// One byte of a signal: the bits of `raw` that land in data[Byte], with every
// shift and mask a constant (can::put_bits() walks the field a bit at a time,
// a 64-bit shift included: 24 instructions a bit on the Cortex-M3).
template <uint8_t Start, uint8_t Length, uint8_t Byte>
inline void put_byte(uint8_t* data, uint64_t raw) {
  constexpr int kShift = int{Byte} * 8 - int{Start};  // field bit at the byte's bit 0
  constexpr int kLo = kShift < 0 ? -kShift : 0;       // first bit of the byte in the field
  constexpr int kHiEnd = int{Start} + int{Length} - int{Byte} * 8;
  constexpr int kHi = kHiEnd > 8 ? 8 : kHiEnd;        // one past the last
  constexpr uint8_t kMask = static_cast<uint8_t>(((1u << kHi) - 1u) & ~((1u << kLo) - 1u));
  const uint8_t bits = static_cast<uint8_t>(kShift >= 0 ? raw >> kShift : raw << -kShift);
  data[Byte] = static_cast<uint8_t>((data[Byte] & ~kMask) | (bits & kMask));
}
template <uint8_t Start, uint8_t Length, size_t... I>
inline void put_bytes(uint8_t* data, uint64_t raw, std::index_sequence<I...>) {
  (put_byte<Start, Length, static_cast<uint8_t>(Start / 8 + I)>(data, raw), ...);
}
}  // namespace detail

// Stores a raw value at a signal's bit position, as can::put_bits() does (the
// low `Length` bits of `raw`, the frame's other bits kept). The position is a
// template argument so that the message map's tables stay out of the image
// (pack_raw() reads them, and their range checks, at run time) and so that
// the store is a few constant shifts and masks per byte; callers bound the value.
template <uint8_t Start, uint8_t Length>
inline void put(can::CanFrame& f, uint64_t raw) {
  static_assert(Length >= 1 && Start + Length <= 64, "signal outside the frame");
  constexpr size_t kBytes = (Start + Length - 1) / 8 - Start / 8 + 1;
  detail::put_bytes<Start, Length>(f.data, raw, std::make_index_sequence<kBytes>{});
}

struct NodeCounters {
  uint32_t input_errors = 0;
  uint32_t can_tx_dropped = 0;
  uint32_t can_rx_lost = 0;
  uint32_t slot_overruns = 0;
};

enum class BeatState : uint8_t { Starting, Running };

class NodeBeat final : public rt::PolledMachine<NodeBeat, BeatState> {
 public:
  using State = BeatState;
  static constexpr const char* kName = "node.beat";
  static constexpr const char* kStateNames[] = {"Starting", "Running"};
  static const rt::Rule<NodeBeat, State> kTable[2];

  struct Hooks {
    void* context = nullptr;
    NodeCounters (*counters)(void* context) = nullptr;
    // 1 running, 2 degraded (heartbeat mode values); null: always running.
    uint8_t (*mode)(void* context) = nullptr;
  };

  NodeBeat(can::CanTx* tx, uint16_t heartbeat_id, uint16_t status_id, const char* instance_name = nullptr)
      : PolledMachine(instance_name, State::Starting), tx_(tx), heartbeat_id_(heartbeat_id), status_id_(status_id) {}

  void configure(uint32_t first_tick, uint8_t status_every, const Hooks& hooks) {
    first_tick_ = first_tick;
    status_every_ = status_every == 0 ? 1 : status_every;
    hooks_ = hooks;
  }

  uint32_t beats() const { return beats_; }
  uint32_t statuses() const { return statuses_; }

 private:
  void first() { send(0); }
  void next() { send(hooks_.mode != nullptr ? hooks_.mode(hooks_.context) : 1); }

  void send(uint8_t mode) {
    const uint32_t tick = current_release().tick;
    can::CanFrame hb;
    hb.id = heartbeat_id_;
    constexpr uint8_t kHeartbeatDlc = can::message(can::id::compass_heartbeat).dlc;
    constexpr uint8_t kStatusDlc = can::message(can::id::compass_status).dlc;
    namespace hbs = can::heartbeat;
    namespace sts = can::node_status;
    hb.dlc = kHeartbeatDlc;
    hb.time_us = tick * msg::kTickUs;
    const uint32_t uptime = (tick - first_tick_) / (1000000u / msg::kTickUs);
    put<hbs::node_time_us.start_bit, hbs::node_time_us.length>(hb, hb.time_us);
    put<hbs::uptime_s.start_bit, hbs::uptime_s.length>(hb, uptime > 65535u ? 65535u : uptime);  // saturates
    put<hbs::seq.start_bit, hbs::seq.length>(hb, beats_ & 0xFFu);                               // wraps
    put<hbs::mode.start_bit, hbs::mode.length>(hb, mode);
    tx_->send(hb);
    ++beats_;
    if (beats_ % status_every_ != 0 || hooks_.counters == nullptr) return;
    const NodeCounters c = hooks_.counters(hooks_.context);
    can::CanFrame st;
    st.id = status_id_;
    st.dlc = kStatusDlc;
    st.time_us = hb.time_us;
    // The counters wrap at 16 bits on the bus: the receiver differences them.
    put<sts::input_errors.start_bit, sts::input_errors.length>(st, c.input_errors & 0xFFFFu);
    put<sts::can_tx_dropped.start_bit, sts::can_tx_dropped.length>(st, c.can_tx_dropped & 0xFFFFu);
    put<sts::can_rx_lost.start_bit, sts::can_rx_lost.length>(st, c.can_rx_lost & 0xFFFFu);
    put<sts::slot_overruns.start_bit, sts::slot_overruns.length>(st, c.slot_overruns & 0xFFFFu);
    tx_->send(st);
    ++statuses_;
  }

  can::CanTx* tx_;
  uint16_t heartbeat_id_;
  uint16_t status_id_;
  uint32_t first_tick_ = 0;
  uint8_t status_every_ = 10;
  Hooks hooks_{};
  uint32_t beats_ = 0;
  uint32_t statuses_ = 0;
};

inline constexpr rt::Rule<NodeBeat, BeatState> NodeBeat::kTable[2] = {
    {State::Starting, State::Running, "first_beat", nullptr, &NodeBeat::first},
    {State::Running, State::Running, "beat", nullptr, &NodeBeat::next},
};

}  // namespace ugv::nodes
