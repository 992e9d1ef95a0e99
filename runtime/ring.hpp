#pragma once
// Single-producer single-consumer lock-free ring (the IsoMax serial "background
// buffers"): an interrupt pushes, a machine pops. A push into a full ring is
// refused and counted; nothing is ever overwritten.
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "runtime/machine.hpp"

namespace ugv::rt {

template <class T, size_t N>
class Ring final : public Inbox<T> {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "Ring capacity must be a power of two");
  static_assert(N <= (size_t{1} << 31), "Ring capacity too large for 32-bit indices");

 public:
  static constexpr size_t kCapacity = N;

  // Producer side (interrupt context).
  bool push(const T& item) {
    const uint32_t head = head_.load(std::memory_order_relaxed);
    const uint32_t tail = tail_.load(std::memory_order_acquire);
    if (head - tail == N) {
      overflows_.store(overflows_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return false;
    }
    slots_[head & (N - 1)] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Producer side: n items in order, as n push() calls would take them (those
  // that find the ring full are refused and counted); returns how many went in.
  size_t push_run(const T* items, size_t n) {
    const uint32_t head = head_.load(std::memory_order_relaxed);
    const uint32_t tail = tail_.load(std::memory_order_acquire);
    const size_t room = N - (head - tail);
    const size_t taken = n < room ? n : room;
    // In at most two runs of the storage: to its end, then from its start.
    const size_t at = head & (N - 1);
    const size_t first = taken < N - at ? taken : N - at;
    for (size_t i = 0; i < first; ++i) slots_[at + i] = items[i];
    for (size_t i = first; i < taken; ++i) slots_[i - first] = items[i];
    if (taken < n) {
      overflows_.store(overflows_.load(std::memory_order_relaxed) + static_cast<uint32_t>(n - taken),
                       std::memory_order_relaxed);
    }
    head_.store(head + static_cast<uint32_t>(taken), std::memory_order_release);
    return taken;
  }

  // Consumer side (machine context).
  bool pop(T& out) override {
    const uint32_t tail = tail_.load(std::memory_order_relaxed);
    const uint32_t head = head_.load(std::memory_order_acquire);
    if (head == tail) return false;
    out = slots_[tail & (N - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer side, for a machine that takes a run of items without a call per
  // item: the oldest items that lie in one contiguous run of the storage (it
  // may end at the storage's end before the ring's last item), and their
  // count; drop(n) then takes the first n of them, n at most that count.
  size_t peek(const T*& first) const {
    const uint32_t tail = tail_.load(std::memory_order_relaxed);
    const uint32_t head = head_.load(std::memory_order_acquire);
    const uint32_t at = tail & (N - 1);
    const uint32_t run = static_cast<uint32_t>(N) - at;
    const uint32_t n = head - tail;
    first = &slots_[at];
    return n < run ? n : run;
  }
  void drop(size_t n) {
    tail_.store(tail_.load(std::memory_order_relaxed) + static_cast<uint32_t>(n), std::memory_order_release);
  }

  size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  bool empty() const { return size() == 0; }
  // Items refused because the ring was full (written by the producer only).
  uint32_t overflows() const { return overflows_.load(std::memory_order_relaxed); }
  uint32_t pushed() const { return head_.load(std::memory_order_acquire); }

 private:
  T slots_[N]{};
  std::atomic<uint32_t> head_{0};
  std::atomic<uint32_t> tail_{0};
  std::atomic<uint32_t> overflows_{0};
};

}  // namespace ugv::rt
