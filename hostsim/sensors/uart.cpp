#include "hostsim/sensors/uart.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ugv::hostsim::sensors {

UartTx::UartTx(uint32_t baud, uint32_t bits_per_byte) : baud_(baud), bits_(bits_per_byte) {
  if (baud == 0 || bits_per_byte == 0) throw std::invalid_argument("uart: baud and bits per byte must be positive");
}

int64_t UartTx::end_of(uint64_t index_in_run) const {
  const unsigned __int128 num = static_cast<unsigned __int128>(index_in_run + 1) * bits_ * 1'000'000'000ull;
  return run_start_ns_ + static_cast<int64_t>((num + baud_ - 1) / baud_);
}

int64_t UartTx::byte_time_ns() const {
  return static_cast<int64_t>((static_cast<uint64_t>(bits_) * 1'000'000'000ull + baud_ - 1) / baud_);
}

void UartTx::send(std::string_view bytes, int64_t t_ns) {
  for (const char c : bytes) {
    if (t_ns >= line_free_ns_) {  // the line went idle: a new run starts now
      run_start_ns_ = t_ns;
      run_count_ = 0;
    }
    const int64_t done = end_of(run_count_++);
    line_free_ns_ = done;
    queue_.push_back({static_cast<uint8_t>(c), baud_, done});
  }
}

void UartTx::deliver(int64_t t_ns, std::vector<uint8_t>& out, std::vector<uint32_t>* bauds) {
  while (!queue_.empty() && queue_.front().done_ns <= t_ns) {
    out.push_back(queue_.front().value);
    if (bauds != nullptr) bauds->push_back(queue_.front().baud);
    queue_.pop_front();
    ++bytes_sent_;
  }
}

void UartTx::cut(int64_t t_ns) {
  const int64_t bt = byte_time_ns();
  while (!queue_.empty() && queue_.back().done_ns - bt >= t_ns) queue_.pop_back();
  line_free_ns_ = queue_.empty() ? std::min(line_free_ns_, t_ns) : queue_.back().done_ns;
  run_start_ns_ = line_free_ns_;
  run_count_ = 0;
}

void UartTx::set_baud(uint32_t baud) {
  if (baud == 0) throw std::invalid_argument("uart: baud must be positive");
  if (baud == baud_) return;
  baud_ = baud;
  // Later bytes form a new run at the new rate, starting when the line frees.
  run_start_ns_ = line_free_ns_;
  run_count_ = 0;
}

}  // namespace ugv::hostsim::sensors
