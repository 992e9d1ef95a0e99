#pragma once
// The master's vehicle parameters: the one list of what a vehicle file
// (vehicles/*.json, schema in vehicles/SCHEMA.md) sets in the master's Config —
// the tank's calibration (counts per metre, effective track, sprocket radius,
// top speed), the laser's mount, the PTEM's threshold and inflation, the
// controller's gains, the GPS aiding's gains, the follower's and the virtual
// target's speeds. Everything else in Config is the mission (the scenario's) or
// a machine's own default.
//
// From this list come the host's reader of vehicle files
// (hostsim/scenario/vehicle.cpp), the PIL parameter transfer
// (boards/pil/master_params.hpp: a parameter travels by its place in the list)
// and the Cortex-M3 images' built-in vehicle (nodes/master/default_vehicle.hpp,
// from a header generated out of the vehicle file at build time). A new
// parameter is one line here, one key in each vehicle file and one row in
// vehicles/SCHEMA.md.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <type_traits>
#include <utility>

#include "nodes/master/master_config.hpp"

namespace ugv::nodes::master {

// How the vehicle file writes the value.
enum class VehicleParamKind : uint8_t {
  Real,   // any number in the range
  Whole,  // a whole number in the range (the field is an integer)
};

// Which ends of [lo, hi] are allowed; NonzeroClosed: [lo, hi] without 0 (a
// counter's sign gives its direction, its size cannot be 0).
enum class VehicleParamBounds : uint8_t { Closed, OpenClosed, NonzeroClosed };

struct VehicleParamInfo {
  const char* group;  // the object under "master" in the vehicle file
  const char* key;    // the key in it
  const char* unit;
  VehicleParamKind kind;
  VehicleParamBounds bounds;
  double lo;
  double hi;

  constexpr bool contains(double v) const {
    const bool lo_ok = bounds == VehicleParamBounds::OpenClosed ? v > lo : v >= lo;
    return lo_ok && v <= hi && !(bounds == VehicleParamBounds::NonzeroClosed && v == 0.0);
  }
};

// X(group, key, unit, kind, bounds, lo, hi, field): `field` is the member of
// Config the value goes to. Grouped by `group`, in the vehicle file's order.
// clang-format off
#define UGV_MASTER_VEHICLE_PARAMS(X)                                                                            \
  X(dead_reckoning, left_counts_per_m,   "1/m",     Real,  NonzeroClosed, -1e7, 1e7,  dead_reckoning.left_counts_per_m)  \
  X(dead_reckoning, right_counts_per_m,  "1/m",     Real,  NonzeroClosed, -1e7, 1e7,  dead_reckoning.right_counts_per_m) \
  X(dead_reckoning, track_width_m,       "m",       Real,  OpenClosed,    0.0,  10.0, dead_reckoning.track_width_m)      \
  X(dead_reckoning, compass_offset_rad,  "rad",     Real,  Closed,        -std::numbers::pi, std::numbers::pi,          \
    dead_reckoning.compass_offset_rad)                                                                           \
  X(dead_reckoning, max_track_speed_mps, "m/s",     Real,  OpenClosed,    0.0,  100.0, dead_reckoning.max_track_speed_mps) \
  X(gps_aiding,     gain_rtk_fixed,      "",        Real,  Closed,        0.0,  1.0,  gps_aiding.gain_rtk_fixed)         \
  X(gps_aiding,     gain_rtk_float,      "",        Real,  Closed,        0.0,  1.0,  gps_aiding.gain_rtk_float)         \
  X(gps_aiding,     gain_dgps,           "",        Real,  Closed,        0.0,  1.0,  gps_aiding.gain_dgps)              \
  X(gps_aiding,     gain_single,         "",        Real,  Closed,        0.0,  1.0,  gps_aiding.gain_single)            \
  X(gps_aiding,     max_speed_mps,       "m/s",     Real,  OpenClosed,    0.0,  100.0, gps_aiding.max_speed_mps)         \
  X(mapper,         lrf_mount_forward_m, "m",       Real,  Closed,        -5.0, 5.0,  mapper.transform.mount_x_fwd_m)    \
  X(mapper,         lrf_mount_right_m,   "m",       Real,  Closed,        -5.0, 5.0,  mapper.transform.mount_y_right_m)  \
  X(mapper,         restricted_level,    "1/m^2",   Real,  OpenClosed,    0.0,  100.0, mapper.restricted_level)          \
  X(mapper,         vehicle_radius_m,    "m",       Real,  Closed,        0.0,  5.0,  mapper.vehicle_half_width_m)       \
  X(mapper,         margin_m,            "m",       Real,  Closed,        0.0,  5.0,  mapper.margin_m)                   \
  X(controller,     wheel_radius_m,      "m",       Real,  OpenClosed,    0.0,  1.0,  controller.wheel_radius_m)         \
  X(controller,     track_width_m,       "m",       Real,  OpenClosed,    0.0,  10.0, controller.track_width_m)          \
  X(controller,     omega_max_radps,     "rad/s",   Real,  OpenClosed,    0.0,  1000.0, controller.omega_max_radps)      \
  X(controller,     max_speed_mps,       "m/s",     Real,  OpenClosed,    0.0,  10.0, controller.max_speed_mps)          \
  X(controller,     heading_gain_per_s,  "1/s",     Real,  OpenClosed,    0.0,  100.0, controller.heading_gain_per_s)    \
  X(controller,     max_turn_rate_radps, "rad/s",   Real,  OpenClosed,    0.0,  100.0, controller.max_turn_rate_radps)   \
  X(controller,     speed_gain,          "",        Real,  OpenClosed,    0.0,  1.0,  controller.speed_gain)             \
  X(pwm,            omega_max_radps,     "rad/s",   Real,  OpenClosed,    0.0,  1000.0, pwm.omega_max_radps)             \
  X(follower,       cruise_speed_mps,    "m/s",     Real,  OpenClosed,    0.0,  10.0, follower.cruise_speed_mps)         \
  X(follower,       escape_speed_mps,    "m/s",     Real,  OpenClosed,    0.0,  10.0, follower.escape_speed_mps)         \
  X(follower,       stall_time_s,        "s",       Real,  OpenClosed,    0.0,  3600.0, follower.stall_time_s)           \
  X(follower,       max_side_switches,   "",        Whole, Closed,        0.0,  255.0, follower.max_side_switches)       \
  X(virtual_target, speed_mps,           "m/s",     Real,  OpenClosed,    0.0,  10.0, virtual_target.speed_mps)          \
  X(virtual_target, leash_m,             "m",       Real,  OpenClosed,    0.0,  100.0, virtual_target.leash_m)
// clang-format on

#define UGV_VEHICLE_PARAM_INFO(group, key, unit, kind, bounds, lo, hi, field) \
  VehicleParamInfo{#group, #key, unit, VehicleParamKind::kind, VehicleParamBounds::bounds, lo, hi},
inline constexpr VehicleParamInfo kVehicleParams[] = {UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_INFO)};
#undef UGV_VEHICLE_PARAM_INFO

inline constexpr size_t kVehicleParamCount = sizeof kVehicleParams / sizeof kVehicleParams[0];

// A whole parameter is an integer field, a real one a double.
#define UGV_VEHICLE_PARAM_KIND(group, key, unit, kind, bounds, lo, hi, field)                                  \
  static_assert((VehicleParamKind::kind == VehicleParamKind::Whole)                                            \
                    ? std::numeric_limits<decltype(std::declval<Config&>().field)>::is_integer                                 \
                    : std::is_same_v<decltype(std::declval<Config&>().field), double>,                                         \
                "vehicle parameter " #group "/" #key ": its kind does not match its field's type");
UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_KIND)
#undef UGV_VEHICLE_PARAM_KIND

// A vehicle's master parameters, in the list's order.
using VehicleValues = std::array<double, kVehicleParamCount>;

namespace vehicle_detail {
// The field's value as a double, and a double into the field (whole fields are
// integers: a value the field cannot hold is refused).
template <typename T>
constexpr double get(const T& field) {
  return static_cast<double>(field);
}
template <typename T>
constexpr bool put(T& field, double v) {
  if constexpr (std::numeric_limits<T>::is_integer) {
    if (!(v >= static_cast<double>(std::numeric_limits<T>::min()) &&
          v <= static_cast<double>(std::numeric_limits<T>::max()) && static_cast<double>(static_cast<T>(v)) == v)) {
      return false;
    }
  }
  field = static_cast<T>(v);
  return true;
}
}  // namespace vehicle_detail

// The list's places by name: VehicleParam::controller_track_width_m, ...
#define UGV_VEHICLE_PARAM_ENUM(group, key, unit, kind, bounds, lo, hi, field) group##_##key,
enum class VehicleParam : uint8_t { UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_ENUM) };
#undef UGV_VEHICLE_PARAM_ENUM

