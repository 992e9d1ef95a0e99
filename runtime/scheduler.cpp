#include "runtime/scheduler.hpp"

#include "runtime/clock.hpp"

namespace ugv::rt {

void SchedulerCore::start(uint32_t first_tick) {
  uint8_t id = 0;
  for (uint8_t i = 0; i < count_; ++i) {
    runtime_[i].next_release = first_tick + table_[i].phase_ticks;
    for (size_t m = 0; m < detail::machines_in(table_[i]); ++m) {
      table_[i].machines[m].machine->set_trace_id(id++);
    }
  }
  machine_count_ = id;
  reset_stats();
}

void SchedulerCore::reset_stats() {
  for (uint8_t i = 0; i < count_; ++i) runtime_[i].stats = SlotStats{};
}

MachineBase* SchedulerCore::machine(uint8_t trace_id) const {
  uint8_t id = 0;
  for (uint8_t i = 0; i < count_; ++i) {
    for (size_t m = 0; m < detail::machines_in(table_[i]); ++m, ++id) {
      if (id == trace_id) return table_[i].machines[m].machine;
    }
  }
  return nullptr;
}

void SchedulerCore::run_tick(uint32_t tick, uint32_t now_tick) {
  const bool late = static_cast<int32_t>(now_tick - tick) > 0;
  // One clock read per slot boundary: a slot's time runs from the end of the
  // slot before it in this tick (the bookkeeping between them is a few
  // instructions), so a tick of n slots reads the clock n + 1 times, not 2n.
  bool started = false;
  uint32_t start_us = 0;
  for (uint8_t i = 0; i < count_; ++i) {
    SlotRuntime& rt = runtime_[i];
    const int32_t overdue = static_cast<int32_t>(tick - rt.next_release);
    if (overdue < 0) continue;
    const SlotDecl& slot = table_[i];
    // A due release the caller passed over runs now, late; the next one keeps
    // the slot's phase.
    const bool slipped = late || overdue > 0;
    do {
      rt.next_release += slot.period_ticks;
    } while (static_cast<int32_t>(tick - rt.next_release) >= 0);
    if (!started) {
      start_us = clock_us();
      started = true;
    }
    const Release r{tick, slot.period_ticks, i, start_us};
    for (size_t m = 0; m < kMaxMachinesPerSlot && slot.machines[m].machine != nullptr; ++m) {
      slot.machines[m].machine->release(r);
    }
    const uint32_t end_us = clock_us();
    const uint32_t dt = end_us - start_us;
    start_us = end_us;
    SlotStats& s = rt.stats;
    ++s.runs;
    s.last_us = dt;
    s.total_us += dt;
    if (dt < s.min_us) s.min_us = dt;
    if (dt > s.max_us) s.max_us = dt;
    if (dt > slot.budget_us) ++s.overruns;
    if (slipped) ++s.slips;
  }
}

void SchedulerCore::format_stats(Text& out) const {
  out.pad("SLOT", 16).right("PERIOD", 7).right("PHASE", 6).right("BUDGET", 8).right("RUNS", 10)
      .right("MIN", 8).right("MAX", 8).right("AVG", 10).right("OVR", 7).right("SLP", 7).put('\n');
  for (uint8_t i = 0; i < count_; ++i) {
    const SlotDecl& d = table_[i];
    const SlotStats& s = runtime_[i].stats;
    out.pad(d.name, 16).num(d.period_ticks, 7).num(d.phase_ticks, 6).num(d.budget_us, 8)
        .num(s.runs, 10);
    if (s.runs == 0) {
      out.right("-", 8).right("-", 8).right("-", 10);
    } else {
      // Mean in tenths of a microsecond, rounded.
      const uint64_t mean_tenths = (s.total_us * 10 + s.runs / 2) / s.runs;
      out.num(s.min_us, 8).num(s.max_us, 8).fixed(static_cast<int64_t>(mean_tenths), 1, 10);
    }
    out.num(s.overruns, 7).num(s.slips, 7).put('\n');
  }
  out.put("(times in microseconds; period and phase in base ticks)\n");
}

}  // namespace ugv::rt
