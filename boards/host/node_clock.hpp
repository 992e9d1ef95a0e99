#pragma once
// A node's clock on Linux. The node counts base ticks from first_tick; its
// microsecond clock (what its frames carry, what the master stamps received
// frames with) is tick · tick_us. Tick first_tick began at epoch_us of
// CLOCK_REALTIME, and with a time scale K every tick lasts tick_us / K of wall
// time, so that K nodes and a plant told the same K run K times faster than the
// vehicle, together.
//
// A kernel receive stamp (SO_TIMESTAMP, CLOCK_REALTIME) maps to node time as
//   node_us = first_tick · tick_us + floor((stamp_us − epoch_us) · K)
// and a frame belongs to the first tick that starts at or after its node time:
// the frame is in the node's receive ring before that tick runs. Both are pure
// functions of the stamp, so a log of stamps replays the node exactly.
#include <cmath>
#include <cstdint>

namespace ugv::boards::host {

struct NodeClock {
  uint32_t first_tick = 0;
  int64_t epoch_us = 0;     // CLOCK_REALTIME when first_tick began
  double time_scale = 1.0;  // node seconds per wall second
  uint32_t tick_us = 1000;

  uint32_t node_us(int64_t stamp_us) const {
    const double elapsed = std::floor(static_cast<double>(stamp_us - epoch_us) * time_scale);
    return static_cast<uint32_t>(first_tick * tick_us + static_cast<uint32_t>(static_cast<int64_t>(elapsed)));
  }
  uint32_t tick_start_us(uint32_t tick) const { return tick * tick_us; }
  // The frame stamped node_us is delivered before `tick` runs.
  bool due_by(uint32_t node_us_stamp, uint32_t tick) const {
    return static_cast<int32_t>(node_us_stamp - tick_start_us(tick)) <= 0;
  }
};

}  // namespace ugv::boards::host
