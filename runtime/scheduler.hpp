#pragma once
// The cooperative scheduler: one base tick, slots with an integer period and a
// phase (both in base ticks), each slot an ordered list of machines. Slots run in
// table order inside a tick (fastest first). A node declares its schedule as one
// constexpr table, validated at compile time:
//
//   constexpr rt::SlotDecl kSlots[] = {
//     //  slot       period  phase  budget_us  machines
//     { "can_rx",        1,      0,      150,  {&can_rx} },
//     { "nav",         100,      5,     3000,  {&mapper, &follower} },
//   };
//   static_assert(rt::valid_schedule(kSlots));
//
// Ticks are uint32_t and compared by unsigned difference, so the schedule runs
// straight through the 2^32 wrap. A node that falls behind either processes every
// logical tick late (run_tick(tick, now_tick)) or jumps ahead (run_tick(now)); in
// both cases each late release counts as a slip and the slot keeps its phase.
#include <cstddef>
#include <cstdint>

#include "runtime/machine.hpp"
#include "runtime/inputs.hpp"
#include "runtime/text.hpp"

namespace ugv::rt {

inline constexpr size_t kMaxMachinesPerSlot = 8;

// A machine in a slot table: its address, and how many inputs its type declares
// (port.hpp), which a node's channel table must all feed (node.hpp).
struct MachineRef {
  MachineBase* machine = nullptr;
  uint8_t inputs = 0;

  constexpr MachineRef() = default;
  constexpr MachineRef(std::nullptr_t) {}
  template <class M>
  constexpr MachineRef(M* m) : machine(m), inputs(static_cast<uint8_t>(kInputCount<M>)) {}
};

struct SlotDecl {
  const char* name;
  uint32_t period_ticks;
  uint32_t phase_ticks;
  uint32_t budget_us;
  MachineRef machines[kMaxMachinesPerSlot];
};

struct SlotStats {
  uint32_t runs = 0;
  uint32_t min_us = UINT32_MAX;
  uint32_t max_us = 0;
  uint64_t total_us = 0;
  uint32_t last_us = 0;
  uint32_t overruns = 0;  // releases that took longer than the budget
  uint32_t slips = 0;     // releases that started after their due tick
};

namespace detail {
constexpr size_t machines_in(const SlotDecl& s) {
  size_t n = 0;
  while (n < kMaxMachinesPerSlot && s.machines[n].machine != nullptr) ++n;
  return n;
}
}  // namespace detail

// Periods positive, phase inside the period, fastest slot first, every slot
// runs something, no machine in two places, at most 255 machines.
template <size_t N>
constexpr bool valid_schedule(const SlotDecl (&table)[N]) {
  size_t machines = 0;
  for (size_t i = 0; i < N; ++i) {
    const SlotDecl& s = table[i];
    if (s.name == nullptr || s.period_ticks == 0 || s.phase_ticks >= s.period_ticks) return false;
    if (i > 0 && s.period_ticks < table[i - 1].period_ticks) return false;
    const size_t n = detail::machines_in(s);
    if (n == 0) return false;
    for (size_t m = n; m < kMaxMachinesPerSlot; ++m) {
      if (s.machines[m].machine != nullptr) return false;
    }
    for (size_t m = 0; m < n; ++m) {
      for (size_t j = 0; j <= i; ++j) {
        const size_t limit = j == i ? m : detail::machines_in(table[j]);
        for (size_t k = 0; k < limit; ++k) {
          if (table[j].machines[k].machine == s.machines[m].machine) return false;
        }
      }
    }
    machines += n;
  }
  return N > 0 && N < 255 && machines < 255;
}

class SchedulerCore {
 public:
  struct SlotRuntime {
    uint32_t next_release = 0;
    SlotStats stats{};
  };

  // Aligns every slot to `first_tick` + phase and numbers the machines (their
  // trace ids) in table order.
  void start(uint32_t first_tick);

  // Processes logical tick `tick`; `now_tick` is the board's current tick, later
  // than `tick` when the node is behind (each release then counts as a slip).
  void run_tick(uint32_t tick, uint32_t now_tick);
  void run_tick(uint32_t tick) { run_tick(tick, tick); }

  uint8_t slot_count() const { return count_; }
  const SlotDecl& slot(uint8_t i) const { return table_[i]; }
  const SlotStats& stats(uint8_t i) const { return runtime_[i].stats; }
  // Releases over budget, all slots together (what a node's status frame reports).
  uint32_t total_overruns() const {
    uint32_t n = 0;
    for (uint8_t i = 0; i < count_; ++i) n += runtime_[i].stats.overruns;
    return n;
  }
  uint32_t next_release(uint8_t i) const { return runtime_[i].next_release; }
  void reset_stats();

  // Machines in trace-id order (table order).
  uint8_t machine_count() const { return machine_count_; }
  MachineBase* machine(uint8_t trace_id) const;

  // The MIN/MAX/AVG/OVR/SLP table; call outside the hot path.
  void format_stats(Text& out) const;

 protected:
  SchedulerCore(const SlotDecl* table, uint8_t count, SlotRuntime* runtime)
      : table_(table), runtime_(runtime), count_(count) {}

 private:
  const SlotDecl* table_;
  SlotRuntime* runtime_;
  uint8_t count_;
  uint8_t machine_count_ = 0;
};

template <size_t N>
class Scheduler : public SchedulerCore {
 public:
  explicit Scheduler(const SlotDecl (&table)[N])
      : SchedulerCore(table, static_cast<uint8_t>(N), runtime_storage_) {}

 private:
  SlotRuntime runtime_storage_[N]{};
};

}  // namespace ugv::rt
