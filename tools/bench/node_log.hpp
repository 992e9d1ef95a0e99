#pragma once
// The candump log a node writes on a bench (`ugv node NAME --log FILE`,
// `ugv plant --log FILE`): every frame it sends and every frame it receives,
// stamped with CLOCK_REALTIME as candump stamps them (received frames with the
// kernel's receive stamp, sent frames when the kernel took them), so logs
// recorded on several computers line up. Who sent a frame follows from its id
// (the message map names one sender per message).
//
// The first line is a comment (candump's tools skip lines that do not start
// with '('; hostsim's reader skips '#') that records the node's clock, so that
// the log can be replayed tick for tick (`ugv replay`):
//   # ugv node master on vcan0: first_tick=1 epoch_us=1702512345123456 time_scale=2 tick_us=1000 vehicle=FILE scenario=FILE
// (the vehicle's path with blanks and '%' as %20 and %25; the scenario's is the
// rest of the line)
// (boards/host/node_clock.hpp: how a stamp maps to the node's clock.)
//
// A frame the node read later than the tick its stamp makes it due at (the
// kernel stamped it, then put it in the socket only after the node had looked:
// a loaded computer defers that work) is preceded by
//   # read at tick N
// so that a replay hands it to the node at the tick the live node got it.
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "boards/host/node_clock.hpp"
#include "hostsim/bus/candump.hpp"
#include "machines/can/can_frame.hpp"

namespace ugv::tools::bench {

struct NodeLogHeader {
  std::string node;       // master, compass, gps_lrf, plant
  std::string interface;  // can0, vcan0 …
  boards::host::NodeClock clock;
  std::string vehicle;    // the master's vehicle file; empty: not recorded (older logs)
  std::string scenario;   // the master's scenario file; empty: the default mission
};

std::string format_header(const NodeLogHeader& h);
// The header of a log file: nothing if its first line is not one; throws
// std::runtime_error naming the file for a header that is malformed or a file
// that cannot be read.
std::optional<NodeLogHeader> read_header(const std::string& path);

struct NodeLogRecord {
  int64_t t_ns = 0;
  can::CanFrame frame;
  std::optional<uint32_t> read_tick;  // read later than it was due: at this tick
};
// Every frame of a node log (or of any candump log), with the read ticks its
// notes give. Throws std::runtime_error (hostsim::bus::CandumpError for a bad
// line) naming the file.
std::vector<NodeLogRecord> read_node_log(const std::string& path);

class NodeLog {
 public:
  // Creates or truncates the file; throws std::runtime_error naming it.
  NodeLog(const std::string& path, const NodeLogHeader& header);
  void write(const can::CanFrame& frame, int64_t realtime_ns);
  // The next frame written was read at this tick, after the tick it was due at.
  void note_read_tick(uint32_t tick);
  void flush();
  uint64_t lines() const { return writer_.lines_written(); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream file_;
  hostsim::bus::CandumpWriter writer_;
};

}  // namespace ugv::tools::bench
