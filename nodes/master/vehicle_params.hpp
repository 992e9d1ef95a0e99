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
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>

#include "msg/units.hpp"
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
#define UGV_MASTER_VEHICLE_PARAMS(X)                                                                                 \
  X(dead_reckoning, left_counts_per_m,   "1/m",   Real,  NonzeroClosed, -1e7, 1e7, dead_reckoning.left_counts_per_m) \
  X(dead_reckoning, right_counts_per_m,  "1/m",   Real,  NonzeroClosed, -1e7, 1e7,                                   \
    dead_reckoning.right_counts_per_m)                                                                               \
  X(dead_reckoning, track_width_m,       "m",     Real,  OpenClosed,    0.0, 10.0, dead_reckoning.track_width_m)     \
  X(dead_reckoning, compass_offset_rad,  "rad",   Real,  Closed,        -::ugv::msg::kPi, ::ugv::msg::kPi,           \
    dead_reckoning.compass_offset_rad)                                                                               \
  X(dead_reckoning, max_track_speed_mps, "m/s",   Real,  OpenClosed,    0.0, 100.0,                                  \
    dead_reckoning.max_track_speed_mps)                                                                              \
  X(gps_aiding,     gain_rtk_fixed,      "",      Real,  Closed,        0.0, 1.0, gps_aiding.gain_rtk_fixed)         \
  X(gps_aiding,     gain_rtk_float,      "",      Real,  Closed,        0.0, 1.0, gps_aiding.gain_rtk_float)         \
  X(gps_aiding,     gain_dgps,           "",      Real,  Closed,        0.0, 1.0, gps_aiding.gain_dgps)              \
  X(gps_aiding,     gain_single,         "",      Real,  Closed,        0.0, 1.0, gps_aiding.gain_single)            \
  X(gps_aiding,     max_speed_mps,       "m/s",   Real,  OpenClosed,    0.0, 100.0, gps_aiding.max_speed_mps)        \
  X(mapper,         lrf_mount_forward_m, "m",     Real,  Closed,        -5.0, 5.0, mapper.transform.mount_x_fwd_m)   \
  X(mapper,         lrf_mount_right_m,   "m",     Real,  Closed,        -5.0, 5.0, mapper.transform.mount_y_right_m) \
  X(mapper,         restricted_level,    "1/m^2", Real,  OpenClosed,    0.0, 100.0, mapper.restricted_level)         \
  X(mapper,         vehicle_radius_m,    "m",     Real,  Closed,        0.0, 5.0, mapper.vehicle_half_width_m)       \
  X(mapper,         margin_m,            "m",     Real,  Closed,        0.0, 5.0, mapper.margin_m)                   \
  X(controller,     wheel_radius_m,      "m",     Real,  OpenClosed,    0.0, 1.0, controller.wheel_radius_m)         \
  X(controller,     track_width_m,       "m",     Real,  OpenClosed,    0.0, 10.0, controller.track_width_m)         \
  X(controller,     omega_max_radps,     "rad/s", Real,  OpenClosed,    0.0, 1000.0, controller.omega_max_radps)     \
  X(controller,     max_speed_mps,       "m/s",   Real,  OpenClosed,    0.0, 10.0, controller.max_speed_mps)         \
  X(controller,     heading_gain_per_s,  "1/s",   Real,  OpenClosed,    0.0, 100.0, controller.heading_gain_per_s)   \
  X(controller,     max_turn_rate_radps, "rad/s", Real,  OpenClosed,    0.0, 100.0, controller.max_turn_rate_radps)  \
  X(controller,     speed_gain,          "",      Real,  OpenClosed,    0.0, 1.0, controller.speed_gain)             \
  X(pwm,            omega_max_radps,     "rad/s", Real,  OpenClosed,    0.0, 1000.0, pwm.omega_max_radps)            \
  X(follower,       cruise_speed_mps,    "m/s",   Real,  OpenClosed,    0.0, 10.0, follower.cruise_speed_mps)        \
  X(follower,       escape_speed_mps,    "m/s",   Real,  OpenClosed,    0.0, 10.0, follower.escape_speed_mps)        \
  X(follower,       stall_time_s,        "s",     Real,  OpenClosed,    0.0, 3600.0, follower.stall_time_s)          \
  X(follower,       max_side_switches,   "",      Whole, Closed,        0.0, 255.0, follower.max_side_switches)      \
  X(waypoints,      arrival_margin_m,    "m",     Real,  Closed,        0.0, 5.0, waypoints.arrival_margin_m)        \
  X(virtual_target, speed_mps,           "m/s",   Real,  OpenClosed,    0.0, 10.0, virtual_target.speed_mps)         \
  X(virtual_target, leash_m,             "m",     Real,  OpenClosed,    0.0, 100.0, virtual_target.leash_m)
// clang-format on

#define UGV_VEHICLE_PARAM_INFO(group, key, unit, kind, bounds, lo, hi, field) \
  VehicleParamInfo{#group, #key, unit, VehicleParamKind::kind, VehicleParamBounds::bounds, lo, hi},
inline constexpr VehicleParamInfo kVehicleParams[] = {UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_INFO)};
#undef UGV_VEHICLE_PARAM_INFO

inline constexpr size_t kVehicleParamCount = sizeof kVehicleParams / sizeof kVehicleParams[0];

// A whole parameter is a uint8_t field (one conversion to check on the
// target), a real one a double.
#define UGV_VEHICLE_PARAM_KIND(group, key, unit, kind, bounds, lo, hi, field)                            \
  static_assert(std::is_same_v<decltype(std::declval<Config&>().field),                                  \
                               std::conditional_t<VehicleParamKind::kind == VehicleParamKind::Whole,     \
                                                  uint8_t, double>>,                                     \
                "vehicle parameter " #group "/" #key ": a whole one is a uint8_t field, a real one a double");
UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_KIND)
#undef UGV_VEHICLE_PARAM_KIND

