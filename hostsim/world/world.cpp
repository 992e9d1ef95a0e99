#include "hostsim/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ugv::hostsim::world {

World::World(const TankParams& tank, const msg::Pose& start, Obstacles obstacles, int64_t tick_ns, double history_s)
    : tank_(tank, start), obstacles_(std::move(obstacles)), tick_ns_(tick_ns) {
  if (tick_ns <= 0) throw std::invalid_argument("world: tick must be positive");
  history_ticks_ = static_cast<size_t>(std::ceil(history_s * kNsPerS / static_cast<double>(tick_ns))) + 2;
  size_t ring = 1;
  while (ring < history_ticks_) ring *= 2;
  history_.assign(ring, current_state());
  history_mask_ = ring - 1;
  clearance_m_ = obstacles_.clearance_m(tank_.pose(), tank_.footprint());
  min_clearance_m_ = clearance_m_;
  if (clearance_m_ <= 0.0) first_collision_ns_ = 0;
}

VehicleState World::current_state() const {
  return {tank_.pose(), tank_.speed_mps(), tank_.yaw_rate_radps(), tank_.motor_current_a()};
}

void World::step() {
  tank_.step(static_cast<double>(tick_ns_) / kNsPerS);
  ++ticks_;
  history_[ticks_ & history_mask_] = current_state();
  double cos_heading, sin_heading;
  tank_.heading_trig(cos_heading, sin_heading);
  if (obstacles_.clearance_lower_bound_m(tank_.pose(), cos_heading, sin_heading, tank_.footprint()) >
      min_clearance_m_) {
    clearance_known_ = false;  // neither a new minimum nor a contact
    return;
  }
  clearance_m_ = obstacles_.clearance_m(tank_.pose(), cos_heading, sin_heading, tank_.footprint());
  clearance_known_ = true;
  min_clearance_m_ = std::min(min_clearance_m_, clearance_m_);
  if (clearance_m_ <= 0.0 && !first_collision_ns_) first_collision_ns_ = time_ns();
}

double World::exact_clearance_m() const {
  double cos_heading, sin_heading;
  tank_.heading_trig(cos_heading, sin_heading);
  return obstacles_.clearance_m(tank_.pose(), cos_heading, sin_heading, tank_.footprint());
}

void World::outside_history(int64_t t_ns, int64_t oldest_ns, int64_t now_ns) {
  throw std::out_of_range("world: state asked for t = " + std::to_string(t_ns) + " ns, outside the history " +
                          std::to_string(oldest_ns) + ".." + std::to_string(now_ns) + " ns");
}

}  // namespace ugv::hostsim::world
