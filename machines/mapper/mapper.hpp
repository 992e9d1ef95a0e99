#pragma once
// Mapper: polled at the nav rate (10 Hz), first in the nav slot so that guidance,
// later in the same slot, reads a PTEM built from the newest scan.
//
// Each release it looks at the scan input (a RateTransition written by the CAN
// receiver when a scan is complete and checked). A fresh scan is mapped as soon
// as the pose history covers the times of all its returns: each return placed
// with the pose of its own time, clustered, fitted, associated with the tracks,
// and the PTEM rebuilt from the confirmed tracks. A scan newer than the newest
// pose waits (normally one release at most: dead reckoning runs at 100 Hz).
//
//                        map_first
//   ┌────────┐ ──────────────────────────────▶ ┌──────┐ ──┐ map
//   │ NoScan │ ◀────────────────────────────── │ Live │ ◀─┘
//   └────────┘             stale               └──────┘
//     │    ▲                                     │  ▲
//     │    │ stale_wait                     wait │  │ caught_up, give_up
//     │    │                                     ▼  │
//     │    └─────────────────────────────── ┌──────────┐
//     └───────────────────────────────────▶ │ WaitPose │
//                   wait_first               └──────────┘
//
//   map_first, map, caught_up  a fresh scan the pose history covers: map it
//   wait_first, wait           a fresh scan newer than the newest pose: hold it
//   give_up                    held max_wait_releases (or dropped meanwhile): drop it
//   stale_wait                 give_up when nothing was mapped for stale_releases
//   stale                      nothing mapped for stale_releases
//
// Scans that cannot be mapped at all (bad header, older than the history) are
// dropped when they arrive, and counted. Freshness: fresh() says a scan was
// mapped within stale_releases; the tracks are kept across NoScan (the obstacles did not go away because the
// laser went quiet) but guidance and safety should not trust a stale map.
//
// RAM: scan copy 1380 B + points 5576 B + observations 48 x 24 B + tracks
// 32 x 36 B + PTEM 32 x 48 B: sizeof(Mapper) = 11336 B on the Cortex-M3 (the
// tests print the host's). Stack: about 0.6 KiB in the breakpoint mode (the
// segment table) and 1.5 KiB more in the thesis mode (its circle table).
//
// Time: the whole scan in one release, bounded by the 682 returns, at most 96
// segments, at most 64 points per circle fit and 10 Gauss-Newton iterations,
// and the 32 tracks.
#include <cstdint>

#include "machines/mapper/clusters.hpp"
#include "msg/scan.hpp"
#include "machines/mapper/scan_points.hpp"
#include "machines/mapper/tracks.hpp"
#include "machines/pose_history/pose_history.hpp"
#include "machines/ptem/ptem.hpp"
#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::mapper {

enum class ClusterMode : uint8_t {
  Breakpoint,     // adaptive breakpoint segmentation + circle fit (default)
  ThesisGrowing,  // the thesis's growing circles (corrected), for comparison
};

struct MapperConfig {
  TransformConfig transform{};
  ClusterConfig cluster{};
  GrowingConfig growing{};
  TrackConfig tracks{};
  ClusterMode mode = ClusterMode::Breakpoint;
  // PTEM: restricted level f_r and what is added to an obstacle's radius.
  double restricted_level = 0.05;
  double vehicle_half_width_m = 0.25;
  double margin_m = 0.1;
  // The thesis's circles carry no variance; give them the sensor's.
  double growing_var_m2 = 1e-4;
  uint16_t max_wait_releases = 3;  // 300 ms at 10 Hz
  uint16_t stale_releases = 5;     // 500 ms at 10 Hz
};

struct MapperStats {
  uint32_t scans_mapped = 0;
  uint32_t scans_lost = 0;        // scan counters skipped (lost before the mapper)
  uint32_t scans_bad = 0;         // header inconsistent
  uint32_t scans_too_old = 0;     // older than the pose history
  uint32_t scans_given_up = 0;    // pose never came
  uint32_t scans_superseded = 0;  // a newer scan arrived while one was waiting
  uint32_t ptem_clamped = 0;      // obstacles whose rho had no solution (clamped)
  uint32_t ptem_full = 0;
  // The last mapped scan.
  uint16_t last_points = 0;
  uint16_t last_pose_gaps = 0;
  uint16_t last_observations = 0;
  ClusterStats last_clusters{};
};

enum class MapperState : uint8_t { NoScan, Live, WaitPose };

