#include "boards/host/plant_link.hpp"

#include <cmath>

#include "machines/can/message_map.hpp"
#include "machines/can/signal_codec.hpp"

namespace ugv::boards::host {

PlantLink::PlantLink(can::CanPort port, uint32_t stale_ticks) : port_(port), stale_ticks_(stale_ticks) {}

bool PlantLink::take(const can::CanFrame& f) {
  if (f.id != can::id::plant_encoders) return false;
  if (f.dlc != can::message(can::id::plant_encoders).dlc) {
    ++counters_.encoder_malformed;
    return true;
  }
  const uint8_t seq = static_cast<uint8_t>(can::unpack_raw(f, can::plant_encoders::seq));
  if (have_counts_) {
    const uint8_t step = static_cast<uint8_t>(seq - encoder_seq_);
    if (step == 0) {
      ++counters_.encoder_repeats;
      return true;
    }
    counters_.encoder_lost += static_cast<uint8_t>(step - 1);
  }
  encoder_seq_ = seq;
  counts_.left = static_cast<uint16_t>(can::unpack_raw(f, can::plant_encoders::left_count));
  counts_.right = static_cast<uint16_t>(can::unpack_raw(f, can::plant_encoders::right_count));
  have_counts_ = true;
  counts_tick_ = tick_;
  ++counters_.encoder_frames;
  return true;
}

bool PlantLink::read_encoders(msg::EncoderCounts& counts) {
  const bool fresh = have_counts_ && static_cast<uint32_t>(tick_ - counts_tick_) <= stale_ticks_;
  if (!fresh) {
    ++counters_.stale_reads;
    return false;
  }
  counts = counts_;
  return true;
}

can::CanFrame PlantLink::pwm_frame(const msg::PwmDuty& duty, uint8_t seq) {
  can::CanFrame f = can::make_frame(can::message(can::id::plant_pwm));
  const can::Signal* signals[msg::kPwmChannels] = {&can::plant_pwm::right_forward, &can::plant_pwm::right_back,
                                                &can::plant_pwm::left_forward, &can::plant_pwm::left_back};
  for (uint8_t c = 0; c < msg::kPwmChannels; ++c) {
    const double d = duty.duty[c];
    can::pack_saturated(f, *signals[c], std::isfinite(d) ? d : 0.0);
  }
  can::pack_raw(f, can::plant_pwm::seq, seq);
  return f;
}

void PlantLink::write_pwm(const msg::PwmDuty& duty) {
  if (pwm_pending_) ++counters_.pwm_superseded;
  pending_ = pwm_frame(duty, pwm_seq_++);
  pwm_pending_ = true;
  flush();
}

void PlantLink::flush() {
  if (!pwm_pending_) return;
  if (port_.try_send != nullptr && port_.try_send(port_.context, pending_)) {
    pwm_pending_ = false;
    ++counters_.pwm_sent;
  } else {
    ++counters_.pwm_backpressure;
  }
}

}  // namespace ugv::boards::host
