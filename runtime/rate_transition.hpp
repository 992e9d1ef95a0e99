#pragma once
// RateTransition<T>: the only way data crosses between slots of different rates.
// Deterministic double buffer (Simulink's "deterministic data transfer"):
//
//   fast -> slow (writer period < reader period), zero-order hold:
//     a value written at tick w is visible from tick w on, so the slow reader
//     released at tick k sees what the fast writer published at tick k (the
//     writer's slot runs first in a tick) and holds it for its whole period.
//   slow -> fast (writer period > reader period), unit delay:
//     a value written at tick w becomes visible at the writer's next release,
//     w + writer_period; fast readers see the previous slow period's output,
//     switched exactly at the slow release.
//   equal periods: visible from the tick it was written.
//
// The buffer being written is never the one readers see; each write carries a
// sequence number (1, 2, ...; 0 = the initial value) to tell fresh from held.
#include <cstdint>

#include "runtime/scheduler.hpp"

namespace ugv::rt {

template <class T>
struct Sample {
  T value{};
  uint32_t seq = 0;           // 0 until the first write is visible
  uint32_t written_tick = 0;  // the writer's tick of this value
};

template <class T>
class RateTransition {
 public:
  constexpr RateTransition(const SlotDecl& writer, const SlotDecl& reader, const T& initial = T{})
      : delay_ticks_(writer.period_ticks > reader.period_ticks ? writer.period_ticks : 0) {
    buffers_[0].value = initial;
    buffers_[1].value = initial;
  }
  // With the delay given (a port's buffer, whose slots are known when the node
  // binds it: set_delay()).
  explicit constexpr RateTransition(uint32_t delay_ticks) : delay_ticks_(delay_ticks) {}

  // Writer side, during the writer slot's release at `tick`.
  void write(uint32_t tick, const T& value) {
    begin_write(tick) = value;
    commit(tick);
  }

  // The same in place, for values too large to build twice in RAM (a laser
  // scan): fill the buffer begin_write() returns, then publish it with
  // commit() at the same tick. Until commit() the readers see what they saw.
  T& begin_write(uint32_t tick) {
    promote(tick);
    return buffers_[front_ ^ 1u].value;
  }
  void commit(uint32_t tick) {
    promote(tick);
    Sample<T>& back = buffers_[front_ ^ 1u];
    back.seq = ++seq_;
    back.written_tick = tick;
    pending_ = true;
    visible_from_ = tick + delay_ticks_;
    promote(tick);
  }

  // Reader side, during the reader slot's release at `tick`.
  const Sample<T>& read(uint32_t tick) {
    promote(tick);
    return buffers_[front_];
  }

  uint32_t delay_ticks() const { return delay_ticks_; }
  void set_delay(uint32_t delay_ticks) { delay_ticks_ = delay_ticks; }

 private:
  void promote(uint32_t tick) {
    if (pending_ && static_cast<int32_t>(tick - visible_from_) >= 0) {
      front_ ^= 1u;
      pending_ = false;
    }
  }

  Sample<T> buffers_[2]{};
  uint32_t delay_ticks_;
  uint32_t seq_ = 0;
  uint32_t visible_from_ = 0;
  uint8_t front_ = 0;
  bool pending_ = false;
};

}  // namespace ugv::rt