// A vehicle's master parameters, in the list's order.
using VehicleValues = std::array<double, kVehicleParamCount>;

namespace vehicle_detail {
// A double into a uint8_t field: refused outside 0 … max (also the PIL
// transfer's counts), truncated within. Out of line: one copy of its
// soft-float compares in the PIL image, however many fields call it.
[[gnu::noinline]] inline bool put_whole(uint8_t& field, double v, uint8_t max = UINT8_MAX) {
  if (!(v >= 0.0 && v <= static_cast<double>(max))) return false;
  field = static_cast<uint8_t>(v);
  return true;
}

// v into a field of the list.
template <typename T>
bool put(T& field, double v) {
  if constexpr (std::is_same_v<T, uint8_t>) {
    return put_whole(field, v);
  } else {
    field = v;
    return true;
  }
}

}  // namespace vehicle_detail

// The list's places by name: VehicleParam::controller_track_width_m, ...
#define UGV_VEHICLE_PARAM_ENUM(group, key, unit, kind, bounds, lo, hi, field) group##_##key,
enum class VehicleParam : uint8_t { UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_ENUM) };
#undef UGV_VEHICLE_PARAM_ENUM

// Where each double parameter lives in Config, in doubles from its start (a
// double is 8-aligned): one byte per parameter. A parameter is set by its place
// through this table rather than a switch of a case per field, which keeps
// the PIL image's parameter transfer small; the few whole ones have a case each.
static_assert(std::is_standard_layout_v<Config>, "the fields are found by offsetof");
#define UGV_VEHICLE_PARAM_OFFSET(group, key, unit, kind, bounds, lo, hi, field) \
  static_cast<uint8_t>(offsetof(Config, field) / sizeof(double)),
inline constexpr uint8_t kVehicleOffsets[] = {UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_OFFSET)};
#undef UGV_VEHICLE_PARAM_OFFSET
#define UGV_VEHICLE_PARAM_OFFSET_CHECK(group, key, unit, kind, bounds, lo, hi, field)                 \
  static_assert(VehicleParamKind::kind == VehicleParamKind::Whole ||                                 \
                    (offsetof(Config, field) % sizeof(double) == 0 &&                                \
                     offsetof(Config, field) / sizeof(double) <= UINT8_MAX),                         \
                "vehicle parameter " #group "/" #key ": kVehicleOffsets cannot hold its place");
UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_OFFSET_CHECK)
#undef UGV_VEHICLE_PARAM_OFFSET_CHECK

// X's arguments only for a whole parameter.
#define UGV_VEHICLE_IF_WHOLE_Whole(...) __VA_ARGS__
#define UGV_VEHICLE_IF_WHOLE_Real(...)

namespace vehicle_detail {
inline double* double_at(Config& c, size_t index) {
  return std::launder(reinterpret_cast<double*>(reinterpret_cast<unsigned char*>(&c) +
                                                kVehicleOffsets[index] * sizeof(double)));
}
inline const double* double_at(const Config& c, size_t index) {
  return std::launder(reinterpret_cast<const double*>(reinterpret_cast<const unsigned char*>(&c) +
                                                      kVehicleOffsets[index] * sizeof(double)));
}
}  // namespace vehicle_detail

// Parameter `index` of c; 0 for an index beyond the list.
inline double vehicle_param(const Config& c, size_t index) {
  if (index >= kVehicleParamCount) return 0.0;
  switch (static_cast<VehicleParam>(index)) {
#define UGV_VEHICLE_PARAM_GET(group, key, unit, kind, bounds, lo, hi, field) \
  UGV_VEHICLE_IF_WHOLE_##kind(case VehicleParam::group##_##key : return c.field;)
    UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_GET)
#undef UGV_VEHICLE_PARAM_GET
    default: return *vehicle_detail::double_at(c, index);
  }
}

// Sets parameter `index` of c. False for an index beyond the list, or a whole
// value beyond its field (the vehicle file's reader checks ranges and whole
// numbers; here a whole value is truncated).
inline bool set_vehicle_param(Config& c, size_t index, double value) {
  if (index >= kVehicleParamCount) return false;
  switch (static_cast<VehicleParam>(index)) {
#define UGV_VEHICLE_PARAM_SET(group, key, unit, kind, bounds, lo, hi, field) \
  UGV_VEHICLE_IF_WHOLE_##kind(case VehicleParam::group##_##key                \
                              : return vehicle_detail::put_whole(c.field, value);)
    UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_SET)
#undef UGV_VEHICLE_PARAM_SET
    default: *vehicle_detail::double_at(c, index) = value; return true;
  }
}

// Every parameter of c, in the list's order.
inline VehicleValues vehicle_values(const Config& c) {
  VehicleValues v{};
  for (size_t i = 0; i < kVehicleParamCount; ++i) v[i] = vehicle_param(c, i);
  return v;
}

// Sets every parameter of c from v, field by field. False if a whole value is
// beyond its field.
inline bool apply_vehicle(Config& c, const VehicleValues& v) {
  bool ok = true;
#define UGV_VEHICLE_PARAM_APPLY(group, key, unit, kind, bounds, lo, hi, field) \
  ok = vehicle_detail::put(c.field, v[static_cast<size_t>(VehicleParam::group##_##key)]) && ok;
  UGV_MASTER_VEHICLE_PARAMS(UGV_VEHICLE_PARAM_APPLY)
#undef UGV_VEHICLE_PARAM_APPLY
  return ok;
}

#undef UGV_VEHICLE_IF_WHOLE_Whole
#undef UGV_VEHICLE_IF_WHOLE_Real

}  // namespace ugv::nodes::master
