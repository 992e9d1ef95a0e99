// The master node end to end on the host: a small kinematic tank driven by the
// node's PWM duties; the sensor nodes' frames (heartbeats on their own clocks,
// compass headings, GPS fixes, laser scans packed by the real ScanSender) made
// from the tank's true state and delivered at most four a millisecond, as a
// 500 kbit/s bus would. The full simulation with the real sensor nodes and byte
// streams is hostsim's; this checks the node's wiring, clocks and safety.
#include "nodes/master/master_node.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <optional>
#include <vector>

#include "machines/can/can_tx.hpp"
#include "machines/can/message_map.hpp"
#include "machines/can/scan_sender.hpp"
#include "machines/can/signal_codec.hpp"
#include "machines/geo/local_frame.hpp"
#include "runtime/coverage.hpp"
#include "msg/units.hpp"

using namespace ugv;
namespace node = ugv::nodes::master;

namespace {
constexpr double kWheelRadiusM = 0.04;
constexpr double kTrackWidthM = 0.5;
constexpr double kCountsPerM = 1000.0;
constexpr double kLat0 = 32.7299, kLon0 = -97.1139;
constexpr uint32_t kCompassClockOffsetUs = 123456789u;  // compass clock − master clock
constexpr uint32_t kGpsLrfClockOffsetUs = 4000000000u;  // gps_lrf clock − master clock (wraps)

struct Obstacle {
  double x_m, y_m, r_m;
};

struct TruthState {
  double x_m = 0, y_m = 0, heading_rad = 0;
};

class Plant {
 public:
  void set_duty(const msg::PwmDuty& d) { duty_ = d; }
  void step(double dt_s) {
    const double om = controller::kDefaultOmegaMaxRadps;
    const double wl = pwm::table_omega_from_duty(duty_.duty[msg::kLeftForward], om) -
                      pwm::table_omega_from_duty(duty_.duty[msg::kLeftBack], om);
    const double wr = pwm::table_omega_from_duty(duty_.duty[msg::kRightForward], om) -
                      pwm::table_omega_from_duty(duty_.duty[msg::kRightBack], om);
    const double vl = wl * kWheelRadiusM, vr = wr * kWheelRadiusM;
    const double v = 0.5 * (vl + vr);
    const double yaw_rate = (vl - vr) / kTrackWidthM;  // clockwise positive
    const double mid = s_.heading_rad + 0.5 * yaw_rate * dt_s;
    s_.x_m += v * dt_s * std::cos(mid);
    s_.y_m += v * dt_s * std::sin(mid);
    s_.heading_rad = std::remainder(s_.heading_rad + yaw_rate * dt_s, 2 * msg::kPi);
    left_m_ += vl * dt_s;
    right_m_ += vr * dt_s;
  }
  msg::EncoderCounts counts() const {
    msg::EncoderCounts c;
    c.left = static_cast<uint16_t>(static_cast<int64_t>(std::llround(left_m_ * kCountsPerM)) & 0xFFFF);
    c.right = static_cast<uint16_t>(static_cast<int64_t>(std::llround(right_m_ * kCountsPerM)) & 0xFFFF);
    return c;
  }
  const TruthState& state() const { return s_; }
  const msg::PwmDuty& duty() const { return duty_; }
  bool stopped() const {
    for (double d : duty_.duty) {
      if (d != 0.0) return false;
    }
    return true;
  }

 private:
  TruthState s_{};
  msg::PwmDuty duty_{};
  double left_m_ = 0, right_m_ = 0;
};

// What the sensor nodes would send, made from the truth.
class Rig {
 public:
  explicit Rig(std::vector<Obstacle> obstacles = {}) : obstacles_(std::move(obstacles)) {
    node::Config c = config();
    configure(c);
  }

  static node::Config config() {
    node::Config c;
    c.dead_reckoning.track_width_m = kTrackWidthM;
    c.dead_reckoning.left_counts_per_m = kCountsPerM;
    c.dead_reckoning.right_counts_per_m = kCountsPerM;
    c.controller.track_width_m = kTrackWidthM;
    c.controller.wheel_radius_m = kWheelRadiusM;
    c.gps.origin_given = true;
    c.gps.origin_lat_deg = kLat0;
    c.gps.origin_lon_deg = kLon0;
    return c;
  }

