#pragma once
// The simulated world: the tank among its obstacles, advanced one base tick at
// a time, with a short history of its states so that sensors can sample the
// vehicle at their own instants (each laser step at its own time) after the
// tick that contains them has run.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "hostsim/world/geometry.hpp"
#include "hostsim/world/tank.hpp"
#include "msg/units.hpp"

namespace ugv::hostsim::world {

inline constexpr int64_t kNsPerS = 1'000'000'000;
inline constexpr int64_t kNsPerMs = 1'000'000;

struct VehicleState {
  msg::Pose pose;
  double speed_mps = 0.0;       // along the heading (negative reversing)
  double yaw_rate_radps = 0.0;  // θ̇, positive clockwise
  double motor_current_a = 0.0;  // both motors
};

// The pose between two ticks: positions interpolated linearly, the heading
// along the shorter way round.
struct TickMotion {
  int64_t start_ns = 0;
  int64_t end_ns = 0;  // pose_at holds for start_ns <= t_ns < end_ns
  int64_t tick_ns = 1;
  msg::Pose from;
  double dx_m = 0.0, dy_m = 0.0, dheading_rad = 0.0;

  static TickMotion between(int64_t start_ns, int64_t tick_ns, const msg::Pose& a, const msg::Pose& b) {
    return {start_ns, start_ns + tick_ns, tick_ns, a, b.x_m - a.x_m, b.y_m - a.y_m,
            msg::wrap_pi(b.heading_rad - a.heading_rad)};
  }
  // Only the tick's start, before the tick has run.
  static TickMotion at_rest(int64_t start_ns, const msg::Pose& a) { return {start_ns, start_ns + 1, 1, a, 0.0, 0.0, 0.0}; }
  bool covers(int64_t t_ns) const { return t_ns >= start_ns && t_ns < end_ns; }
  msg::Pose pose_at(int64_t t_ns) const {
    const int64_t rem = t_ns - start_ns;
    if (rem == 0) return from;
    const double f = fraction(rem);
    return {from.x_m + f * dx_m, from.y_m + f * dy_m, wrap_two_pi(from.heading_rad + f * dheading_rad)};
  }
  // pose_at(t_ns).heading_rad alone.
  double heading_at(int64_t t_ns) const {
    const int64_t rem = t_ns - start_ns;
    if (rem == 0) return from.heading_rad;
    return wrap_two_pi(from.heading_rad + fraction(rem) * dheading_rad);
  }
  double fraction(int64_t rem_ns) const { return static_cast<double>(rem_ns) / static_cast<double>(tick_ns); }
};

// What a sensor may ask of the world. Tests give sensors scripted worlds.
class WorldView {
 public:
  virtual ~WorldView() = default;
  // The vehicle at simulation time t_ns. Between ticks the pose is
  // interpolated; the speeds are the mean over the tick that contains t_ns.
  virtual VehicleState state_at(int64_t t_ns) const = 0;
  // Range to the nearest obstacle along a unit direction, within max_range_m.
  virtual std::optional<double> cast_m(const Vector2d& origin, const Vector2d& dir, double max_range_m) const = 0;
};

class World final : public WorldView {
 public:
  World(const TankParams& tank, const msg::Pose& start, Obstacles obstacles, int64_t tick_ns = kNsPerMs,
        double history_s = 2.0);

  // Duties in effect from the next step on.
  void set_duties(const PwmDuties& d) { tank_.set_duties(d); }
  // Advances one tick: the tank, the history and the collision record.
  void step();
  int64_t time_ns() const { return static_cast<int64_t>(ticks_) * tick_ns_; }
  int64_t tick_ns() const { return tick_ns_; }
  uint64_t ticks() const { return ticks_; }

  // Throws std::out_of_range for a time after time_ns() or older than the
  // history kept: a sensor asking for either is sampled wrongly.
  VehicleState state_at(int64_t t_ns) const override {
    const uint64_t k0 = tick_at(t_ns);
    const int64_t start_ns = static_cast<int64_t>(k0) * tick_ns_;
    if (t_ns == start_ns) return history(k0);
    const VehicleState& a = history(k0);
    const VehicleState& b = history(k0 + 1);
    VehicleState s = b;  // speeds: the mean over the tick containing t
    s.pose = TickMotion::between(start_ns, tick_ns_, a.pose, b.pose).pose_at(t_ns);
    return s;
  }
  // The pose over the tick that contains t_ns, as state_at interpolates it, for
  // a sensor that samples it many times a tick. Throws as state_at does.
  TickMotion motion_at(int64_t t_ns) const {
    const uint64_t k0 = tick_at(t_ns);
    const int64_t start_ns = static_cast<int64_t>(k0) * tick_ns_;
    if (start_ns == time_ns()) return TickMotion::at_rest(start_ns, history(k0).pose);  // the next tick has not run
    return TickMotion::between(start_ns, tick_ns_, history(k0).pose, history(k0 + 1).pose);
  }
  std::optional<double> cast_m(const Vector2d& origin, const Vector2d& dir, double max_range_m) const override {
    return obstacles_.cast_m(origin, dir, max_range_m);
  }

  const Tank& tank() const { return tank_; }
  const Obstacles& obstacles() const { return obstacles_; }
  // Footprint clearance to the nearest obstacle now, and its minimum so far
  // (+inf without obstacles); a collision is a clearance ≤ 0.
  double clearance_m() const {
    if (!clearance_known_) {
      clearance_m_ = exact_clearance_m();
      clearance_known_ = true;
    }
    return clearance_m_;
  }
  double min_clearance_m() const { return min_clearance_m_; }
  bool collided() const { return min_clearance_m_ <= 0.0; }
  // Time of the first contact, if any.
  std::optional<int64_t> first_collision_ns() const { return first_collision_ns_; }

 private:
  VehicleState current_state() const;
  [[noreturn]] static void outside_history(int64_t t_ns, int64_t oldest_ns, int64_t now_ns);
  const VehicleState& history(uint64_t tick) const { return history_[tick & history_mask_]; }
  // The tick that contains t_ns, after checking that t_ns is in the history.
  uint64_t tick_at(int64_t t_ns) const {
    const int64_t now = time_ns();
    const int64_t oldest = std::max<int64_t>(0, now - static_cast<int64_t>(history_ticks_ - 2) * tick_ns_);
    if (t_ns > now || t_ns < oldest) outside_history(t_ns, oldest, now);
    // The 1 ms tick of every simulation: a division by a constant (a multiply).
    return static_cast<uint64_t>(tick_ns_ == kNsPerMs ? t_ns / kNsPerMs : t_ns / tick_ns_);
  }

  Tank tank_;
  Obstacles obstacles_;
  int64_t tick_ns_;
  uint64_t ticks_ = 0;
  // Ring indexed by tick, a power of two long (a mask, not a division, finds
  // an entry); the states of the last history_ticks_ ticks are the history.
  std::vector<VehicleState> history_;
  uint64_t history_mask_;
  size_t history_ticks_;
  double exact_clearance_m() const;

  // A tick's clearance is worked out when asked for or when it may be a new
  // minimum (its lower bound is not above the minimum so far).
  mutable double clearance_m_;
  mutable bool clearance_known_ = true;
  double min_clearance_m_;
  std::optional<int64_t> first_collision_ns_;
};

}  // namespace ugv::hostsim::world
