#pragma once
// The Linux host board's CAN port: a CAN_RAW socket on a SocketCAN interface
// (can0 on a USB or PCIe adapter, vcan0 for tests), non-blocking.
//
// - Acceptance filters are the kernel's (CAN_RAW_FILTER), given as the id/mask
//   pairs of machines/can/can_rx.hpp, so the node only wakes for its frames.
// - Error frames (CAN_ERR_FLAG) are received and counted by class — bus-off,
//   controller problems, missing ACK, bus errors — never handed on as data.
// - Receive times come from the kernel (SO_TIMESTAMP): when the frame arrived,
//   not when the node got round to reading it.
// - Transmit back-pressure: when the interface queue is full (ENOBUFS) try_send
//   returns false and counts it; the node's CanTx keeps the frame queued and,
//   being a priority queue, sends the most urgent frame first once there is room,
//   so back-pressure delays the least urgent frames and loses none.
// Opening fails with an error that says why: the kernel has no CAN support, the
// interface does not exist, or it is down (`ip link set can0 up type can bitrate 500000`).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "machines/can/can_frame.hpp"
#include "machines/can/can_rx.hpp"
#include "machines/can/can_tx.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::boards::host {

// The kernel filters of a node from the message map: one exact filter for every
// message the node is a receiver of.
std::vector<can::IdFilter> message_map_filters(can::Node node);

struct SocketCanCounters {
  uint64_t sent = 0;
  uint64_t received = 0;
  uint64_t tx_backpressure = 0;  // ENOBUFS / EAGAIN: the frame stays in the node's queue
  uint64_t error_frames = 0;
  uint64_t bus_off = 0;
  uint64_t controller_errors = 0;  // rx/tx overflow, warning and passive levels
  uint64_t no_ack = 0;
  uint64_t bus_errors = 0;         // protocol violations (stuff, form, bit errors)
  // Dropped by the kernel for a full receive buffer (SO_RXQ_OVFL): known when the
  // next frame after the drops is read.
  uint64_t rx_dropped = 0;
  uint64_t not_classic = 0;        // extended, remote or FD frames: not on this vehicle's bus
};

class SocketCan {
 public:
  // Throws std::runtime_error naming the interface and the reason.
  SocketCan(const std::string& interface, const std::vector<can::IdFilter>& filters = {});
  ~SocketCan();
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;

  bool try_send(const can::CanFrame& frame);
  can::CanPort port() { return can::CanPort{this, &SocketCan::port_send}; }

  // The next data frame, if one is waiting: false when none is. Error frames met
  // on the way are counted and skipped. time_ns: the kernel's receive time
  // (CLOCK_REALTIME, ns since the epoch).
  bool receive(can::CanFrame& frame, int64_t& time_ns);

  const SocketCanCounters& counters() const { return counters_; }
  const std::string& interface() const { return interface_; }
  int fd() const { return fd_; }

  // Why a CAN socket cannot be opened here, or empty if it can (for tests and
  // for a clear message before a node starts).
  static std::string unavailable_reason(const std::string& interface);

 private:
  static bool port_send(void* self, const can::CanFrame& frame) {
    return static_cast<SocketCan*>(self)->try_send(frame);
  }
  void count_error(uint32_t can_id, const uint8_t* data);
  bool fill_batch();

  std::string interface_;
  int fd_ = -1;
  SocketCanCounters counters_{};
  uint32_t last_drop_count_ = 0;
  // Frames come from the kernel many at a time (recvmmsg): one system call
  // per tick instead of one per frame.
  struct Batch;
  std::unique_ptr<Batch> batch_;
};

}  // namespace ugv::boards::host