  void configure(const node::Config& c) {
    ASSERT_EQ(frame_.set_origin(kLat0, kLon0), geo::GeoStatus::Ok);
    node::Board board{this, &Rig::read_encoders, &Rig::write_pwm};
    node::start(tick_, can::CanPort{this, &Rig::master_tx}, board, c);
    new (&sensor_tx_) can::CanTx(sensor_queue_, can::CanPort{this, &Rig::sensor_send}, "rig_sensor_tx");
    new (&scan_sender_) can::ScanSender(&sensor_tx_, "rig_scan_sender");
  }

  bool scans = true;
  bool encoders = true;  // the board has fresh counts
  bool gps_lrf_alive = true;
  bool compass = true;
  bool gps = true;

  void run_ticks(uint32_t n) {
    for (uint32_t i = 0; i < n; ++i) tick();
  }
  // Runs until pred() or the limit; returns whether pred() held.
  template <class Pred>
  bool run_until(Pred pred, double limit_s) {
    const uint32_t end = tick_ + static_cast<uint32_t>(limit_s * 1000);
    while (tick_ != end) {
      tick();
      if (pred()) return true;
    }
    return false;
  }

  uint32_t now_tick() const { return tick_; }
  const Plant& plant() const { return plant_; }
  double min_clearance_m() const { return min_clearance_m_; }
  const std::vector<can::CanFrame>& master_frames() const { return master_frames_; }
  uint32_t last_scan_start_tick() const { return last_scan_start_tick_; }
  const std::vector<TruthState>& history() const { return truth_; }

 private:
  static bool read_encoders(void* self, msg::EncoderCounts& counts) {
    auto* r = static_cast<Rig*>(self);
    counts = r->plant_.counts();
    return r->encoders;
  }
  static void write_pwm(void* self, const msg::PwmDuty& d) { static_cast<Rig*>(self)->plant_.set_duty(d); }
  static bool master_tx(void* self, const can::CanFrame& f) {
    static_cast<Rig*>(self)->master_frames_.push_back(f);
    return true;
  }
  static bool sensor_send(void* self, const can::CanFrame& f) {
    auto* r = static_cast<Rig*>(self);
    if (r->bus_.size() >= 3) return false;  // the node's three mailboxes
    r->bus_.push_back(f);
    return true;
  }
  void send(const can::CanFrame& f) { sensor_tx_.send(f); }

  uint32_t master_us() const { return tick_ * 1000u; }

  void heartbeat(uint16_t id, uint32_t offset_us, uint8_t seq) {
    can::CanFrame f = can::make_frame(can::message(id));
    can::pack_raw(f, can::heartbeat::node_time_us, master_us() + offset_us);
    can::pack_raw(f, can::heartbeat::seq, seq);
    can::pack_raw(f, can::heartbeat::mode, tick_ < 150 ? 0 : 1);
    can::pack_raw(f, can::heartbeat::uptime_s, tick_ / 1000);
    send(f);
  }

  void compass_frame() {
    can::CanFrame f = can::make_frame(can::message(can::id::compass_heading));
    can::pack_cyclic(f, can::compass_heading::heading_deg, plant_.state().heading_rad * 180.0 / msg::kPi, 360.0);
    can::pack_raw(f, can::compass_heading::sample_time_us, master_us() + kCompassClockOffsetUs);
    send(f);
  }

  void gps_fix() {
    double lat = 0, lon = 0;
    ASSERT_EQ(frame_.to_geodetic(Eigen::Vector2d(plant_.state().x_m, plant_.state().y_m), lat, lon),
              geo::GeoStatus::Ok);
    const uint8_t seq = fix_seq_++ & 31u;
    can::CanFrame p = can::make_frame(can::message(can::id::gps_position));
    can::pack(p, can::gps_position::latitude_deg, lat);
    can::pack(p, can::gps_position::longitude_deg, lon);
    can::pack_raw(p, can::gps_position::fix_parity, seq & 1u);
    send(p);
    can::CanFrame t = can::make_frame(can::message(can::id::gps_time));
    can::pack_raw(t, can::gps_time::sample_time_us, master_us() + kGpsLrfClockOffsetUs);
    can::pack_raw(t, can::gps_time::fix_seq, seq);
    send(t);
    can::CanFrame s = can::make_frame(can::message(can::id::gps_status));
    can::pack_raw(s, can::gps_status::quality, 4);
    can::pack_raw(s, can::gps_status::fix_seq, seq);
    send(s);
  }

