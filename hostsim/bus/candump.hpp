#pragma once
// CAN logs in the can-utils log file format (`candump -l`, read by canplayer,
// log2asc and most CAN tools), so a simulated run can be replayed onto a real or
// virtual SocketCAN interface and a bench recording fed back to the simulation.
//
//   (0000000001.500000) can0 123#11223344
//   (seconds.microseconds) interface id#data
//
// - Seconds zero-padded to 10 digits as candump writes them, exactly 6 decimals.
// - Standard ids as 3 uppercase hex digits; data bytes as uppercase hex pairs, no
//   separators; an empty payload is `123#`.
// - Time: the line's timestamp is epoch_offset_ns + t_ns, t_ns being simulation
//   time. With the default offset 0 the log shows simulation seconds. Writing
//   truncates to the microsecond (as a kernel timeval does); reading gives
//   t_ns = timestamp - epoch_offset_ns, a whole number of microseconds.
// - A bus logger writes each frame at its end of frame (Delivered::end_ns), which is
//   when candump on a real bus would stamp it.
// - Reading is strict, since a log that is misread silently feeds the simulation
//   wrong data: anything but a classic data frame with an 11-bit id is refused
//   (extended ids, remote frames, CAN FD frames, error frames), and so is any
//   malformed field, with a CandumpError naming the line and what is wrong. Only the
//   readers (CandumpReader, read_candump) skip blank lines and lines starting with '#'.
// - CanFrame::time_us is not in the format: written frames lose it, read frames have 0.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "machines/can/can_frame.hpp"

namespace ugv::hostsim::bus {

struct Delivered;

struct CandumpRecord {
  int64_t t_ns = 0;
  std::string channel;
  can::CanFrame frame;  // time_us = 0
};

// A malformed or unsupported line; what() is "candump line N: <what is wrong>".
class CandumpError : public std::runtime_error {
 public:
  CandumpError(size_t line_no, const std::string& problem);
  size_t line_no() const { return line_no_; }

 private:
  size_t line_no_;
};

// One log line, without the newline. Throws std::invalid_argument when the frame is
// not can::valid, the channel is empty or holds white space, or the timestamp would
// be negative.
std::string format_candump_line(int64_t t_ns, std::string_view channel, const can::CanFrame& frame,
                                int64_t epoch_offset_ns = 0);

// Parses one line (no newline; a trailing '\r' is accepted). Throws CandumpError.
CandumpRecord parse_candump_line(std::string_view line, size_t line_no, int64_t epoch_offset_ns = 0);

// A frame with the simulation time it is logged at.
struct CandumpFrame {
  int64_t t_ns = 0;
  can::CanFrame frame;
};

// The digits of the whole seconds last formatted.
struct CandumpSeconds {
  uint64_t value = UINT64_MAX;
  char digits[10] = {};
};

// format_candump_line() into out, which holds 41 bytes + channel.size(); returns
// the line's length. The channel is not checked.
size_t format_candump_into(char* out, int64_t t_ns, std::string_view channel, const can::CanFrame& frame,
                           int64_t epoch_offset_ns, CandumpSeconds& seconds);

class CandumpWriter {
 public:
  explicit CandumpWriter(std::ostream& out, std::string channel = "can0", int64_t epoch_offset_ns = 0);
  // Creates or truncates the file; throws std::runtime_error naming the path when it
  // cannot be opened.
  explicit CandumpWriter(const std::string& path, std::string channel = "can0", int64_t epoch_offset_ns = 0);
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;

  // Throws std::runtime_error when the stream fails (disk full, closed pipe).
  void write(int64_t t_ns, const can::CanFrame& frame);
  // Lines in order, handed to the stream a thousand at a time.
  void write(const CandumpFrame* frames, size_t count);
  // A frame seen on the simulated bus, stamped at its end of frame.
  void write(const Delivered& delivered);
  void flush();
  uint64_t lines_written() const { return lines_; }

 private:
  void check_channel_once(const can::CanFrame& frame);

  static constexpr size_t kFileBufferBytes = 64 * 1024;
  std::unique_ptr<char[]> file_buffer_;  // the file's stream buffer; outlives file_
  std::ofstream file_;
  std::ostream* out_;
  std::string where_;  // the path, or "stream", for error messages
  std::string channel_;
  int64_t epoch_offset_ns_;
  uint64_t lines_ = 0;
  bool channel_checked_ = false;
  CandumpSeconds seconds_;
  std::string line_;  // the formatted lines of one write to the stream
};

class CandumpReader {
 public:
  explicit CandumpReader(std::istream& in, int64_t epoch_offset_ns = 0);
  // Throws std::runtime_error naming the path when it cannot be opened.
  explicit CandumpReader(const std::string& path, int64_t epoch_offset_ns = 0);
  CandumpReader(const CandumpReader&) = delete;
  CandumpReader& operator=(const CandumpReader&) = delete;

  // The next frame, or nothing at the end of the input. Throws CandumpError.
  std::optional<CandumpRecord> next();
  // The number of the line last read (1-based).
  size_t line_no() const { return line_no_; }

 private:
  std::ifstream file_;
  std::istream* in_;
  int64_t epoch_offset_ns_;
  size_t line_no_ = 0;
};

std::vector<CandumpRecord> read_candump(std::istream& in, int64_t epoch_offset_ns = 0);
std::vector<CandumpRecord> read_candump_file(const std::string& path, int64_t epoch_offset_ns = 0);

}  // namespace ugv::hostsim::bus
