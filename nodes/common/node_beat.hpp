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

#include "machines/can/can_tx.hpp"
#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"
#include "runtime/machine.hpp"
#include "msg/units.hpp"

namespace ugv::nodes {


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
    hb.time_us = tick * msg::kTickUs;
    can::Heartbeat h;
    h.node_time_us = hb.time_us;
    h.uptime_s = (tick - first_tick_) / (1000000u / msg::kTickUs);  // saturates on the bus
    h.seq = beats_;                                            // wraps
    h.mode = mode;
    can::encode(h, hb);
    tx_->send(hb);
    ++beats_;
    if (beats_ % status_every_ != 0 || hooks_.counters == nullptr) return;
    const NodeCounters c = hooks_.counters(hooks_.context);
    can::CanFrame st;
    st.id = status_id_;
    st.time_us = hb.time_us;
    // The counters wrap at 16 bits on the bus: the receiver differences them.
    can::encode(can::NodeStatus{c.input_errors, c.can_tx_dropped, c.can_rx_lost, c.slot_overruns}, st);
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
