#pragma once
// A pseudo-terminal standing in for a sensor's serial cable: the plant writes
// the sensor's bytes into the master side and reads what the node sends back;
// the node opens the slave side (/dev/pts/N, or a link to it) as it would open
// /dev/ttyUSB0, with boards/host's SerialPort.
//
// - The slave is put in raw mode at once (no echo, no line discipline), so
//   that nothing the plant writes comes back as if the node had sent it, and
//   the plant keeps the slave open itself, so a node that closes and reopens
//   the port does not hang the line up.
// - A pty has no bit rate, but it keeps the termios the node set on the slave;
//   line_baud() reads it from the master side, and the plant drops a byte sent
//   at another rate than the node's UART's as a framing error, as a real line
//   would (the LRF switches to 750000 baud with SS; a node still at 115200
//   cannot read it).
// - Non-blocking both ways: a full buffer (nobody reading) takes fewer bytes;
//   the caller keeps the rest.
#include <cstddef>
#include <cstdint>
#include <string>

namespace ugv::hostsim::plant {

class Pty {
 public:
  // Opens a pair; with a non-empty link_path, also makes that path a symbolic
  // link to the slave (replacing an old link, never a file). Throws
  // std::runtime_error naming what failed.
  explicit Pty(const std::string& name, const std::string& link_path = "");
  ~Pty();
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  const std::string& name() const { return name_; }
  const std::string& slave_path() const { return slave_path_; }
  const std::string& link_path() const { return link_path_; }
  // The path a node should open: the link if there is one.
  const std::string& device() const { return link_path_.empty() ? slave_path_ : link_path_; }

  size_t write_some(const uint8_t* data, size_t size);
  size_t read_some(uint8_t* out, size_t max);
  // The bit rate of the node's end (its termios), 0 if it cannot be read.
  uint32_t line_baud() const;

 private:
  std::string name_;
  std::string slave_path_;
  std::string link_path_;
  int master_fd_ = -1;
  int slave_fd_ = -1;
};

}  // namespace ugv::hostsim::plant