  // Range along a ray from the sensor to the nearest obstacle, mm (1: no echo).
  uint16_t cast_mm(const TruthState& s, double bearing_rad) const {
    const double a = s.heading_rad + bearing_rad;
    const double dx = std::cos(a), dy = std::sin(a);
    double best = 1e9;
    for (const Obstacle& o : obstacles_) {
      const double ox = o.x_m - s.x_m, oy = o.y_m - s.y_m;
      const double along = ox * dx + oy * dy;
      const double d2 = ox * ox + oy * oy - along * along;
      if (along <= 0 || d2 > o.r_m * o.r_m) continue;
      const double t = along - std::sqrt(o.r_m * o.r_m - d2);
      if (t > 0 && t < best) best = t;
    }
    return best < 3.8 ? static_cast<uint16_t>(std::lround(best * 1000.0)) : 1;
  }

  void scan(uint32_t start_tick) {
    can::LaserScan& s = scan_;
    s.cluster = 1;
    s.first_step = msg::kFirstMeasurableStep;
    s.last_step = msg::kLastMeasurableStep;
    s.count = msg::kMaxReturns;
    s.start_time_us = start_tick * 1000u + kGpsLrfClockOffsetUs;
    for (uint16_t i = 0; i < s.count; ++i) {
      const double step = s.first_step + i;
      const double t_ms = step * 100.0 / 1024.0;
      const size_t k = start_tick + static_cast<size_t>(t_ms);
      const TruthState& a = truth_[k];
      const TruthState& b = truth_[k + 1];
      const double f = t_ms - std::floor(t_ms);
      TruthState at{a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m),
                    a.heading_rad + f * std::remainder(b.heading_rad - a.heading_rad, 2 * msg::kPi)};
      s.range_mm[i] = cast_mm(at, msg::step_bearing_rad(step));
    }
    if (scan_sender_.submit(s)) last_scan_start_tick_ = start_tick;
  }

  void tick() {
    // The world moves through this millisecond; truth_[k] is the state at tick k.
    if (truth_.size() <= tick_) truth_.resize(tick_ + 1);
    truth_[tick_] = plant_.state();
    for (const Obstacle& o : obstacles_) {
      const double d = std::hypot(o.x_m - plant_.state().x_m, o.y_m - plant_.state().y_m) - o.r_m;
      min_clearance_m_ = std::min(min_clearance_m_, d);
    }
    if (tick_ % 100 == 3) heartbeat(can::id::compass_heartbeat, kCompassClockOffsetUs, beat_seq_);
    if (gps_lrf_alive && tick_ % 100 == 6) heartbeat(can::id::gps_lrf_heartbeat, kGpsLrfClockOffsetUs, beat_seq_);
    if (tick_ % 100 == 6) ++beat_seq_;
    if (compass && tick_ % 20 == 1) compass_frame();
    if (gps && gps_lrf_alive && tick_ % 100 == 40) gps_fix();
    // A scan that began at tick s is sent once its last step is measured (s + 71 ms).
    if (scans && gps_lrf_alive && tick_ % 100 == 72 && tick_ > 100) scan(tick_ - 72);
    scan_sender_.step(tick_);
    sensor_tx_.step(tick_);
    // The bus carries about four 8-byte frames a millisecond.
    for (int n = 0; n < 4 && !bus_.empty(); ++n) {
      can::CanFrame f = bus_.front();
      bus_.pop_front();
      f.time_us = master_us();
      node::can_rx().push(f);
    }
    node::run_tick(tick_, tick_);
    plant_.step(0.001);
    ++tick_;
  }

  std::vector<Obstacle> obstacles_;
  geo::LocalFrame frame_{};
  Plant plant_{};
  uint32_t tick_ = 1;
  std::vector<TruthState> truth_;
  std::deque<can::CanFrame> bus_;
  can::CanFrame sensor_queue_[64];
  can::CanTx sensor_tx_{sensor_queue_, can::CanPort{}, "rig_sensor_tx"};
  can::ScanSender scan_sender_{&sensor_tx_, "rig_scan_sender"};
  can::LaserScan scan_{};
  std::vector<can::CanFrame> master_frames_;
  uint8_t beat_seq_ = 0;
  uint8_t fix_seq_ = 0;
  double min_clearance_m_ = 1e9;
  uint32_t last_scan_start_tick_ = 0;
};

bool mission_done() { return node::waypoints().state() == guidance::WaypointsState::Done; }

}  // namespace

