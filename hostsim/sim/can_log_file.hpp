#pragma once
// can.log as the run goes, formatted and written by a thread of its own: the
// loop only copies each frame (24 bytes) into one of two chunks, and while it
// fills one the thread turns the other into candump lines (bus::CandumpWriter)
// and hands them to the kernel. The lines are those CandumpWriter writes, in
// the order the frames were added; close() writes the rest and waits.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hostsim/bus/candump.hpp"
#include "machines/can/can_frame.hpp"

namespace ugv::hostsim::sim {

class CanLogFile {
 public:
  // Creates or truncates the file; throws std::runtime_error naming it.
  explicit CanLogFile(const std::string& path, std::string channel = "can0", size_t chunk_frames = 4096);
  CanLogFile(const CanLogFile&) = delete;
  CanLogFile& operator=(const CanLogFile&) = delete;
  ~CanLogFile();  // closes, errors ignored: call close() to see them

  // A frame that ended on the bus at t_ns. Throws std::runtime_error once a
  // write has failed.
  void add(int64_t t_ns, const can::CanFrame& frame) {
    bus::CandumpFrame& r = filling_[filled_++];
    r.t_ns = t_ns;
    r.frame = frame;
    if (filled_ == filling_.size()) hand_over();
  }
  // Writes everything added, stops the thread and closes the file. Throws
  // std::runtime_error naming the file if anything could not be written.
  // Idempotent.
  void close();

 private:
  void hand_over();
  void write_loop();

  std::string path_;
  std::string channel_;
  std::optional<bus::CandumpWriter> writer_;  // opened by the thread, used by it alone
  std::vector<bus::CandumpFrame> filling_, writing_;
  size_t filled_ = 0;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  size_t job_ = 0;  // records of writing_ to be written, under mutex_
  bool stop_ = false;
  bool closed_ = false;
  std::string error_;  // what went wrong first, under mutex_
};

}  // namespace ugv::hostsim::sim
