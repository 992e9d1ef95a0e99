#include "machines/dead_reckoning/gps_aiding.hpp"

#include <cmath>

namespace ugv::dead_reckoning {

double GpsAiding::gain(msg::FixQuality q) const {
  switch (q) {
    case msg::FixQuality::RtkFixed: return params_.gain_rtk_fixed;
    case msg::FixQuality::RtkFloat: return params_.gain_rtk_float;
    case msg::FixQuality::Dgps: return params_.gain_dgps;
    case msg::FixQuality::Single: return params_.gain_single;
    default: return 0.0;  // invalid, dead-reckoned by the receiver, manual, simulated, PPS
  }
}

double GpsAiding::margin_m(msg::FixQuality q) const {
  switch (q) {
    case msg::FixQuality::RtkFixed: return params_.margin_rtk_fixed_m;
    case msg::FixQuality::RtkFloat: return params_.margin_rtk_float_m;
    case msg::FixQuality::Dgps: return params_.margin_dgps_m;
    default: return params_.margin_single_m;
  }
}

void GpsAiding::process(const msg::GpsFix& fix) {
  const double g = gain(fix.quality);
  if (!(g > 0.0) || !std::isfinite(fix.x_m) || !std::isfinite(fix.y_m)) {
    ++ignored_;
    return;
  }
  const int32_t age = static_cast<int32_t>(now_ - fix.sample_tick);
  double x_then_m = 0.0, y_then_m = 0.0;
  if (age > static_cast<int32_t>(params_.max_age_ticks) || age < 0 ||
      !dr_->position_at(fix.sample_tick, x_then_m, y_then_m) ||
      (have_last_ && static_cast<int32_t>(fix.sample_tick - last_.sample_tick) <= 0)) {
    ++stale_;  // too old, from the future, before the history, or not newer than the last
    return;
  }
  if (have_last_) {
    const double dt_s = static_cast<double>(static_cast<int32_t>(fix.sample_tick - last_.sample_tick)) *
                        params_.base_tick_s;
    const double allowed_m = params_.max_speed_mps * dt_s + margin_m(fix.quality) + margin_m(last_.quality);
    const double jx = fix.x_m - last_.x_m, jy = fix.y_m - last_.y_m;
    if (jx * jx + jy * jy > allowed_m * allowed_m) {  // squared: no hypot() in software double
      ++rejected_;
      return;
    }
  }
  const double gain_now = (!have_last_ && params_.snap_first_fix) ? 1.0 : g;
  last_dx_m_ = gain_now * (fix.x_m - x_then_m);
  last_dy_m_ = gain_now * (fix.y_m - y_then_m);
  dr_->shift_position(last_dx_m_, last_dy_m_);
  last_ = fix;
  have_last_ = true;
  last_accept_tick_ = now_;
  accepted_now_ = true;
  ++accepted_;
}

void GpsAiding::on_release() {
  now_ = current_release().tick;
  accepted_now_ = false;
  if (fixes.bound()) {
    const rt::Sample<msg::GpsFix>& s = fixes.read(now_);
    if (s.seq != 0 && s.seq != fixes_seq_) {
      fixes_seq_ = s.seq;
      set_fix(s.value);
    }
  }
  if (pending_) {
    pending_ = false;
    process(fix_);
  }
  // The state after this release's rules: Aiding unless no fix was ever
  // accepted or the last is older than lost_ticks.
  dr_->set_gps_aided(have_last_ && !lost());
}

}  // namespace ugv::dead_reckoning

UGV_REGISTER_MACHINE(ugv::dead_reckoning::GpsAiding);
