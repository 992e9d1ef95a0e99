#pragma once
// Configuration the host gives a node over the PIL link before Start (Param
// messages: u8 id, u8 index, f64 value): what the scenario sets in the nodes'
// Config structures in `ugv sim`, field by field, so that a struct's layout on
// the host and on the target need not agree.
#include <cstdint>

namespace ugv::boards::pil {

enum class CompassParam : uint8_t { VariationDeg = 1 };

enum class MasterParam : uint8_t {
  LeftCountsPerM = 1,
  RightCountsPerM,
  DeadReckoningTrackWidthM,
  WheelRadiusM,
  ControllerTrackWidthM,
  OmegaMaxRadps,
  MaxSpeedMps,
  PwmOmegaMaxRadps,
  LrfMountForwardM,
  VehicleHalfWidthM,
  RestrictedLevel,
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
