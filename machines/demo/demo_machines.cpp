#include "machines/demo/averager.hpp"
#include "machines/demo/heartbeat.hpp"
#include "machines/demo/sampler.hpp"

namespace ugv::demo {

void Sampler::on_release() {
  const uint32_t tick = current_release().tick;
  ++releases_;
  const int32_t target = setpoint.bound() ? setpoint.read(tick).value : 0;
  const bool heartbeat_on = heartbeat.bound() && heartbeat.read(tick).value;
  if (level_ < target) {
    level_ = level_ + 2 > target ? target : level_ + 2;
  } else if (level_ > target) {
    level_ = level_ - 2 < target ? target : level_ - 2;
  }
  value_ = level_ + (heartbeat_on ? 5 : 0);
  value_out.write(tick, value_);
}

void Averager::on_release() {
  if (!samples.bound()) return;
  const rt::Sample<int32_t>& sample = samples.read(current_release().tick);
  seq_ = sample.seq;
  if (seq_ == 0) return;
  history_[count_ % 4] = sample.value;
  ++count_;
  const uint32_t n = count_ < 4 ? count_ : 4;
  int32_t sum = 0;
  for (uint32_t i = 0; i < n; ++i) sum += history_[i];
  mean_ = sum / static_cast<int32_t>(n);
}

}  // namespace ugv::demo

UGV_REGISTER_MACHINE(ugv::demo::Sampler);
UGV_REGISTER_MACHINE(ugv::demo::Averager);
UGV_REGISTER_MACHINE(ugv::demo::Heartbeat);