// Parameter `index` of c; 0 for an index beyond the list.
inline double vehicle_param(const Config& c, size_t index) {
  if (index >= kVehicleParamCount) return 0.0;
  switch (static_cast<VehicleParam>(index)) {
#define UGV_VEHICLE_PARAM_GET(group, key, unit, kind, bounds, lo, hi, field) \
  case VehicleParam::group##_##key:                                          \
    return vehicle_detail::get(c.field);
    UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_GET)
#undef UGV_VEHICLE_PARAM_GET
  }
  return 0.0;
}

// Sets parameter `index` of c. False for an index beyond the list, or a value
// a whole field cannot hold (ranges are the reader's to check).
inline bool set_vehicle_param(Config& c, size_t index, double value) {
  if (index >= kVehicleParamCount) return false;
  switch (static_cast<VehicleParam>(index)) {
#define UGV_VEHICLE_PARAM_SET(group, key, unit, kind, bounds, lo, hi, field) \
  case VehicleParam::group##_##key:                                          \
    return vehicle_detail::put(c.field, value);
    UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_SET)
#undef UGV_VEHICLE_PARAM_SET
  }
  return false;
}

// Every parameter of c, in the list's order.
inline VehicleValues vehicle_values(const Config& c) {
  VehicleValues v{};
  for (size_t i = 0; i < kVehicleParamCount; ++i) v[i] = vehicle_param(c, i);
  return v;
}

// Sets every parameter of c from v, field by field (so that, with v known at
// compile time, it folds into the stores of the constants). False if a whole
// field cannot hold its value.
inline bool apply_vehicle(Config& c, const VehicleValues& v) {
  bool ok = true;
#define UGV_VEHICLE_PARAM_APPLY(group, key, unit, kind, bounds, lo, hi, field) \
  ok = vehicle_detail::put(c.field, v[static_cast<size_t>(VehicleParam::group##_##key)]) && ok;
  UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_APPLY)
#undef UGV_VEHICLE_PARAM_APPLY
  return ok;
}

}  // namespace ugv::nodes::master
