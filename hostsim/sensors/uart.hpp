#pragma once
// The transmit side of a device's serial line: bytes queued at an instant leave
// one after another at the baud rate, each taking bits_per_byte bit times
// (10 for 8N1: start, 8 data, stop). A byte is delivered to the node's UART
// when its stop bit has ended, so a node polling at 1 kHz sees bytes arrive as
// on the bench: ~11.5 per millisecond at 115200 baud, ~1 per millisecond at
// 9600.
//
// Times are integer nanoseconds. Within a run of back-to-back bytes the k-th
// byte ends at run_start + ceil(k · bits · 1e9 / baud), computed from the run's
// start rather than accumulated, so no rounding builds up over hours.
#include <cstdint>
#include <deque>
#include <string_view>
#include <vector>

namespace ugv::hostsim::sensors {

class UartTx {
 public:
  explicit UartTx(uint32_t baud, uint32_t bits_per_byte = 10);

  // Bytes the device has ready at t_ns; they start once everything queued
  // before them has gone. t_ns must not decrease between calls.
  void send(std::string_view bytes, int64_t t_ns);
  // Appends every byte whose stop bit ended at or before t_ns (and, with
  // `bauds`, the rate each went out at: a receiver at another rate cannot
  // read it, and the rate changes between bytes of one delivery after SS).
  void deliver(int64_t t_ns, std::vector<uint8_t>& out, std::vector<uint32_t>* bauds = nullptr);
  // Drops what has not started by t_ns (a device that stops mid-stream); the
  // byte on the wire at t_ns still completes.
  void cut(int64_t t_ns);

  // Applies to bytes sent from now on (the device switches after its reply).
  void set_baud(uint32_t baud);
  uint32_t baud() const { return baud_; }
  // When the last queued byte will have left the line.
  int64_t idle_at_ns() const { return line_free_ns_; }
  bool idle(int64_t t_ns) const { return t_ns >= line_free_ns_; }
  size_t pending() const { return queue_.size(); }
  uint64_t bytes_sent() const { return bytes_sent_; }
  // Nanoseconds one byte occupies the line (rounded up).
  int64_t byte_time_ns() const;

 private:
  struct Byte {
    uint8_t value;
    uint32_t baud;
    int64_t done_ns;
  };
  int64_t end_of(uint64_t index_in_run) const;

  uint32_t baud_;
  uint32_t bits_;
  std::deque<Byte> queue_;
  int64_t run_start_ns_ = 0;
  uint64_t run_count_ = 0;
  int64_t line_free_ns_ = 0;
  uint64_t bytes_sent_ = 0;
};

// What a receiver set to `baud` takes of bytes delivered with their senders'
// rates: a byte sent at another rate is a framing error, not data. Appends the
// bytes taken to `out`; returns the framing errors.
template <class Out>
uint64_t take_at_baud(const std::vector<uint8_t>& bytes, const std::vector<uint32_t>& bauds, uint32_t baud,
                      Out& out) {
  uint64_t errors = 0;
  for (size_t i = 0; i < bytes.size(); ++i) {
    if (bauds[i] != baud) {
      ++errors;
      continue;
    }
    out.push_back(static_cast<typename Out::value_type>(bytes[i]));
  }
  return errors;
}

// A serial device as a node's board sees it.
class SerialDevice {
 public:
  virtual ~SerialDevice() = default;
  // Bytes the node sent, each fully received by the device at t_ns.
  virtual void receive(std::string_view bytes, int64_t t_ns) {
    (void)bytes;
    (void)t_ns;
  }
  // Runs the device up to t_ns and appends every byte it has put on the wire
  // by then. t_ns never decreases between calls.
  virtual void poll(int64_t t_ns, std::vector<uint8_t>& out) = 0;
  virtual uint32_t baud() const = 0;
};

}  // namespace ugv::hostsim::sensors
