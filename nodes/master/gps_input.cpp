#include "nodes/master/gps_input.hpp"

#include "machines/can/codec.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::nodes::master {

// The frames are read as they come: their lengths are not checked (a short
// frame decodes as zeros past its end; the fix_seq pairing drops what does not
// belong to one fix).
void GpsInput::on_frame(const can::CanFrame& f) {
  switch (f.id) {
    case can::id::gps_position: {
      can::GpsPosition p;
      can::decode(f, p);
      have_position_ = true;
      position_parity_ = p.fix_parity != 0;
      lat_deg_ = p.latitude_deg;
      lon_deg_ = p.longitude_deg;
      break;
    }
    case can::id::gps_time: {
      can::GpsTime t;
      can::decode(f, t);
      const auto seq = static_cast<uint8_t>(t.fix_seq);
      time_has_position_ = have_position_ && position_parity_ == ((seq & 1u) != 0);
      time_unpaired_ = have_position_ && !time_has_position_;
      if (time_unpaired_) ++counters_.unpaired;
      fix_lat_deg_ = lat_deg_;
      fix_lon_deg_ = lon_deg_;
      have_position_ = false;
      have_time_ = true;
      fix_seq_ = seq;
      sample_us_ = t.sample_time_us;
      break;
    }
    case can::id::gps_status: {
      can::GpsStatus s;
      can::decode(f, s);
      const auto seq = static_cast<uint8_t>(s.fix_seq);
      if (!have_time_ || seq != fix_seq_) {
        ++counters_.unpaired;
        break;
      }
      have_time_ = false;
      complete(s.quality);
      break;
    }
    default:
      break;
  }
}

void GpsInput::prepare() {
  if (config_.origin_given && !frame_.has_origin()) {
    frame_.set_origin(config_.origin_lat_deg, config_.origin_lon_deg);  // a failure shows at the first fix
  }
}

void GpsInput::complete(uint8_t quality) {
  if (time_unpaired_) return;  // counted when the position was dropped
  if (quality == 0 || !time_has_position_) {
    ++counters_.without_position;
    return;
  }
  if (!clock_->clock_known()) {
    ++counters_.no_clock;
    return;
  }
  const auto q = static_cast<msg::FixQuality>(quality);
  if (!origin_taken_) {
    const bool origin_quality = (config_.origin_qualities & quality_bit(q)) != 0;
    if (!config_.origin_given && !origin_quality) {
      ++counters_.before_origin;
      return;
    }
    // Once: the origin's projection and the frame's expansion about it (nine
    // projections, ~500 000 instructions on the Cortex-M3; prepare() does a
    // given origin's at boot); every fix after it costs a few thousand
    // (LocalFrame::to_nf_near).
    geo::GeoStatus s = geo::GeoStatus::Ok;
    if (!config_.origin_given) {
      s = frame_.set_origin(fix_lat_deg_, fix_lon_deg_);
    } else if (!frame_.has_origin()) {  // prepare() did not run, or failed
      s = frame_.set_origin(config_.origin_lat_deg, config_.origin_lon_deg);
    }
    if (s != geo::GeoStatus::Ok) {
      ++counters_.bad_position;
      return;
    }
    origin_taken_ = true;
    origin_now_ = true;
  }
  Eigen::Vector2d p;
  if (frame_.to_nf_near(fix_lat_deg_, fix_lon_deg_, p) != geo::GeoStatus::Ok) {
    ++counters_.bad_position;
    return;
  }
  fix_local_us_ = clock_->to_local_us(sample_us_);
  fix_.x_m = p.x();
  fix_.y_m = p.y();
  fix_.quality = q;
  pending_ = true;
}

void GpsInput::on_release() {
  if (pending_) {
    pending_ = false;
    fix_.sample_tick = tick_of_local_us(current_release().tick, fix_local_us_, config_.tick_us);
    last_ = fix_;
    ++counters_.fixes;
    fixes.write(current_release().tick, fix_);
  }
}

}  // namespace ugv::nodes::master

UGV_REGISTER_MACHINE(ugv::nodes::master::GpsInput);
