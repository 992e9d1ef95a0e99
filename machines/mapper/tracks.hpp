#pragma once
// Persistent obstacle tracks: what the mapper remembers between scans.
//
// Each observation (a fitted circle) updates the nearest track within the gate,
// or starts a fresh one. Centre and radius are each a one-state Kalman filter for
// a static quantity (information-weighted running mean) with a small process
// noise, so that many scans average the range noise down while the track can
// still follow the slow drift of the dead-reckoned frame.
//
// Confidence c in [0, 1]: a hit moves c towards 1 (c += hit_gain (1 - c)); a
// scan in which the track should have been seen but was not — inside the
// field of view and range, and not hidden behind a nearer return — fades it
// (c *= fade). Out of view or occluded, a track keeps its confidence: the world
// is static, and an obstacle behind the vehicle is still there. A track below
// forget_below is forgotten; one further than keep_radius_m from the sensor
// leaves the local map. A track is confirmed (goes into the PTEM) once it has
// confirm_hits hits, and stays so until forgotten.
//
// The radius is gated: once a track is confirmed, an observed radius more than
// radius_gate_sigma standard deviations of the innovation (track and
// observation variance) from the track's is an outlier — a fit of a few points
// at an edge or a grazing angle can claim a small variance for a radius a
// quarter of the true one, and one such fit at a Kalman gain of 0.55 halved a
// 0.127 m post in simulation. The outlier still counts as a hit (centre and
// confidence are updated); its radius is not taken. After
// radius_outliers_to_reset outliers in a row the track's radius is the latest
// observation's: an estimate that persistent evidence contradicts was wrong.
//
// The table is bounded (kCapacity). When it is full, a fresh observation replaces
// the least confident track (ties: the least recently seen), and the eviction
// is counted: a fresh obstacle in front of the vehicle matters more than the
// weakest remembered one.
//
// RAM: 36 bytes per track, 1152 bytes for 32.
#include <cstdint>

#include "machines/mapper/clusters.hpp"
#include "msg/scan.hpp"
#include "machines/mapper/scan_points.hpp"

namespace ugv::mapper {

struct TrackConfig {
  double gate_m = 0.3;          // centre-to-centre association distance
  double merge_m = 0.15;        // two tracks closer than this are one obstacle
  double initial_confidence = 0.3;
  double hit_gain = 0.3;
  double fade = 0.7;            // per scan in view without a hit: 7 scans from 1 to 0.1
  double forget_below = 0.1;
  uint16_t confirm_hits = 3;
  double keep_radius_m = 8.0;
  double occlusion_margin_m = 0.1;   // a return this much nearer hides the track
  double fov_range_margin_m = 0.1;   // the near side must be this far inside max range
  double process_var_centre_m2 = 1e-6;   // (1 mm)^2 per scan
  double process_var_radius_m2 = 1e-6;
  double radius_gate_sigma = 4.0;
  uint8_t radius_outliers_to_reset = 10;
  uint16_t max_range_mm = 3800;
};

struct Track {
  float x_m;
  float y_m;
  float r_m;
  float var_centre_m2;
  float var_radius_m2;
  float confidence;
  uint32_t last_seen_scan;
  uint16_t id;
  uint16_t hits;
  uint8_t misses;   // consecutive scans in view without a hit (saturating)
  uint8_t radius_outliers;  // consecutive observations whose radius failed the gate
  bool confirmed;
  bool wall;
};

struct TrackStats {
  uint32_t created = 0;
  uint32_t updated = 0;
  uint32_t faded = 0;
  uint32_t forgotten = 0;
  uint32_t left_map = 0;   // beyond keep_radius_m
  uint32_t merged = 0;
  uint32_t evicted = 0;    // replaced because the table was full
  uint32_t occluded = 0;   // in view but hidden: not faded
  uint32_t radius_outliers = 0;  // observed radii refused by the gate
  uint32_t radius_resets = 0;    // tracks whose radius was replaced after outliers in a row
};

class TrackTable {
 public:
  static constexpr uint8_t kCapacity = 32;

  explicit TrackTable(const TrackConfig& config = TrackConfig{}) : config_(config) {}

  // One scan: associate and update, fade what was missed, forget, merge.
  void update(const Observation* obs, uint16_t n, const msg::Scan& scan, const ScanPoints& points);
  void clear() { count_ = 0; }

  uint8_t size() const { return count_; }
  const Track& track(uint8_t i) const { return tracks_[i]; }
  uint8_t confirmed_count() const;
  const TrackStats& stats() const { return stats_; }
  const TrackConfig& config() const { return config_; }
  TrackConfig& config() { return config_; }

  // Whether a circle at (x, y, r) should appear in this scan, and if so whether
  // a nearer return hides it: the fade decision, exposed for tests.
  enum class Visibility : uint8_t { OutOfView, Occluded, Visible };
  Visibility visibility(double x_m, double y_m, double r_m, const msg::Scan& scan,
                        const ScanPoints& points) const;

 private:
  void observe(Track& t, const Observation& o);
  uint8_t new_track(const Observation& o);
  void remove(uint8_t i);
  void merge_close();

  TrackConfig config_;
  Track tracks_[kCapacity] = {};
  TrackStats stats_{};
  uint32_t scan_counter_ = 0;
  uint16_t next_id_ = 1;
  uint8_t count_ = 0;
};

}  // namespace ugv::mapper
