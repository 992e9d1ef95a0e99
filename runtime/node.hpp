#pragma once
// A node as a declaration: its machines (members of one node object), its slot
// table and its channel table. The runtime turns the declaration into wiring:
//
//   class Demo {                                  // the node object
//    public:
//     LineParser parser{"line_parser"};
//     Sampler sampler{"sampler"};
//   };
//   rt::Resident<Demo> node;                      // the node's one global
//
//   constexpr rt::SlotDecl kSlots[] = {           // as rt::Scheduler takes it
//     { "uart_rx", 1, 0, 50, {&node->parser} },
//     { "sample",  1, 0, 20, {&node->sampler} },
//   };
//   constexpr rt::ChannelDecl kChannels[] = {     // {writer port, reader port}
//     rt::wire(node->parser, &LineParser::setpoint, node->sampler, &Sampler::setpoint),
//   };
//   static_assert(rt::valid_node(kSlots, kChannels));
//
// valid_node() proves at compile time that every machine of a channel sits in
// the slot table, that every input a machine declares (kInputs, port.hpp) has
// exactly one writer, and that a shared model (Shares/Uses) is read only in its
// owner's slot. bind_channels() then gives each input the delay its slots call for:
//   writer period ≤ reader period: zero-order hold (delay 0; the writer's slot
//   runs first in a tick, so the reader sees the value of its own tick);
//   writer period > reader period: unit delay (the writer's period).
//
// Resident<N> keeps the node object in zero-filled static storage (no copy of
// its initial values in flash) and rebuilds it in place on restart, so that a
// node starts afresh with nothing but its constructor.
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>

#include "runtime/port.hpp"
#include "runtime/scheduler.hpp"

namespace ugv::rt {

template <class N>
class Resident {
 public:
  constexpr Resident() : none_{} {}
  ~Resident() {}
  Resident(const Resident&) = delete;
  Resident& operator=(const Resident&) = delete;

  // (Re)builds the node object from its constructor's arguments.
  template <class... A>
  N& start(A&&... args) {
    if (live_) object_.~N();
    new (&object_) N(static_cast<A&&>(args)...);
    live_ = true;
    return object_;
  }

  bool live() const { return live_; }
  // The node object, also in constant expressions (its members' addresses are
  // what the slot and channel tables hold).
  constexpr N* operator->() { return &object_; }
  constexpr N& operator*() { return object_; }
  const N* operator->() const { return &object_; }

 private:
  union {
    char none_;
    N object_;
  };
  bool live_ = false;
};

struct ChannelDecl {
  MachineBase* writer;
  MachineBase* reader;
  void* out;          // the writer's port (identity and binding)
  void* in;           // the reader's port
  bool same_slot;     // a shared model: reader and writer in one slot
  void (*bind)(void* out, void* in, uint32_t delay_ticks);
};

namespace detail {
template <class T>
void bind_value(void* out, void* in, uint32_t delay_ticks) {
  static_cast<In<T>*>(in)->bind(*static_cast<Out<T>*>(out), delay_ticks);
}
template <class T>
void bind_shared(void* out, void* in, uint32_t) {
  static_cast<Uses<T>*>(in)->bind(*static_cast<Shares<T>*>(out));
}
}  // namespace detail

// A value channel: `writer.*out` feeds `reader.*in`.
template <class W, class WB, class R, class RB, class T>
constexpr ChannelDecl wire(W& writer, Out<T> WB::*out, R& reader, In<T> RB::*in) {
  static_assert(std::is_base_of_v<WB, W> && std::is_base_of_v<RB, R>, "port of another machine");
  return ChannelDecl{&writer, &reader, &(writer.*out), &(reader.*in), false, &detail::bind_value<T>};
}

// A shared model: `reader.*in` reads `writer.*out`'s model in the same slot.
template <class W, class WB, class R, class RB, class T>
constexpr ChannelDecl share(W& writer, Shares<T> WB::*out, R& reader, Uses<T> RB::*in) {
  static_assert(std::is_base_of_v<WB, W> && std::is_base_of_v<RB, R>, "port of another machine");
  return ChannelDecl{&writer, &reader, &(writer.*out), &(reader.*in), true, &detail::bind_shared<T>};
}

namespace detail {
// The index of the slot that runs `m`, or N when none does.
template <size_t N>
constexpr size_t slot_of(const SlotDecl (&slots)[N], const MachineBase* m) {
  for (size_t i = 0; i < N; ++i) {
    for (size_t k = 0; k < machines_in(slots[i]); ++k) {
      if (slots[i].machines[k].machine == m) return i;
    }
  }
  return N;
}

template <size_t N>
constexpr uint32_t channel_delay(const SlotDecl (&slots)[N], const ChannelDecl& c) {
  const SlotDecl& w = slots[slot_of(slots, c.writer)];
  const SlotDecl& r = slots[slot_of(slots, c.reader)];
  return w.period_ticks > r.period_ticks ? w.period_ticks : 0;
}
}  // namespace detail

// The checks described at the top; false makes the node's static_assert fail.
template <size_t N, size_t C>
constexpr bool valid_node(const SlotDecl (&slots)[N], const ChannelDecl (&channels)[C]) {
  if (!valid_schedule(slots)) return false;
  for (size_t i = 0; i < C; ++i) {
    const ChannelDecl& c = channels[i];
    const size_t ws = detail::slot_of(slots, c.writer);
    const size_t rs = detail::slot_of(slots, c.reader);
    if (ws == N || rs == N) return false;  // a machine outside the schedule
    if (c.same_slot && ws != rs) return false;
    for (size_t j = 0; j < i; ++j) {
      if (channels[j].in == c.in) return false;  // an input with two writers
    }
  }
  // Every declared input has a writer: as many channels into each machine as
  // it declares inputs (no input twice, above).
  for (size_t s = 0; s < N; ++s) {
    for (size_t k = 0; k < detail::machines_in(slots[s]); ++k) {
      const MachineRef& m = slots[s].machines[k];
      size_t fed = 0;
      for (size_t i = 0; i < C; ++i) fed += channels[i].reader == m.machine ? 1u : 0u;
      if (fed != m.inputs) return false;
    }
  }
  return true;
}

// A node whose machines exchange nothing through ports (callbacks only).
template <size_t N>
constexpr bool valid_node(const SlotDecl (&slots)[N]) {
  if (!valid_schedule(slots)) return false;
  for (size_t s = 0; s < N; ++s) {
    for (size_t k = 0; k < detail::machines_in(slots[s]); ++k) {
      if (slots[s].machines[k].inputs != 0) return false;  // an input nobody writes
    }
  }
  return true;
}

// Binds every channel (at start, before the first release).
template <size_t N, size_t C>
void bind_channels(const SlotDecl (&slots)[N], const ChannelDecl (&channels)[C]) {
  for (const ChannelDecl& c : channels) c.bind(c.out, c.in, detail::channel_delay(slots, c));
}

}  // namespace ugv::rt
