#pragma once
// Configuration the host gives a node over the PIL link before Start (Param
// messages: u8 id, u8 index, f64 value): what the scenario sets in the nodes'
// Config structures in `ugv sim`, field by field, so that a struct's layout on
// the host and on the target need not agree. The master's vehicle parameters
// travel by their place in the one list (nodes/master/vehicle_params.hpp), the
// mission by the ids below.
#include <cstdint>

namespace ugv::boards::pil {

enum class CompassParam : uint8_t { VariationDeg = 1 };

enum class MasterParam : uint8_t {
  Vehicle = 1,     // index: the parameter's place in nodes/master/vehicle_params.hpp's list
  OriginGiven,
  OriginLatDeg,
  OriginLonDeg,
  MissionCount,
  MissionXM,       // index: waypoint
  MissionYM,       // index: waypoint
  ProximityM,
  VtProximityM,
  StartXM,
  StartYM,
  StartHeadingRad,
  UsePrefed,
  PrefedCount,
  PrefedXM,        // index: obstacle
  PrefedYM,
  PrefedRadiusM,
  End
};

}  // namespace ugv::boards::pil
