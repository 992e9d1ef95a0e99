#include "nodes/master/inputs.hpp"

#include "machines/can/codec.hpp"
#include "msg/units.hpp"

namespace ugv::nodes::master {

void EncoderInput::on_release() {
  msg::EncoderCounts c;
  fresh_ = board_.read_encoders != nullptr && board_.read_encoders(board_.context, c);
  if (fresh_) {
    counts.write(current_release().tick, c);
  } else {
    ++stale_;
  }
}

void CompassInput::on_frame(const can::CanFrame& f) {
  can::CompassHeading h;
  if (!can::decode(f, h).frame_ok()) {
    ++malformed_;
    return;
  }
  if (!clock_->clock_known()) {
    ++before_clock_;
    return;
  }
  // CanRx calls this inside its release: that release's tick is now.
  const uint32_t tick = rx_->release_tick();
  msg::CompassSample s;
  s.heading_rad = msg::wrap_pi(h.heading_deg * msg::kDegToRad);
  s.sample_tick = msg::tick_of_local_us(tick, clock_->to_local_us(h.sample_time_us));
  samples.write(tick, s);
  ++accepted_;
}

void ScanInput::on_scan(const can::LaserScan& in) {
  ++received_;
  if (!clock_->clock_known() || in.count > msg::kMaxReturns) {
    ++unusable_;
    return;
  }
  const uint32_t tick = rx_->release_tick();
  // Converted straight into the output's buffer: a second 1.4 KiB copy is more
  // than the master's RAM allows.
  msg::Scan& s = scans.begin_write(tick);
  s.first_step = in.first_step;
  s.last_step = in.last_step;
  s.cluster_count = in.cluster;
  s.count = in.count;
  if (!msg::scan_header_valid(s)) {
    ++unusable_;
    return;  // not committed: readers never see it
  }
  s.start_us = clock_->to_local_us(in.start_time_us);
  s.seq = ++seq_;
  for (uint16_t i = 0; i < in.count; ++i) s.range_mm[i] = in.range_mm[i];
  scans.commit(tick);
}

}  // namespace ugv::nodes::master

UGV_REGISTER_MACHINE(ugv::nodes::master::EncoderInput);
UGV_REGISTER_MACHINE(ugv::nodes::master::CompassInput);
UGV_REGISTER_MACHINE(ugv::nodes::master::ScanInput);
