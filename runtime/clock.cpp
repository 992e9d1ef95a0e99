#include "runtime/clock.hpp"

namespace ugv::rt {
namespace {
uint32_t no_clock() { return 0; }
}  // namespace

namespace detail {
ClockFn g_clock = &no_clock;
}  // namespace detail

void set_clock(ClockFn clock) { detail::g_clock = clock != nullptr ? clock : &no_clock; }

}  // namespace ugv::rt
