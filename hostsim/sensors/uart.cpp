#include "hostsim/sensors/uart.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ugv::hostsim::sensors {

UartTx::UartTx(uint32_t baud, uint32_t bits_per_byte)
    : baud_(baud), bits_(bits_per_byte), bit_ns_(static_cast<uint64_t>(bits_per_byte) * 1'000'000'000ull) {
  if (baud == 0 || bits_per_byte == 0) throw std::invalid_argument("uart: baud and bits per byte must be positive");
}

int64_t UartTx::end_of(const Run& r, uint64_t index_in_run) const {
  const unsigned __int128 num = static_cast<unsigned __int128>(index_in_run + 1) * bit_ns_;
  if (num <= UINT64_MAX - r.baud) {  // the common case, without a 128-bit division
    return r.start_ns + static_cast<int64_t>((static_cast<uint64_t>(num) + r.baud - 1) / r.baud);
  }
  return r.start_ns + static_cast<int64_t>((num + r.baud - 1) / r.baud);
}

uint64_t UartTx::ended_by(const Run& r, int64_t t_ns) const {
  // ceil((k + 1) · bit_ns / baud) <= d  <=>  (k + 1) · bit_ns <= d · baud
  if (t_ns < r.start_ns) return 0;
  const unsigned __int128 budget = static_cast<unsigned __int128>(t_ns - r.start_ns) * r.baud;
  if (budget <= UINT64_MAX) return static_cast<uint64_t>(budget) / bit_ns_;
  return static_cast<uint64_t>(budget / bit_ns_);
}

int64_t UartTx::byte_time_ns() const {
  return static_cast<int64_t>((bit_ns_ + baud_ - 1) / baud_);
}

void UartTx::find_next_end() {
  next_end_ns_ = kNever;
  for (const Run& r : runs_) {
    if (r.delivered < r.queued) {
      next_end_ns_ = end_of(r, r.delivered);
      return;
    }
  }
}

void UartTx::send(std::string_view bytes, int64_t t_ns) {
  if (bytes.empty()) return;
  // Every byte of one call is ready at t_ns: only the first can find the line idle.
  if (t_ns >= line_free_ns_) {  // the line went idle: a new run starts now
    run_start_ns_ = t_ns;
    run_count_ = 0;
  }
  if (run_count_ == 0) runs_.push_back({run_start_ns_, baud_, 0, 0});
  Run& r = runs_.back();
  const bool none_waiting = pending() == 0;
  const auto* first = reinterpret_cast<const uint8_t*>(bytes.data());
  bytes_.insert(bytes_.end(), first, first + bytes.size());  // a copy of the bytes, not a conversion of each
  r.queued += bytes.size();
  run_count_ += bytes.size();
  line_free_ns_ = end_of(r, r.queued - 1);
  if (none_waiting) next_end_ns_ = end_of(r, r.delivered);
}

void UartTx::deliver(int64_t t_ns, std::vector<uint8_t>& out, std::vector<uint32_t>* bauds) {
  take_ended(t_ns, [&](const uint8_t* first, size_t n, uint32_t baud) {
    out.insert(out.end(), first, first + n);
    if (bauds != nullptr) bauds->insert(bauds->end(), n, baud);
  });
}

void UartTx::cut(int64_t t_ns) {
  const int64_t bt = byte_time_ns();
  while (!runs_.empty()) {
    Run& r = runs_.back();
    while (r.queued > r.delivered && end_of(r, r.queued - 1) - bt >= t_ns) {
      --r.queued;
      bytes_.pop_back();
    }
    if (r.queued > r.delivered || runs_.size() == 1) break;
    runs_.pop_back();
  }
  int64_t last_end = kNever;
  for (auto it = runs_.rbegin(); it != runs_.rend(); ++it) {
    if (it->queued > it->delivered) {
      last_end = end_of(*it, it->queued - 1);
      break;
    }
  }
  line_free_ns_ = last_end == kNever ? std::min(line_free_ns_, t_ns) : last_end;
  run_start_ns_ = line_free_ns_;
  run_count_ = 0;
  find_next_end();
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
