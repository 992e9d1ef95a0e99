#include "machines/mapper/mapper.hpp"

#include <cstring>

namespace ugv::mapper {

Mapper::Mapper(const pose_history::PoseHistory& history, const MapperConfig& config,
               const char* instance_name)
    : PolledMachine(instance_name, State::NoScan),
      history_(&history),
      config_(config),
      tracks_(config.tracks),
      ptem_(config.restricted_level),
      quiet_releases_(config.stale_releases) {
  // The tracks judge visibility with the same range limit as the transform.
  tracks_.config().max_range_mm = config.transform.max_range_mm;
}

void Mapper::on_release() {
  if (quiet_releases_ < UINT16_MAX) ++quiet_releases_;
  if (state() == State::WaitPose && waited_ < UINT16_MAX) ++waited_;
  if (scans.bound()) {
    const rt::Sample<msg::Scan>& s = scans.read(current_release().tick);
    // The transfer's sequence number tells a fresh scan from a held one; the
    // scan's own counter tells scans lost before the receiver.
    if (s.seq != 0 && s.seq != last_transfer_seq_) {
      last_transfer_seq_ = s.seq;
      const uint32_t gap = s.value.seq - last_scan_seq_;
      if (seen_any_ && gap > 1u && gap < 0x80000000u) stats_.scans_lost += gap - 1u;
      last_scan_seq_ = s.value.seq;
      seen_any_ = true;
      if (pending_) ++stats_.scans_superseded;
      std::memcpy(&scan_, &s.value, sizeof scan_);
      pending_ = true;
      waited_ = 0;
    }
  }
  if (pending_) {
    coverage_ = scan_coverage(scan_, *history_);
    if (coverage_ == TransformStatus::BadScan) {
      ++stats_.scans_bad;
      pending_ = false;
    } else if (coverage_ == TransformStatus::TooOld) {
      ++stats_.scans_too_old;
      pending_ = false;
    }
  }
  publish_stamps();
}

void Mapper::publish_stamps() {
  const uint32_t tick = current_release().tick;
  msg::SensorStamps s;
  if (map_fixed_) {
    s.scan_seen = true;
    s.scan_tick = tick;
  } else {
    s.scan_seen = stats_.scans_mapped != 0;
    s.scan_tick = msg::tick_of_local_us(tick, last_mapped_start_us_);
  }
  stamps.write(tick, s);
}

void Mapper::map() {
  pending_ = false;
  quiet_releases_ = 0;
  last_mapped_start_us_ = scan_.start_us;
  transform_scan(scan_, *history_, config_.transform, points_);
  uint16_t n = 0;
  if (config_.mode == ClusterMode::Breakpoint) {
    n = breakpoint_observations(scan_, points_, config_.cluster, observations_, kMaxObservations,
                                stats_.last_clusters);
  } else {
    GrowingCircle circles[kMaxObservations];
    uint16_t forced = 0;
    const uint16_t nc = growing_circles(points_, config_.growing, circles, kMaxObservations, forced);
    stats_.last_clusters = ClusterStats{};
    stats_.last_clusters.segments = nc;
    stats_.last_clusters.circles = nc;
    stats_.last_clusters.observations_dropped = forced;
    for (uint16_t i = 0; i < nc; ++i) {
      observations_[n++] = make_observation(circles[i].x_m, circles[i].y_m, circles[i].r_m,
                                            config_.growing_var_m2, config_.growing_var_m2, false);
    }
  }
  tracks_.update(observations_, n, scan_, points_);
  rebuild_ptem();
  ++stats_.scans_mapped;
  stats_.last_points = points_.valid;
  stats_.last_pose_gaps = points_.pose_gaps;
  stats_.last_observations = n;
  publish_stamps();
}

void Mapper::rebuild_ptem() {
  if (map_fixed_) return;
  ptem_.clear();
  for (uint8_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_.track(i);
    if (t.confirmed) add_obstacle(Eigen::Vector2d(t.x_m, t.y_m), t.r_m);
  }
}

uint8_t Mapper::fix_map(const Eigen::Vector2d* centres_nf_m, const double* radii_m, uint8_t count) {
  map_fixed_ = true;
  ptem_.clear();
  uint8_t added = 0;
  for (uint8_t i = 0; i < count; ++i) added += add_obstacle(centres_nf_m[i], radii_m[i]) ? 1 : 0;
  return added;
}

bool Mapper::add_obstacle(const Eigen::Vector2d& mu, double radius_m) {
  const double grow_m = config_.vehicle_half_width_m + config_.margin_m;
  ptem::AddStatus s = ptem_.add(mu, radius_m + grow_m);
  if (s == ptem::AddStatus::NoSolution) {
    // An obstacle larger than one Gaussian can cover at this f_r: keep it in
    // the map as large as possible rather than drop it, and count it.
    ++stats_.ptem_clamped;
    s = ptem_.add(mu, ptem_.max_boundary_radius() * (1.0 - 1e-9));
  }
  if (s == ptem::AddStatus::Full) ++stats_.ptem_full;
  return s == ptem::AddStatus::Ok;
}

}  // namespace ugv::mapper

UGV_REGISTER_MACHINE(ugv::mapper::Mapper);
