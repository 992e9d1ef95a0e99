#pragma once
// The simulated CAN bus: one classic CAN 2.0A segment shared by every node of a
// hostsim run, with arbitration, exact frame lengths and bus-load statistics.
//
// Model
// - Each attached node owns a transmit FIFO of `mailboxes` entries (bxCAN with
//   TXFP = 1, the CanTx board contract): frames leave in the order they were
//   loaded, so a FIFO head with a high id blocks the frames behind it even if
//   they have lower ids. Priority between frames of one node is CanTx's job.
// - A mailbox stays occupied until its frame has ended on the wire (the
//   controller frees it on TXOK), so the frame being transmitted counts
//   against its node's mailboxes.
// - When the bus is idle and at least one FIFO head is waiting, arbitration
//   takes place among the heads loaded at or before that instant: the lowest id
//   wins; equal ids (two senders of one id: a fault of the message map) go to the
//   lower node index. A frame loaded while another is on the wire waits for the
//   end of that frame: no preemption.
// - A frame occupies can::bus_bits(frame) bit times (stuff bits and the 3-bit
//   intermission included), i.e. ceil(bits * 1e9 / bitrate) ns: exactly 2000 ns a
//   bit at 500 kbit/s. Each frame's duration is rounded on its own, so at bit
//   rates that do not divide 1e9 a frame lasts at most 1 ns more than its bits.
// - The bus is error-free and every frame is acknowledged: no error frames, no
//   retransmissions, no bus-off.
// - A frame is delivered to every other node (never to its sender) at its end
//   instant, end_ns = start_ns + duration, intermission included. That is 3 bit
//   times after a controller would signal it; at 6 us against 1 ms node ticks,
//   it errs on the late side only.
//
// Time
// - Integer nanoseconds of simulation time, from BusParams::start_ns on; nothing
//   here reads a wall clock, so a run is reproducible bit for bit.
// - advance_to(t) delivers every frame whose end is at or before t and starts
//   every transmission whose arbitration instant is before t. A transmission whose
//   arbitration instant is exactly t starts in a later call (with start_ns = t),
//   so frames loaded during the tick at t still take part in it.
// - try_send() stamps a frame as loaded at now_ns(): after advance_to(t) that is
//   t, so a node's try_send during the tick at t counts as loaded at t. A receiver
//   that transmits from inside its callback loads at the delivery instant.
// - frame.time_us is passed through untouched (what the sender put there); the
//   receiver gets the delivery instant as t_ns and stamps its own clock from it.
//
// Statistics: frames and bits per id and per node, latency per id (loaded into a
// mailbox → end of frame), bus load overall and per fixed window. Busy time counts
// the elapsed part of a frame that is still on the wire.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hostsim/bus/frame_bits.hpp"
#include "machines/can/can_frame.hpp"
#include "machines/can/can_tx.hpp"

namespace ugv::hostsim::bus {

struct BusParams {
  uint32_t bitrate = 500000;  // bit/s
  std::string channel = "can0";
  int64_t start_ns = 0;                  // where elapsed time and the first load window begin
  int64_t load_window_ns = 100'000'000;  // width of the windows the peak load is taken over
};

// One frame as it was on the wire, for loggers and tests.
struct Delivered {
  can::CanFrame frame;
  int sender = -1;  // node index
  int64_t start_ns = 0;
  int64_t end_ns = 0;  // start_ns + duration; when receivers got it
  int64_t loaded_ns = 0;
};

struct IdStats {
  uint16_t id = 0;
  int sender = -1;              // the first node seen sending this id
  bool several_senders = false;  // another node sent it too: the message map is broken
  uint64_t frames = 0;
  uint64_t bits = 0;
  int64_t busy_ns = 0;  // bus time of its frames
  int64_t latency_min_ns = 0;
  int64_t latency_max_ns = 0;
  int64_t latency_total_ns = 0;
  double latency_mean_ns() const {
    return frames == 0 ? 0.0 : static_cast<double>(latency_total_ns) / static_cast<double>(frames);
  }
};

struct NodeStats {
  std::string name;
  size_t mailboxes = 0;
  uint64_t frames_sent = 0;  // ended on the wire
  uint64_t bits_sent = 0;
  uint64_t frames_received = 0;
  uint64_t refused_full = 0;     // try_send with every mailbox occupied
  uint64_t refused_invalid = 0;  // try_send of a frame that is not can::valid
};

class CanBus {
 public:
  using Receiver = std::function<void(const can::CanFrame& frame, int64_t t_ns)>;
  using Observer = std::function<void(const Delivered&)>;

