#pragma once
// The time source of a node, supplied by its board: a free-running microsecond
// counter that wraps at 2^32 (differences by unsigned subtraction). Used for slot
// execution times and trace durations only; logical time is the base tick.
#include <cstdint>

namespace ugv::rt {

using ClockFn = uint32_t (*)();

void set_clock(ClockFn clock);

namespace detail {
extern ClockFn g_clock;  // never null: set_clock(nullptr) installs a clock that reads 0
}  // namespace detail

// One indirect call: the scheduler reads it at every slot boundary.
inline uint32_t clock_us() { return detail::g_clock(); }

}  // namespace ugv::rt
