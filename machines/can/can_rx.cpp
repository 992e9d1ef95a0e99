#include "machines/can/can_rx.hpp"

namespace ugv::can {

bool CanRx::add_filter(uint16_t id, uint16_t mask) {
  if (filter_count_ == kMaxFilters) return false;
  filters_[filter_count_++] = IdFilter{static_cast<uint16_t>(id & kMaxStandardId),
                                       static_cast<uint16_t>(mask & kMaxStandardId)};
  learned_id_ = kNoId;
  return true;
}

bool CanRx::add_handler(uint16_t id, uint16_t mask, FrameHandler handler, void* context) {
  if (route_count_ == kMaxHandlers || handler == nullptr) return false;
  routes_[route_count_++] = Route{IdFilter{static_cast<uint16_t>(id & kMaxStandardId),
                                           static_cast<uint16_t>(mask & kMaxStandardId)},
                                  handler, context};
  learned_id_ = kNoId;
  return true;
}

bool CanRx::passes(uint16_t frame_id) const {
  if (filter_count_ == 0) return true;
  for (uint8_t i = 0; i < filter_count_; ++i) {
    if (filters_[i].matches(frame_id)) return true;
  }
  return false;
}

void CanRx::on_item(const CanFrame& frame) {
  // Any frame, even one filtered out or malformed, shows the bus is alive.
  last_tick_ = current_release().tick;
  if (state() == State::Silent) go(E::heard);
  if (!valid(frame)) {
    ++malformed_;
    return;
  }
  if (frame.id != learned_id_) learn(frame.id);
  if (!learned_passes_) {
    ++filtered_;
    return;
  }
  ++accepted_;
  if (learned_routes_ == 0) {
    ++unhandled_;
    return;
  }
  // Every matching handler, in the order they were added.
  for (uint32_t m = learned_routes_; m != 0; m &= m - 1) {
    const Route& r = routes_[__builtin_ctz(m)];
    r.handler(r.context, frame);
  }
}

void CanRx::learn(uint16_t frame_id) {
  learned_id_ = frame_id;
  learned_passes_ = passes(frame_id);
  learned_routes_ = 0;
  for (uint8_t i = 0; i < route_count_; ++i) {
    if (routes_[i].match.matches(frame_id)) learned_routes_ = static_cast<uint16_t>(learned_routes_ | (1u << i));
  }
}

void CanRx::on_release() {
  if (state() == State::Receiving && current_release().tick - last_tick_ >= silence_ticks_) {
    go(E::silence);
  }
}

}  // namespace ugv::can

UGV_REGISTER_MACHINE(ugv::can::CanRx);