  // Throws std::invalid_argument for a zero bit rate or a window that is not positive.
  explicit CanBus(BusParams params = {});
  CanBus(const CanBus&) = delete;  // ports point into the bus
  CanBus& operator=(const CanBus&) = delete;
  ~CanBus();

  // Returns the node's index (0, 1, … in attach order). `rx` may be empty for a node
  // that only transmits. Not allowed from inside a callback.
  int attach(std::string name, Receiver rx, size_t mailboxes = 3);
  // The board side of the node's CanTx; valid as long as the bus lives.
  can::CanPort port(int node);
  // Loads the frame into the node's FIFO at now_ns(); false when every mailbox is
  // occupied, the frame is not can::valid or there is no such node. Never throws:
  // CanTx, which calls it through the port, is built without exceptions.
  bool try_send(int node, const can::CanFrame& frame);

  // Runs the bus up to t_ns (see the header comment); t_ns must not decrease.
  void advance_to(int64_t t_ns);
  // Called at the end of every frame, before the receivers.
  void set_observer(Observer observer) { observer_ = std::move(observer); }

  int64_t now_ns() const { return now_ns_; }
  bool idle() const { return !on_wire_.has_value(); }
  const BusParams& params() const { return params_; }
  // Nanoseconds the bus is occupied by `bits` bit times.
  int64_t duration_ns(uint32_t bits) const;

  size_t node_count() const { return nodes_.size(); }
  // Frames in the node's mailboxes, the one on the wire included.
  size_t pending(int node) const;
  size_t free_mailboxes(int node) const;

  // Statistics up to now_ns().
  int64_t elapsed_ns() const { return now_ns_ - params_.start_ns; }
  int64_t busy_ns() const;
  double load() const;  // busy / elapsed; 0 before any time has passed
  // Load of each window that has fully elapsed, in time order.
  std::vector<double> window_loads() const;
  double peak_window_load() const;        // 0 before the first window has elapsed
  int64_t peak_window_start_ns() const;   // start of the first window with the peak load
  uint64_t frames() const { return frames_; }
  const std::map<uint16_t, IdStats>& id_stats() const { return id_stats_; }
  NodeStats node_stats(int node) const;
  // A table for humans: totals, then one line per id, then one per node.
  std::string format_stats() const;

 private:
  struct Loaded {
    can::CanFrame frame;
    int64_t loaded_ns;
  };
  class Mailboxes;
  struct Node;
  struct OnWire {
    int node;
    int64_t start_ns;
    int64_t end_ns;
    uint16_t bits;  // counted once, when the frame starts (hostsim/bus/frame_bits.hpp)
  };

  static bool port_try_send(void* context, const can::CanFrame& frame);
  Node& node_at(int node);
  const Node& node_at(int node) const;
  // Starts the winner of the arbitration that the waiting heads imply, if that
  // instant is before `limit_ns`; false when nothing starts.
  bool start_next(int64_t limit_ns);
  void finish_on_wire();
  void add_busy(int64_t start_ns, int64_t end_ns);

  BusParams params_;
  std::vector<std::unique_ptr<Node>> nodes_;
  Observer observer_;
  int64_t now_ns_;
  int64_t idle_since_ns_;
  std::optional<OnWire> on_wire_;
  bool in_callback_ = false;

  BusBitsMemo bus_bits_;
  size_t queued_ = 0;  // frames in all mailboxes, the one on the wire included
  std::array<int64_t, 256> frame_ns_{};  // duration_ns(bits) by bits
  uint64_t frames_ = 0;
  int64_t busy_committed_ns_ = 0;         // whole frames started so far, including any on the wire
  std::vector<int64_t> window_busy_ns_;  // the same, split over the load windows
  size_t window_ = 0;                    // the window the last frame ended in
  int64_t window_start_ns_;
  std::map<uint16_t, IdStats> id_stats_;
  std::array<IdStats*, can::kMaxStandardId + 1> id_slot_{};  // into id_stats_ (map nodes stay put)
};

}  // namespace ugv::hostsim::bus
