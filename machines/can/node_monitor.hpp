#pragma once
// NodeMonitor: one remote node as the receiving node sees it through its
// heartbeats — alive or not, the mode it reports, and how its clock maps to ours.
// Polled in the CAN receive slot right after CanRx, whose handler feeds it.
//
//   ┌─────────┐  heard   ┌───────┐  lost (no heartbeat for lost_ticks)  ┌──────┐
//   │ Unknown │────────▶│ Alive │────────────────────────────────────▶│ Lost │
//   └─────────┘          └───────┘◀────────────────────────────────────└──────┘
//                          │   ▲              back (a heartbeat)
//                 rebooted └───┘ (mode "starting" after the first heartbeat,
//                                 or its clock jumped)
//
// Clock. A heartbeat carries the sender's clock when it was queued (node_time_us);
// the receiving board stamps its arrival on our clock (frame.time_us). A sample
// o = rx_us − node_time_us is the true offset plus the queueing and transmission
// delay, never less; so the smallest sample of the last kWindow heartbeats is the
// estimate (a minimum-delay filter: a heartbeat that left at once is late by its
// ~0.25 ms on the wire only). kWindow = 8 heartbeats is 0.8 s, in which a 100 ppm
// crystal difference moves the offset by 80 us, a tenth of a base tick. A reboot
// or a sample further than jump_us from the estimate (the sender's clock was
// reset) starts the window afresh. The offset is modulo 2^32 like the clocks.
#include <cstdint>

#include "machines/can/can_frame.hpp"
#include "runtime/machine.hpp"

namespace ugv::can {

enum class NodeMonitorState : uint8_t { Unknown, Alive, Lost };

class NodeMonitor final : public rt::PolledMachine<NodeMonitor, NodeMonitorState> {
 public:
  using State = NodeMonitorState;
  static constexpr const char* kName = "can.node_monitor";
  static constexpr const char* kStateNames[] = {"Unknown", "Alive", "Lost"};
  static const rt::Rule<NodeMonitor, State> kTable[4];
  static constexpr uint8_t kWindow = 8;
  static constexpr uint8_t kModeStarting = 0;

  // lost_ticks: 3.5 heartbeat periods at 100 ms and a 1 ms tick.
  explicit NodeMonitor(const char* instance_name = nullptr, uint32_t lost_ticks = 350,
                       uint32_t jump_us = 100000)
      : PolledMachine(instance_name, State::Unknown), lost_ticks_(lost_ticks), jump_us_(jump_us) {}

  // A heartbeat frame of this node, time_us stamped on arrival by our board.
  void on_heartbeat(const CanFrame& frame);
  static void on_frame(void* self, const CanFrame& frame) {
    static_cast<NodeMonitor*>(self)->on_heartbeat(frame);
  }

  bool alive() const { return state() == State::Alive; }
  bool clock_known() const { return samples_ != 0; }
  // The sender's clock reading as ours (meaningful once clock_known()).
  uint32_t to_local_us(uint32_t node_us) const { return node_us + offset_us_; }
  uint32_t offset_us() const { return offset_us_; }
  uint8_t mode() const { return mode_; }
  uint32_t uptime_s() const { return uptime_s_; }
  uint32_t heartbeats() const { return heartbeats_; }
  uint32_t reboots() const { return reboots_; }
  uint32_t clock_jumps() const { return jumps_; }
  uint32_t seq_gaps() const { return seq_gaps_; }  // heartbeats missed (sequence skipped)
  uint32_t malformed() const { return malformed_; }

  void on_release();

 private:
  bool heard() { return heard_; }
  bool rebooted() { return rebooted_; }
  bool silent() { return static_cast<uint32_t>(now_ - last_rx_tick_) > lost_ticks_; }
  void restart_window();
  void estimate();

  uint32_t lost_ticks_;
  uint32_t jump_us_;
  uint32_t window_[kWindow] = {};
  uint8_t samples_ = 0;  // in the window, up to kWindow
  uint8_t next_ = 0;
  uint32_t offset_us_ = 0;
  uint8_t mode_ = kModeStarting;
  uint8_t last_seq_ = 0;
  uint32_t uptime_s_ = 0;
  uint32_t now_ = 0;
  uint32_t last_rx_tick_ = 0;
  bool heard_pending_ = false;     // fed since the last release
  bool rebooted_pending_ = false;
  bool heard_ = false;     // what this release's rules read
  bool rebooted_ = false;
  uint32_t heartbeats_ = 0;
  uint32_t reboots_ = 0;
  uint32_t jumps_ = 0;
  uint32_t seq_gaps_ = 0;
  uint32_t malformed_ = 0;
};

inline constexpr rt::Rule<NodeMonitor, NodeMonitorState> NodeMonitor::kTable[4] = {
    {State::Unknown, State::Alive, "heard", &NodeMonitor::heard, nullptr},
    {State::Alive, State::Alive, "rebooted", &NodeMonitor::rebooted, nullptr},
    {State::Alive, State::Lost, "lost", &NodeMonitor::silent, nullptr},
    {State::Lost, State::Alive, "back", &NodeMonitor::heard, nullptr},
};

}  // namespace ugv::can
