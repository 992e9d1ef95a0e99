#pragma once
// Typed ports: what a machine reads and writes, declared as members instead of
// connect() methods taking pointers. A node's channel table joins them
// (runtime/node.hpp); the machine itself never knows who is on the other end.
//
//   rt::Out<T>   a value the machine publishes at its releases. The port owns the
//                two buffers its readers see, with the semantics of a
//                deterministic rate transition (rate_transition.hpp).
//   rt::In<T>    a value the machine reads: the Sample visible at its release,
//                held or delayed as the node decided when it bound the port
//                from the writer's and the reader's slots.
//   rt::Shares<T> / rt::Uses<T>
//                a model one machine keeps and others of the SAME slot read by
//                reference (the PTEM the follower steers by): no copy, and no
//                rate to cross, which the node's table checks at compile time.
//
// A machine lists its inputs (In and Uses members) in
//   static constexpr auto kInputs = rt::inputs(&M::a, &M::b);
// so that the node can prove at compile time that each has exactly one writer.
#include <cstddef>
#include <cstdint>

#include "runtime/inputs.hpp"
#include "runtime/rate_transition.hpp"

namespace ugv::rt {

template <class T>
class In;

// An output keeps the value its machine wrote last and the one before, each
// with its tick and sequence number: enough for both kinds of reader.
//   hold  (a reader whose period is not shorter than the writer's): the newest
//          value, from the tick it was written (the writer's slot runs first);
//   unit delay (a faster reader): the newest value written at least one writer
//          period before the read, so the fast reader sees the previous slow
//          period's output, switched exactly at the slow release.
// Writes within one tick replace each other (a value corrected later in the
// same tick, as dead reckoning's by a GPS fix, is one value).
template <class T>
class Out {
 public:
  using Value = T;

  // Writer side, during the writer slot's release at `tick`.
  void write(uint32_t tick, const T& value) {
    begin_write(tick) = value;
    commit(tick);
  }

  // In place, for values too large to build twice in RAM (a laser scan): fill
  // the buffer begin_write() returns, then commit() at the same tick. Until then
  // readers that hold see what they saw; a writer may abandon the buffer (not
  // commit) only on an output without unit-delay readers, whose previous value
  // this buffer can be.
  T& begin_write(uint32_t tick) {
    // A second write in this tick replaces the first: the newest slot itself,
    // whose readers (all in later slots or releases) have not read it since.
    return replaces(tick) ? slots_[newest_].value : slots_[newest_ ^ 1u].value;
  }
  void commit(uint32_t tick) {
    const uint32_t seq = slots_[newest_].seq + 1u;
    if (replaces(tick)) {
      slots_[newest_].seq = seq;
      return;
    }
    Sample<T>& next = slots_[newest_ ^ 1u];
    next.seq = seq;
    next.written_tick = tick;
    newest_ ^= 1u;
  }

  // The delay of this output's unit-delay readers: the writer's period (set
  // when the node binds them).
  void set_delay(uint32_t delay_ticks) { delay_ticks_ = delay_ticks; }
  uint32_t delay_ticks() const { return delay_ticks_; }

  // What a reader with `delay_ticks` sees at `tick` (0: hold).
  const Sample<T>& read(uint32_t tick, uint32_t delay_ticks = 0) const {
    const Sample<T>& newest = slots_[newest_];
    if (delay_ticks == 0 || newest.seq == 0 || static_cast<int32_t>(tick - newest.written_tick) >= static_cast<int32_t>(delay_ticks)) {
      return newest;
    }
    // The value before: or, before the second write, the initial one (seq 0).
    return slots_[newest_ ^ 1u];
  }

 private:
  bool replaces(uint32_t tick) const {
    const Sample<T>& newest = slots_[newest_];
    return newest.seq != 0 && newest.written_tick == tick;
  }

  Sample<T> slots_[2]{};
  uint32_t delay_ticks_ = 0;
  uint8_t newest_ = 0;
};

template <class T>
class In {
 public:
  using Value = T;

  // The sample visible at this reader's release at `tick`.
  const Sample<T>& read(uint32_t tick) const {
    const Out<T>& o = source();
    return o.read(tick, delayed() ? o.delay_ticks() : 0);
  }
  bool bound() const { return source_ != 0; }
  uint32_t delay_ticks() const { return delayed() ? source().delay_ticks() : 0; }

  // Set by the node (node.hpp) from the writer's and this reader's slots: 0 to
  // hold, else the writer's period. Tests and tools bind by hand.
  void bind(Out<T>& source, uint32_t delay_ticks = 0) {
    if (delay_ticks != 0) source.set_delay(delay_ticks);
    source_ = reinterpret_cast<uintptr_t>(&source) | (delay_ticks != 0 ? 1u : 0u);
  }

 private:
  // The output's address, its lowest bit set for a unit-delay reader (an Out
  // is word-aligned): a reader is one word of RAM, and a node has many.
  const Out<T>& source() const { return *reinterpret_cast<const Out<T>*>(source_ & ~uintptr_t{1}); }
  bool delayed() const { return (source_ & 1u) != 0; }

  uintptr_t source_ = 0;
};

template <class T>
class Shares {
 public:
  using Value = T;
  explicit Shares(const T& model) : model_(&model) {}
  const T& model() const { return *model_; }

 private:
  const T* model_;
};

template <class T>
class Uses {
 public:
  using Value = T;
  const T& model() const { return *model_; }
  const T* get() const { return model_; }
  bool bound() const { return model_ != nullptr; }

  void bind(const Shares<T>& source) { model_ = &source.model(); }
  // A machine used on its own (tests, tools) is given the model directly.
  void bind(const T& model) { model_ = &model; }

 private:
  const T* model_ = nullptr;
};

}  // namespace ugv::rt
