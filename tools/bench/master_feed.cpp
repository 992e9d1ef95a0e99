#include "tools/bench/master_feed.hpp"

namespace ugv::tools::bench {

namespace master = ugv::nodes::master;

MasterFeed::MasterFeed(const boards::host::NodeClock& clock, can::CanPort drive_port)
    : clock_(clock), link_(drive_port) {}

void MasterFeed::start(can::CanPort port, const master::Config& config) {
  link_.set_tick(clock_.first_tick);
  master::start(clock_.first_tick, port,
                master::Board{&link_, &boards::host::PlantLink::read_encoders_fn,
                              &boards::host::PlantLink::write_pwm_fn},
                config);
}

bool MasterFeed::receive(const can::CanFrame& frame, int64_t stamp_us, uint32_t read_tick) {
  can::CanFrame f = frame;
  f.time_us = clock_.node_us(stamp_us);
  pending_.push_back(f);
  // Due at an earlier tick than this one: it should have been read then.
  return clock_.due_by(f.time_us, read_tick - 1) && read_tick != clock_.first_tick;
}

void MasterFeed::run_tick(uint32_t tick, uint32_t now_tick) {
  link_.set_tick(tick);
  // A full receive ring holds the rest back to the next tick, as a controller's
  // FIFO would: a host that fell behind and catches up delivers late, not lossy.
  auto& ring = master::can_rx();
  bool held = false;
  while (!pending_.empty() && clock_.due_by(pending_.front().time_us, tick)) {
    const can::CanFrame& f = pending_.front();
    if (!link_.take(f)) {
      if (ring.size() >= ring.kCapacity) {
        held = true;
        break;
      }
      ring.push(f);
    }
    pending_.pop_front();
  }
  if (held) ++ticks_held_;
  master::run_tick(tick, now_tick);
  link_.flush();
}

}  // namespace ugv::tools::bench