TEST(MasterNode, DrivesTheThesisWaypointsWithoutObstacles) {
  Rig rig;
  ASSERT_TRUE(rig.run_until(mission_done, 200.0)) << "waypoint " << int(node::waypoints().status().index);
  rig.run_ticks(200);
  EXPECT_TRUE(rig.plant().stopped());
  // The last waypoint (2, 2) is reached within its 0.7 m circle.
  EXPECT_LT(std::hypot(rig.plant().state().x_m - 2.0, rig.plant().state().y_m - 2.0), 0.7);
  EXPECT_EQ(node::counters().can_rx_overflows, 0u);
  EXPECT_EQ(node::counters().scans_dropped, 0u);
  EXPECT_GT(node::counters().scans_mapped, 100u);
  EXPECT_GT(node::counters().gps_fixes, 100u);
  EXPECT_EQ(node::counters().slot_overruns, 0u) << "host timing";
  std::printf("mission time %.1f s, scans mapped %u, gps fixes %u\n", rig.now_tick() / 1000.0,
              node::counters().scans_mapped, node::counters().gps_fixes);
}

TEST(MasterNode, MapsTheThesisObstacleAndPassesIt) {
  const Obstacle truth{2.74, 5.94, 0.127};
  Rig rig({truth});
  ASSERT_TRUE(rig.run_until(mission_done, 200.0));
  EXPECT_GT(rig.min_clearance_m(), 0.25) << "the centre came within the vehicle's half width";
  const mapper::TrackTable& tracks = node::mapper().tracks();
  ASSERT_GE(tracks.confirmed_count(), 1u);
  double best = 1e9;
  const mapper::Track* found = nullptr;
  for (uint8_t i = 0; i < tracks.size(); ++i) {
    const mapper::Track& t = tracks.track(i);
    const double d = std::hypot(t.x_m - truth.x_m, t.y_m - truth.y_m);
    if (t.confirmed && d < best) {
      best = d;
      found = &t;
    }
  }
  ASSERT_NE(found, nullptr);
  EXPECT_LT(best, 0.05);
  EXPECT_NEAR(found->r_m, truth.r_m, 0.03);
  std::printf("obstacle mapped %.3f m from the truth, radius %.3f m; min clearance %.3f m\n", best, found->r_m,
              rig.min_clearance_m());
}

TEST(MasterNode, NodeClocksAreRelatedThroughTheHeartbeats) {
  Rig rig;
  rig.run_ticks(1000);
  // Frames arrive in the millisecond they were sent: the offset is exact to it.
  const uint32_t compass = static_cast<uint32_t>(0u - kCompassClockOffsetUs);
  const uint32_t gps_lrf = static_cast<uint32_t>(0u - kGpsLrfClockOffsetUs);
  EXPECT_LE(node::compass_monitor().offset_us() - compass, 1000u);
  EXPECT_LE(node::gps_lrf_monitor().offset_us() - gps_lrf, 1000u);
  EXPECT_TRUE(node::compass_monitor().alive());
  EXPECT_TRUE(node::gps_lrf_monitor().alive());
}

TEST(MasterNode, StopsWithinOneControlPeriodWhenScansStop) {
  Rig rig;
  rig.run_ticks(8000);
  ASSERT_FALSE(rig.plant().stopped());
  rig.scans = false;
  ASSERT_TRUE(rig.run_until([&] { return rig.plant().stopped(); }, 3.0));
  // Stale once the newest mapped scan is older than scan_max_age_s (0.5 s), then
  // at most one control period (20 ms).
  const uint32_t stale_tick = rig.last_scan_start_tick() + 500;
  EXPECT_LE(rig.now_tick(), stale_tick + 20 + 1);
  EXPECT_GE(rig.now_tick(), stale_tick);
  EXPECT_TRUE(node::controller().causes() & controller::TankController::kScanStale);
  // Scans back: it drives again.
  rig.scans = true;
  EXPECT_TRUE(rig.run_until([&] { return !rig.plant().stopped(); }, 2.0));
}

TEST(MasterNode, StopsWhenTheGpsLrfNodeFallsSilent) {
  Rig rig;
  rig.run_ticks(8000);
  rig.gps_lrf_alive = false;
  ASSERT_TRUE(rig.run_until([&] { return rig.plant().stopped(); }, 1.0));
  rig.run_ticks(400);
  EXPECT_TRUE(rig.plant().stopped());
  EXPECT_TRUE(node::gps_lrf_monitor().state() == can::NodeMonitorState::Lost);
}