class Mapper final : public rt::PolledMachine<Mapper, MapperState> {
 public:
  using State = MapperState;
  static constexpr const char* kName = "mapper";
  static constexpr const char* kStateNames[] = {"NoScan", "Live", "WaitPose"};
  static const rt::Rule<Mapper, State> kTable[8];
  static constexpr uint16_t kMaxObservations = 48;

  explicit Mapper(const pose_history::PoseHistory& history,
                  const MapperConfig& config = MapperConfig{}, const char* instance_name = nullptr);

  rt::In<msg::Scan> scans;
  static constexpr auto kInputs = rt::inputs(&Mapper::scans);
  // What guidance steers by, and the tracks behind it (the nav slot's readers).
  rt::Shares<guidance::ThreatField> field{ptem_};
  rt::Shares<TrackTable> track_table{tracks_};
  // When the map's newest scan was measured (a map given in advance does not
  // age): the controller holds the vehicle on a stale map.
  rt::Out<msg::SensorStamps> stamps;

  // A map given in advance (thesis §7.5.1): the PTEM holds these obstacles,
  // grown like mapped ones, and from now on no longer follows the tracks (which
  // are still kept, for comparison). Returns how many were added.
  uint8_t fix_map(const Eigen::Vector2d* centres_nf_m, const double* radii_m, uint8_t count);
  bool map_fixed() const { return map_fixed_; }

  // What guidance reads.
  const ptem::Ptem& ptem() const { return ptem_; }
  // A scan was mapped within stale_releases (also while the next one waits).
  bool fresh() const {
    return state() != State::NoScan && quiet_releases_ < config_.stale_releases;
  }
  const TrackTable& tracks() const { return tracks_; }
  const MapperStats& stats() const { return stats_; }
  const ScanPoints& last_points() const { return points_; }
  const MapperConfig& config() const { return config_; }
  // Master-clock time of step 0 of the newest mapped scan (valid once
  // stats().scans_mapped > 0): how old the map is.
  uint32_t last_mapped_start_us() const { return last_mapped_start_us_; }

  void on_release();

 private:
  bool covered() { return pending_ && coverage_ == TransformStatus::Ok; }
  bool not_yet() {
    return pending_ && (coverage_ == TransformStatus::InFuture || coverage_ == TransformStatus::NoPose);
  }
  bool quiet() { return quiet_releases_ >= config_.stale_releases; }
  // The pose never came, or the scan was dropped while waiting (it fell out of
  // the history when the history restarted).
  bool waited_out() { return !pending_ || waited_ >= config_.max_wait_releases; }
  bool waited_out_quiet() { return waited_out() && quiet(); }
  void map();
  void start_wait() { waited_ = 0; }
  void drop() {
    if (pending_) ++stats_.scans_given_up;
    pending_ = false;
  }
  void rebuild_ptem();
  void publish_stamps();
  bool add_obstacle(const Eigen::Vector2d& mu_nf_m, double radius_m);

  const pose_history::PoseHistory* history_;
  MapperConfig config_;
  msg::Scan scan_{};
  ScanPoints points_{};
  Observation observations_[kMaxObservations] = {};
  TrackTable tracks_;
  ptem::Ptem ptem_;
  MapperStats stats_{};
  uint32_t last_transfer_seq_ = 0;
  uint32_t last_scan_seq_ = 0;
  uint32_t last_mapped_start_us_ = 0;
  uint16_t quiet_releases_ = 0;
  uint16_t waited_ = 0;
  TransformStatus coverage_ = TransformStatus::NoPose;
  bool pending_ = false;
  bool seen_any_ = false;
  bool map_fixed_ = false;
};

inline constexpr rt::Rule<Mapper, MapperState> Mapper::kTable[8] = {
    {State::NoScan, State::Live, "map_first", &Mapper::covered, &Mapper::map},
    {State::NoScan, State::WaitPose, "wait_first", &Mapper::not_yet, &Mapper::start_wait},
    {State::Live, State::Live, "map", &Mapper::covered, &Mapper::map},
    {State::Live, State::WaitPose, "wait", &Mapper::not_yet, &Mapper::start_wait},
    {State::Live, State::NoScan, "stale", &Mapper::quiet, nullptr},
    {State::WaitPose, State::Live, "caught_up", &Mapper::covered, &Mapper::map},
    {State::WaitPose, State::NoScan, "stale_wait", &Mapper::waited_out_quiet, &Mapper::drop},
    {State::WaitPose, State::Live, "give_up", &Mapper::waited_out, &Mapper::drop},
};

}  // namespace ugv::mapper
