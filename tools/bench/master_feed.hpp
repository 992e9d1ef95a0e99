#pragma once
// The master node's board on Linux, without its I/O: what the SocketCAN
// runner (`ugv node master`) and the replay of its log (`ugv replay`) share, so
// that both hand the node the same frames at the same ticks.
//
// - Each received frame is put on the master's clock by its kernel stamp
//   (boards/host/node_clock.hpp) and held until the first tick that starts at
//   or after that time; then drive frames (plant_encoders) go to the PlantLink,
//   every other frame into the node's receive ring — as many as it has room
//   for; the rest wait for the next tick (a host that fell behind catches up
//   late rather than losing frames). The rule depends on the node alone, so a
//   replay of the log delivers at the same ticks.
// - The node's Board reads encoders from, and writes duties to, the PlantLink;
//   duties leave through drive_port.
// The node itself is a single instance (static storage): one feed per process.
#include <cstdint>
#include <deque>

#include "boards/host/node_clock.hpp"
#include "boards/host/plant_link.hpp"
#include "machines/can/can_frame.hpp"
#include "nodes/master/master_node.hpp"

namespace ugv::tools::bench {

class MasterFeed {
 public:
  MasterFeed(const boards::host::NodeClock& clock, can::CanPort drive_port);
  MasterFeed(const MasterFeed&) = delete;
  MasterFeed& operator=(const MasterFeed&) = delete;

  // Starts the node (nodes/master start()) on the clock's first tick.
  void start(can::CanPort port, const nodes::master::Config& config);
  // A frame the board received, with the kernel's stamp (CLOCK_REALTIME µs),
  // read before `read_tick` runs. True when that is later than the tick the
  // stamp makes it due at (the log notes it, for a replay).
  bool receive(const can::CanFrame& frame, int64_t stamp_us, uint32_t read_tick);
  // Delivers the frames due by `tick`, runs the node's tick, sends waiting duties.
  void run_tick(uint32_t tick, uint32_t now_tick);

  const boards::host::NodeClock& clock() const { return clock_; }
  const boards::host::PlantLink& link() const { return link_; }
  size_t waiting() const { return pending_.size(); }
  // Ticks at which due frames waited for room in the receive ring.
  uint64_t ticks_held() const { return ticks_held_; }

 private:
  boards::host::NodeClock clock_;
  boards::host::PlantLink link_;
  std::deque<can::CanFrame> pending_;
  uint64_t ticks_held_ = 0;
};

}  // namespace ugv::tools::bench
