#include "machines/mapper/tracks.hpp"

#include <cmath>
#include "msg/units.hpp"

namespace ugv::mapper {

namespace {
constexpr double kStepRad = msg::kTwoPi / msg::kStepsPerRevolution;
}  // namespace

uint8_t TrackTable::confirmed_count() const {
  uint8_t n = 0;
  for (uint8_t i = 0; i < count_; ++i) n = static_cast<uint8_t>(n + (tracks_[i].confirmed ? 1 : 0));
  return n;
}

TrackTable::Visibility TrackTable::visibility(double x_m, double y_m, double r_m, const msg::Scan& scan,
                                              const ScanPoints& points) const {
  if (points.count == 0) return Visibility::OutOfView;
  const double dx = x_m - points.sensor_x_m;
  const double dy = y_m - points.sensor_y_m;
  const double dist = std::sqrt(dx * dx + dy * dy);
  const double near_m = dist - r_m;
  // Inside the circle, or its near side beyond what the sensor reliably sees:
  // no evidence either way.
  if (near_m < msg::kMinValidRangeMm * 1e-3) return Visibility::OutOfView;
  if (near_m > config_.max_range_mm * 1e-3 - config_.fov_range_margin_m) {
    return Visibility::OutOfView;
  }
  const double bearing =
      msg::wrap_pi(std::atan2(dy, dx) - points.sensor_heading_rad);
  const double half = std::asin(r_m / dist);
  const double alpha_first = msg::step_bearing_rad(msg::return_step(scan, 0));  // rightmost
  const double alpha_last =
      msg::step_bearing_rad(msg::return_step(scan, static_cast<uint16_t>(points.count - 1u)));
  if (bearing + half > alpha_first || bearing - half < alpha_last) return Visibility::OutOfView;
  // The return looking at the track's centre.
  const double step = msg::kFrontStep - bearing / kStepRad;
  const double index = (step - scan.first_step - (scan.cluster_count - 1) * 0.5) / scan.cluster_count;
  long i = std::lround(index);
  if (i < 0) i = 0;
  if (i >= points.count) i = points.count - 1;
  const uint16_t r_mm = scan.range_mm[i];
  const bool in_range = r_mm >= msg::kMinValidRangeMm && r_mm <= config_.max_range_mm;
  if (in_range && r_mm * 1e-3 < near_m - config_.occlusion_margin_m) return Visibility::Occluded;
  // A return that could not be placed (pose gap) is no evidence of absence.
  if (in_range && !points.is_valid(static_cast<uint16_t>(i))) return Visibility::Occluded;
  return Visibility::Visible;
}

void TrackTable::observe(Track& t, const Observation& o) {
  const double kc = t.var_centre_m2 / (t.var_centre_m2 + o.var_centre_m2);
  t.x_m = static_cast<float>(t.x_m + kc * (o.x_m - t.x_m));
  t.y_m = static_cast<float>(t.y_m + kc * (o.y_m - t.y_m));
  t.var_centre_m2 =
      static_cast<float>((1.0 - kc) * t.var_centre_m2 + config_.process_var_centre_m2);
  const double innovation_m = static_cast<double>(o.r_m) - t.r_m;
  const double innovation_var = static_cast<double>(t.var_radius_m2) + o.var_radius_m2;
  const double gate = config_.radius_gate_sigma;
  if (t.confirmed && innovation_m * innovation_m > gate * gate * innovation_var) {
    ++stats_.radius_outliers;
    if (t.radius_outliers < UINT8_MAX) ++t.radius_outliers;
    if (t.radius_outliers >= config_.radius_outliers_to_reset) {
      t.r_m = o.r_m;
      t.var_radius_m2 = o.var_radius_m2;
      t.radius_outliers = 0;
      ++stats_.radius_resets;
    }
  } else {
    t.radius_outliers = 0;
    const double kr = t.var_radius_m2 / innovation_var;
    t.r_m = static_cast<float>(t.r_m + kr * innovation_m);
    t.var_radius_m2 =
        static_cast<float>((1.0 - kr) * t.var_radius_m2 + config_.process_var_radius_m2);
  }
  t.confidence = static_cast<float>(t.confidence + config_.hit_gain * (1.0 - t.confidence));
  if (t.hits < UINT16_MAX) ++t.hits;
  t.misses = 0;
  t.last_seen_scan = scan_counter_;
  t.wall = o.wall;
  if (t.hits >= config_.confirm_hits) t.confirmed = true;
  ++stats_.updated;
}

uint8_t TrackTable::new_track(const Observation& o) {
  uint8_t slot = count_;
  if (count_ == kCapacity) {
    slot = 0;
    for (uint8_t i = 1; i < count_; ++i) {
      const Track& a = tracks_[i];
      const Track& b = tracks_[slot];
      if (a.confidence < b.confidence ||
          (a.confidence == b.confidence &&
           static_cast<int32_t>(a.last_seen_scan - b.last_seen_scan) < 0)) {
        slot = i;
      }
    }
    ++stats_.evicted;
  } else {
    ++count_;
  }
  Track& t = tracks_[slot];
  t.x_m = static_cast<float>(o.x_m);
  t.y_m = static_cast<float>(o.y_m);
  t.r_m = static_cast<float>(o.r_m);
  t.var_centre_m2 = static_cast<float>(o.var_centre_m2);
  t.var_radius_m2 = static_cast<float>(o.var_radius_m2);
  t.confidence = static_cast<float>(config_.initial_confidence);
  t.last_seen_scan = scan_counter_;
  t.id = next_id_;
  next_id_ = static_cast<uint16_t>(next_id_ == UINT16_MAX ? 1u : next_id_ + 1u);
  t.hits = 1;
  t.misses = 0;
  t.radius_outliers = 0;
  t.confirmed = config_.confirm_hits <= 1;
  t.wall = o.wall;
  ++stats_.created;
  return slot;
}

void TrackTable::remove(uint8_t i) {
  tracks_[i] = tracks_[count_ - 1u];
  --count_;
}

void TrackTable::merge_close() {
  const double merge2 = config_.merge_m * config_.merge_m;
  for (uint8_t a = 0; a < count_; ++a) {
    for (uint8_t b = static_cast<uint8_t>(a + 1u); b < count_;) {
      Track& ta = tracks_[a];
      const Track& tb = tracks_[b];
      const double dx = static_cast<double>(tb.x_m) - ta.x_m;
      const double dy = static_cast<double>(tb.y_m) - ta.y_m;
      if (dx * dx + dy * dy >= merge2) {
        ++b;
        continue;
      }
      // Information-weighted, as if b's estimate were one more observation of a.
      const double kc = ta.var_centre_m2 / (ta.var_centre_m2 + tb.var_centre_m2);
      ta.x_m = static_cast<float>(ta.x_m + kc * dx);
      ta.y_m = static_cast<float>(ta.y_m + kc * dy);
      ta.var_centre_m2 = static_cast<float>((1.0 - kc) * ta.var_centre_m2);
      // Radii that fail the gate are not averaged: the one of more hits stands.
      const double dr = static_cast<double>(tb.r_m) - ta.r_m;
      const double s_r = static_cast<double>(ta.var_radius_m2) + tb.var_radius_m2;
      if (dr * dr <= config_.radius_gate_sigma * config_.radius_gate_sigma * s_r) {
        const double kr = ta.var_radius_m2 / s_r;
        ta.r_m = static_cast<float>(ta.r_m + kr * dr);
        ta.var_radius_m2 = static_cast<float>((1.0 - kr) * ta.var_radius_m2);
      } else if (tb.hits > ta.hits) {
        ta.r_m = tb.r_m;
        ta.var_radius_m2 = tb.var_radius_m2;
      }
      if (tb.confidence > ta.confidence) {
        ta.confidence = tb.confidence;
        ta.id = tb.id;  // the more trusted identity survives
      }
      ta.hits = static_cast<uint16_t>(ta.hits + tb.hits < UINT16_MAX ? ta.hits + tb.hits : UINT16_MAX);
      ta.confirmed = ta.confirmed || tb.confirmed;
      if (static_cast<int32_t>(tb.last_seen_scan - ta.last_seen_scan) > 0) {
        ta.last_seen_scan = tb.last_seen_scan;
      }
      ta.misses = ta.misses < tb.misses ? ta.misses : tb.misses;
      remove(b);
      ++stats_.merged;
    }
  }
}

void TrackTable::update(const Observation* obs, uint16_t n, const msg::Scan& scan,
                        const ScanPoints& points) {
  ++scan_counter_;
  const double gate2 = config_.gate_m * config_.gate_m;
  for (uint16_t k = 0; k < n; ++k) {
    const Observation& o = obs[k];
    uint8_t best = kCapacity;
    double best_d2 = gate2;
    for (uint8_t i = 0; i < count_; ++i) {
      const double dx = o.x_m - tracks_[i].x_m;
      const double dy = o.y_m - tracks_[i].y_m;
      const double d2 = dx * dx + dy * dy;
      if (d2 < best_d2) {
        best = i;
        best_d2 = d2;
      }
    }
    if (best != kCapacity) {
      observe(tracks_[best], o);
    } else {
      new_track(o);
    }
  }
  const double keep2 = config_.keep_radius_m * config_.keep_radius_m;
  for (uint8_t i = count_; i-- > 0;) {
    Track& t = tracks_[i];
    const double dx = t.x_m - points.sensor_x_m;
    const double dy = t.y_m - points.sensor_y_m;
    if (dx * dx + dy * dy > keep2) {
      remove(i);
      ++stats_.left_map;
      continue;
    }
    if (t.last_seen_scan == scan_counter_) continue;
    switch (visibility(t.x_m, t.y_m, t.r_m, scan, points)) {
      case Visibility::Visible:
        t.confidence = static_cast<float>(t.confidence * config_.fade);
        if (t.misses < UINT8_MAX) ++t.misses;
        ++stats_.faded;
        break;
      case Visibility::Occluded: ++stats_.occluded; break;
      case Visibility::OutOfView: break;
    }
    if (t.confidence < config_.forget_below) {
      remove(i);
      ++stats_.forgotten;
    }
  }
  merge_close();
}

}  // namespace ugv::mapper
