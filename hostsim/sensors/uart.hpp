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
#include <cstddef>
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
  // The same bytes as a receiver set to `receiver_baud` takes them (as
  // take_at_baud() does with deliver()'s rates): those sent at another rate
  // are framing errors, counted in the result and not appended.
  template <class Out>
  uint64_t deliver_at(int64_t t_ns, uint32_t receiver_baud, Out& out);
  // Drops what has not started by t_ns (a device that stops mid-stream); the
  // byte on the wire at t_ns still completes.
  void cut(int64_t t_ns);

  // Applies to bytes sent from now on (the device switches after its reply).
  void set_baud(uint32_t baud);
  uint32_t baud() const { return baud_; }
  // When the last queued byte will have left the line.
  int64_t idle_at_ns() const { return line_free_ns_; }
  bool idle(int64_t t_ns) const { return t_ns >= line_free_ns_; }
  size_t pending() const { return bytes_.size() - head_; }
  uint64_t bytes_sent() const { return bytes_sent_; }
  // Nanoseconds one byte occupies the line (rounded up).
  int64_t byte_time_ns() const;

 private:
  // Bytes sent back to back at one rate from start_ns: the k-th (from 0) ends
  // at start_ns + ceil((k + 1) · bits · 1e9 / baud). Only the counts are kept;
  // the bytes themselves are in bytes_, in order.
  struct Run {
    int64_t start_ns;
    uint32_t baud;
    uint64_t queued;     // bytes of the run sent so far
    uint64_t delivered;  // of which delivered (the rest are in bytes_)
  };
  static constexpr int64_t kNever = INT64_MAX;
  int64_t end_of(const Run& r, uint64_t index_in_run) const;
  // Bytes of the run ended by t_ns (queued or not).
  uint64_t ended_by(const Run& r, int64_t t_ns) const;
  // Hands the bytes ended by t_ns to emit(first, count, baud), in order.
  template <class Emit>
  void take_ended(int64_t t_ns, Emit&& emit);
  void find_next_end();

  uint32_t baud_;
  uint32_t bits_;
  uint64_t bit_ns_;  // bits per byte · 1e9: a byte's time is bit_ns_ / baud
  std::deque<Run> runs_;  // back: the run bytes are added to while run_count_ > 0
  std::vector<uint8_t> bytes_;  // undelivered bytes from head_ on
  size_t head_ = 0;
  int64_t next_end_ns_ = kNever;  // when the oldest undelivered byte ends
  int64_t run_start_ns_ = 0;
  uint64_t run_count_ = 0;  // bytes in the current run; 0: the next byte starts one
  int64_t line_free_ns_ = 0;
  uint64_t bytes_sent_ = 0;
};

template <class Emit>
void UartTx::take_ended(int64_t t_ns, Emit&& emit) {
  if (t_ns < next_end_ns_) return;  // most ticks: nothing has ended
  while (!runs_.empty()) {
    Run& r = runs_.front();
    if (r.delivered < r.queued) {
      const uint64_t ended = ended_by(r, t_ns);
      if (ended <= r.delivered) break;
      const uint64_t n = (ended < r.queued ? ended : r.queued) - r.delivered;
      emit(bytes_.data() + head_, static_cast<size_t>(n), r.baud);
      head_ += static_cast<size_t>(n);
      r.delivered += n;
      bytes_sent_ += n;
      if (r.delivered < r.queued) break;
    }
    if (runs_.size() == 1) break;  // the current run may still grow
    runs_.pop_front();
  }
  if (head_ == bytes_.size()) {
    bytes_.clear();
    head_ = 0;
  } else if (head_ >= 4096 && head_ * 2 >= bytes_.size()) {
    bytes_.erase(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  find_next_end();
}

template <class Out>
uint64_t UartTx::deliver_at(int64_t t_ns, uint32_t receiver_baud, Out& out) {
  uint64_t errors = 0;
  take_ended(t_ns, [&](const uint8_t* first, size_t n, uint32_t baud) {
    if (baud != receiver_baud) {
      errors += n;
      return;
    }
    out.insert(out.end(), first, first + n);
  });
  return errors;
}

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
