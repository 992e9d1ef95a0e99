#include "machines/can/node_monitor.hpp"

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::can {

void NodeMonitor::on_heartbeat(const CanFrame& frame) {
  Heartbeat hb;
  if (!decode(frame, hb).frame_ok()) {
    ++malformed_;
    return;
  }
  const uint32_t node_us = hb.node_time_us;
  const uint8_t mode = hb.mode;
  const auto seq = static_cast<uint8_t>(hb.seq);
  const uint32_t uptime = hb.uptime_s;
  const uint32_t sample = frame.time_us - node_us;
  if (heartbeats_ != 0) {
    // "starting" is sent by the first heartbeat after a (re)boot only; a smaller
    // uptime also tells a restart whose first heartbeat was lost.
    if (mode == kModeStarting || uptime < uptime_s_) {
      rebooted_pending_ = true;
      ++reboots_;
      restart_window();
    } else if (static_cast<uint8_t>(seq - last_seq_) != 1) {
      seq_gaps_ += static_cast<uint8_t>(seq - last_seq_ - 1);
    }
  }
  if (samples_ != 0) {
    const int32_t d = static_cast<int32_t>(sample - offset_us_);
    if (d > static_cast<int32_t>(jump_us_) || d < -static_cast<int32_t>(jump_us_)) {
      ++jumps_;
      rebooted_pending_ = true;
      restart_window();
    }
  }
  window_[next_] = sample;
  next_ = static_cast<uint8_t>((next_ + 1) % kWindow);
  if (samples_ < kWindow) ++samples_;
  estimate();
  mode_ = mode;
  last_seq_ = seq;
  uptime_s_ = uptime;
  heard_pending_ = true;
  ++heartbeats_;
}

void NodeMonitor::restart_window() {
  samples_ = 0;
  next_ = 0;
}

void NodeMonitor::estimate() {
  // The smallest sample, compared by signed difference from the newest so that
  // the window may straddle the 2^32 wrap.
  const uint32_t newest = window_[(next_ + kWindow - 1) % kWindow];
  uint32_t best = newest;
  for (uint8_t i = 0; i < samples_; ++i) {
    const uint32_t s = window_[(next_ + kWindow - 1 - i) % kWindow];
    if (static_cast<int32_t>(s - best) < 0) best = s;
  }
  offset_us_ = best;
}

void NodeMonitor::on_release() {
  now_ = current_release().tick;
  // Heartbeats fed since the last release arrived in this tick: the handler runs
  // earlier in the same slot.
  heard_ = heard_pending_;
  rebooted_ = rebooted_pending_;
  heard_pending_ = rebooted_pending_ = false;
  if (heard_) last_rx_tick_ = now_;
}

}  // namespace ugv::can

UGV_REGISTER_MACHINE(ugv::can::NodeMonitor);