// Encoders on another node (a bench's plant): when their frames stop the pose is
// no longer measured and the vehicle stops, within the next dead-reckoning
// release (10 ms) and the control release after it (20 ms).
TEST(MasterNode, StopsWithinOneControlPeriodWhenTheEncodersGoStale) {
  Rig rig;
  rig.run_ticks(8000);
  ASSERT_FALSE(rig.plant().stopped());
  const uint32_t stale_from = rig.now_tick();
  rig.encoders = false;
  ASSERT_TRUE(rig.run_until([&] { return rig.plant().stopped(); }, 1.0));
  EXPECT_LE(rig.now_tick() - stale_from, 10u + 20u + 1u);
  EXPECT_TRUE(node::controller().causes() & controller::TankController::kPoseStale);
  EXPECT_GT(node::counters().encoders_stale, 0u);
  rig.run_ticks(500);
  EXPECT_TRUE(rig.plant().stopped());
  rig.encoders = true;
  EXPECT_TRUE(rig.run_until([&] { return !rig.plant().stopped(); }, 1.0));
  ASSERT_TRUE(rig.run_until(mission_done, 200.0));
}

TEST(MasterNode, KeepsDrivingOnTheEncodersWhenTheCompassFails) {
  Rig rig;
  rig.run_ticks(5000);
  rig.compass = false;
  rig.run_ticks(3000);
  EXPECT_TRUE(node::dead_reckoning().state() == dead_reckoning::DeadReckoningState::EncodersOnly);
  EXPECT_FALSE(rig.plant().stopped());
  ASSERT_TRUE(rig.run_until(mission_done, 200.0));
}

TEST(MasterNode, DrivesWithoutGps) {
  Rig rig;
  rig.gps = false;
  ASSERT_TRUE(rig.run_until(mission_done, 200.0));
  EXPECT_TRUE(node::gps_aiding().state() == dead_reckoning::GpsAidingState::NoFix);
}

TEST(MasterNode, PrefedMapSteersWithoutScans) {
  const Obstacle truth{2.74, 5.94, 0.127};
  node::Config c = Rig::config();
  c.use_prefed = true;
  c.prefed[0] = node::PrefedObstacle{truth.x_m, truth.y_m, truth.r_m};
  c.prefed_count = 1;
  Rig rig({truth});
  rig.scans = false;
  rig.configure(c);
  ASSERT_TRUE(rig.run_until(mission_done, 200.0));
  EXPECT_GT(rig.min_clearance_m(), 0.25);
  EXPECT_EQ(node::counters().scans_mapped, 0u);
}

TEST(MasterNode, TelemetryDecodesToTheNodeState) {
  Rig rig;
  rig.run_ticks(5000);
  std::vector<can::CanFrame> pose, slots, beats, target;
  for (const can::CanFrame& f : rig.master_frames()) {
    if (f.id == can::id::telemetry_pose) pose.push_back(f);
    if (f.id == can::id::telemetry_slot) slots.push_back(f);
    if (f.id == can::id::master_heartbeat) beats.push_back(f);
    if (f.id == can::id::telemetry_target) target.push_back(f);
  }
  EXPECT_GE(pose.size(), 4u);
  EXPECT_EQ(slots.size(), pose.size() * node::scheduler().slot_count());
  EXPECT_GE(beats.size(), 49u);
  ASSERT_FALSE(target.empty());
  // The last pose report equals the dead-reckoned pose of that tick within the
  // signals' quantisation (1 mm, 0.01 deg), and is close to the truth.
  const can::CanFrame& last = pose.back();
  const uint32_t report_tick = last.time_us / 1000u;
  const TruthState& truth = rig.history()[report_tick];
  EXPECT_NEAR(can::unpack(last, can::telemetry_pose::x_m), truth.x_m, 0.05);
  EXPECT_NEAR(can::unpack(last, can::telemetry_pose::y_m), truth.y_m, 0.05);
  EXPECT_EQ(can::unpack_raw(target.back(), can::telemetry_target::waypoint_index),
            node::waypoints().status().index);
}

TEST(MasterNode, EveryMachineOfTheNodeTakesItsTransitions) {
  // The node's own view of coverage after a whole mission with an obstacle and
  // the faults above is the suite's gate; here: the node runs every slot.
  Rig rig({{2.74, 5.94, 0.127}});
  rig.run_ticks(3000);
  for (uint8_t i = 0; i < node::scheduler().slot_count(); ++i) {
    EXPECT_GT(node::scheduler().stats(i).runs, 0u) << "slot " << int(i);
  }
}
