#include "boards/host/plant_link.hpp"

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::boards::host {

PlantLink::PlantLink(can::CanPort port, uint32_t stale_ticks) : port_(port), stale_ticks_(stale_ticks) {}

bool PlantLink::take(const can::CanFrame& f) {
  if (f.id != can::id::plant_encoders) return false;
  can::PlantEncoders e;
  if (!can::decode(f, e).frame_ok()) {
    ++counters_.encoder_malformed;
    return true;
  }
  const auto seq = static_cast<uint8_t>(e.seq);
  if (have_counts_) {
    const uint8_t step = static_cast<uint8_t>(seq - encoder_seq_);
    if (step == 0) {
      ++counters_.encoder_repeats;
      return true;
    }
    counters_.encoder_lost += static_cast<uint8_t>(step - 1);
  }
  encoder_seq_ = seq;
  counts_.left = static_cast<uint16_t>(e.left_count);
  counts_.right = static_cast<uint16_t>(e.right_count);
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
  // The map's duties saturate at 0 and 1; a NaN or infinite duty is refused,
  // and so sent as 0 (off).
  can::encode(can::PlantPwm{.right_forward = duty.duty[msg::kRightForward],
                            .right_back = duty.duty[msg::kRightBack],
                            .left_forward = duty.duty[msg::kLeftForward],
                            .left_back = duty.duty[msg::kLeftBack],
                            .seq = seq},
              f);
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
