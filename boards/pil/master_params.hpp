#pragma once
// MasterParam ↔ master::Config, shared by the master's PIL image (which sets)
// and the host (which reads the scenario's Config).
#include "boards/pil/pil_params.hpp"
#include "nodes/master/master_config.hpp"
#include "nodes/master/vehicle_params.hpp"

namespace ugv::boards::pil {

static_assert(nodes::master::kVehicleParamCount <= 255, "a vehicle parameter's place travels as the u8 index");

// The double field of mission parameter `id` (at `index` for the per-waypoint
// and per-obstacle ones), or null for an integer field, a vehicle parameter,
// an unknown id or an index out of range.
inline double* master_double(nodes::master::Config& c, MasterParam id, uint8_t index) {
  const bool wp = index < guidance::Waypoints::kCapacity;
  const bool ob = index < nodes::master::kMaxPrefed;
  switch (id) {
    case MasterParam::OriginLatDeg: return &c.gps.origin_lat_deg;
    case MasterParam::OriginLonDeg: return &c.gps.origin_lon_deg;
    case MasterParam::MissionXM: return wp ? &c.mission[index].x() : nullptr;
    case MasterParam::MissionYM: return wp ? &c.mission[index].y() : nullptr;
    case MasterParam::ProximityM: return &c.waypoints.proximity_m;
    case MasterParam::VtProximityM: return &c.follower.vt_proximity_m;
    case MasterParam::StartXM: return &c.start_x_m;
    case MasterParam::StartYM: return &c.start_y_m;
    case MasterParam::StartHeadingRad: return &c.start_heading_rad;
    case MasterParam::PrefedXM: return ob ? &c.prefed[index].x_m : nullptr;
    case MasterParam::PrefedYM: return ob ? &c.prefed[index].y_m : nullptr;
    case MasterParam::PrefedRadiusM: return ob ? &c.prefed[index].radius_m : nullptr;
    default: return nullptr;
  }
}

// False for an unknown id, an index out of range, a count too large or a whole
// vehicle parameter its field cannot hold.
inline bool set_master_param(nodes::master::Config& c, MasterParam id, uint8_t index, double value) {
  if (id == MasterParam::Vehicle) return nodes::master::set_vehicle_param(c, index, value);
  if (double* f = master_double(c, id, index)) {
    *f = value;
    return true;
  }
  const bool flag = value != 0.0;  // one soft-float compare for both flags
  switch (id) {
    case MasterParam::OriginGiven: c.gps.origin_given = flag; return true;
    case MasterParam::UsePrefed: c.use_prefed = flag; return true;
    case MasterParam::MissionCount:
      return nodes::master::vehicle_detail::put_whole(c.mission_count, value, guidance::Waypoints::kCapacity);
    case MasterParam::PrefedCount:
      return nodes::master::vehicle_detail::put_whole(c.prefed_count, value, nodes::master::kMaxPrefed);
    default: return false;
  }
}

inline double get_master_param(nodes::master::Config& c, MasterParam id, uint8_t index) {
  if (double* f = master_double(c, id, index)) return *f;
  switch (id) {
    case MasterParam::Vehicle: return nodes::master::vehicle_param(c, index);
    case MasterParam::OriginGiven: return c.gps.origin_given ? 1.0 : 0.0;
    case MasterParam::UsePrefed: return c.use_prefed ? 1.0 : 0.0;
    case MasterParam::MissionCount: return c.mission_count;
    case MasterParam::PrefedCount: return c.prefed_count;
    default: return 0.0;
  }
}

// How many indices `id` has in `c` (1 for a scalar).
inline uint8_t master_param_indices(const nodes::master::Config& c, MasterParam id) {
  switch (id) {
    case MasterParam::Vehicle: return static_cast<uint8_t>(nodes::master::kVehicleParamCount);
    case MasterParam::MissionXM:
    case MasterParam::MissionYM: return c.mission_count;
    case MasterParam::PrefedXM:
    case MasterParam::PrefedYM:
    case MasterParam::PrefedRadiusM: return c.prefed_count;
    default: return 1;
  }
}

}  // namespace ugv::boards::pil
