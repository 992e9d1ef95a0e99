#pragma once
// CanRx: the node's receive side. The board's receive interrupt pushes frames into a
// ring (the inbox); at each release CanRx takes up to its budget of them, passes
// each through the acceptance filters and hands it to every handler registered for
// its id.
//
//             heard (a frame arrives)
//   ┌────────┐ ───────────────────────▶ ┌───────────┐
//   │ Silent │                           │ Receiving │
//   └────────┘ ◀─────────────────────── └───────────┘
//             silence (no frame for silence_limit ticks)
//
// A machine because it is what a slot runs (the inbox drained under a budget, so a
// flood of frames cannot capture the processor), and because "the bus went silent"
// is a state the node must act on: every sensor value it holds is going stale.
//
// Filters are id/mask pairs as CAN controllers have them: a frame passes a filter
// when (frame.id & mask) == (id & mask). With no filter configured every frame
// passes (as SocketCAN does); with filters, a frame passes if any filter passes it.
// The board may program the same pairs into hardware (filter(i)); CanRx applies
// them again, so a board without hardware filters behaves the same.
// Handlers match the same way (id/mask); a frame goes to each matching handler in
// registration order. Counters: accepted (passed the filters), filtered (did not),
// unhandled (accepted, no handler), malformed (dlc above 8 or id above 0x7FF).
#include <cstdint>

#include "machines/can/can_frame.hpp"
#include "runtime/machine.hpp"

namespace ugv::can {

using FrameHandler = void (*)(void* context, const CanFrame& frame);

struct IdFilter {
  uint16_t id = 0;
  uint16_t mask = 0;
  constexpr bool matches(uint16_t frame_id) const { return (frame_id & mask) == (id & mask); }
};

enum class RxState : uint8_t { Silent, Receiving };
enum class RxEdge : uint8_t { heard, silence };

class CanRx final : public rt::EventMachine<CanRx, RxState, RxEdge, CanFrame> {
 public:
  using State = RxState;
  using E = RxEdge;
  static constexpr const char* kName = "can.rx";
  static constexpr const char* kStateNames[] = {"Silent", "Receiving"};
  static constexpr rt::Edge<State, E> kTable[] = {
      {E::heard, State::Silent, State::Receiving, "heard"},
      {E::silence, State::Receiving, State::Silent, "silence"},
  };
  static constexpr uint8_t kMaxFilters = 14;  // bxCAN's filter banks
  static constexpr uint8_t kMaxHandlers = 16;
  static constexpr uint32_t kDefaultSilenceTicks = 500;
  static constexpr uint16_t kExactId = 0x7FF;  // mask for "this id only"

  explicit CanRx(const char* instance_name = nullptr) : EventMachine(instance_name, State::Silent) {}

  bool add_filter(uint16_t id, uint16_t mask);
  bool add_handler(uint16_t id, uint16_t mask, FrameHandler handler, void* context);
  void set_silence_limit(uint32_t ticks) { silence_ticks_ = ticks; }

  void on_item(const CanFrame& frame);
  void on_release();

  uint8_t filter_count() const { return filter_count_; }
  IdFilter filter(uint8_t i) const { return filters_[i]; }
  bool passes(uint16_t frame_id) const;

  uint32_t frames_accepted() const { return accepted_; }
  uint32_t frames_filtered() const { return filtered_; }
  uint32_t frames_unhandled() const { return unhandled_; }
  uint32_t frames_malformed() const { return malformed_; }
  uint32_t last_frame_tick() const { return last_tick_; }

 private:
  struct Route {
    IdFilter match;
    FrameHandler handler;
    void* context;
  };

  // What the filters and routes answered for the last id taken: frames of one
  // id come in runs (a scan is 147 scan_data frames), so most frames go to
  // their handlers without either loop. Set up anew when a filter or a handler
  // is added.
  static constexpr uint16_t kNoId = 0xFFFF;  // above every valid id
  void learn(uint16_t frame_id);

  IdFilter filters_[kMaxFilters]{};
  Route routes_[kMaxHandlers]{};
  uint8_t filter_count_ = 0;
  uint8_t route_count_ = 0;
  uint16_t learned_id_ = kNoId;
  bool learned_passes_ = false;
  uint16_t learned_routes_ = 0;  // bit i: routes_[i] matches learned_id_
  static_assert(kMaxHandlers <= 16, "learned_routes_ holds a bit per route");
  uint32_t silence_ticks_ = kDefaultSilenceTicks;
  uint32_t last_tick_ = 0;
  uint32_t accepted_ = 0;
  uint32_t filtered_ = 0;
  uint32_t unhandled_ = 0;
  uint32_t malformed_ = 0;
};

}  // namespace ugv::can
