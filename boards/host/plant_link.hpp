#pragma once
// The master's side of the drive frames (machines/can/message_map.hpp, 0x040…):
// on a bench, or on a vehicle whose tracks are driven by another node (an I/O
// board with the H-bridges and encoder counters, or `ugv plant`, the simulated
// vehicle), the master node's Board reads its encoder counts from
// plant_encoders frames and writes its four duties as plant_pwm frames.
//
// - Counts are fresh while the newest plant_encoders frame is at most
//   stale_ticks old (default 50 ms, five frames). Older, or none yet,
//   read_encoders() says so, and the master stops the vehicle (its pose is not
//   measured any more: nodes/master).
// - Sequence numbers: a gap counts the frames lost; a repeated number is a
//   duplicate, counted and not used.
// - Duties go out on every control release. When the port refuses (transmit
//   back-pressure), the newest duties wait and go out at the next flush();
//   duties they replace before that are counted as superseded — a duty frame is
//   a state, and only the latest one matters.
// The link takes frames and time from whoever runs the master (the SocketCAN
// runner, the replay of a log); it does no I/O of its own.
#include <cstdint>

#include "machines/can/can_frame.hpp"
#include "machines/can/can_tx.hpp"
#include "machines/dead_reckoning/dead_reckoning.hpp"
#include "machines/pwm/pwm_out.hpp"

namespace ugv::boards::host {

struct PlantLinkCounters {
  uint64_t encoder_frames = 0;     // plant_encoders taken
  uint64_t encoder_lost = 0;       // frames missing by their sequence numbers
  uint64_t encoder_repeats = 0;    // the same sequence number again: not used
  uint64_t encoder_malformed = 0;  // wrong length
  uint64_t stale_reads = 0;        // read_encoders() without fresh counts
  uint64_t pwm_sent = 0;
  uint64_t pwm_backpressure = 0;   // refused by the port, sent later
  uint64_t pwm_superseded = 0;     // replaced by newer duties before they could go
};

class PlantLink {
 public:
  static constexpr uint32_t kDefaultStaleTicks = 50;

  explicit PlantLink(can::CanPort port, uint32_t stale_ticks = kDefaultStaleTicks);

  // The master tick being run: frames taken now arrived at it.
  void set_tick(uint32_t tick) { tick_ = tick; }
  // Takes a received drive frame (plant_encoders); false for any other id, which
  // belongs in the node's receive ring.
  bool take(const can::CanFrame& frame);
  // The newest counts; false when there are none or they are stale.
  bool read_encoders(msg::EncoderCounts& counts);
  void write_pwm(const msg::PwmDuty& duty);
  // Sends duties that waited for the port.
  void flush();

  // For nodes/master's Board (context: the PlantLink).
  static bool read_encoders_fn(void* self, msg::EncoderCounts& counts) {
    return static_cast<PlantLink*>(self)->read_encoders(counts);
  }
  static void write_pwm_fn(void* self, const msg::PwmDuty& duty) { static_cast<PlantLink*>(self)->write_pwm(duty); }

  bool has_counts() const { return have_counts_; }
  uint32_t last_counts_tick() const { return counts_tick_; }
  const PlantLinkCounters& counters() const { return counters_; }

  // The plant_pwm frame of a duty set (clipped to 0…1, NaN as 0).
  static can::CanFrame pwm_frame(const msg::PwmDuty& duty, uint8_t seq);

 private:
  can::CanPort port_;
  uint32_t stale_ticks_;
  uint32_t tick_ = 0;
  msg::EncoderCounts counts_{};
  bool have_counts_ = false;
  uint32_t counts_tick_ = 0;
  uint8_t encoder_seq_ = 0;
  uint8_t pwm_seq_ = 0;
  bool pwm_pending_ = false;
  can::CanFrame pending_{};
  PlantLinkCounters counters_{};
};

}  // namespace ugv::boards::host
