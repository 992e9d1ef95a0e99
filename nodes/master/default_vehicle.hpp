#pragma once
// The vehicle built into the Cortex-M3 images: the master parameters of the
// vehicle file named by the CMake cache variable UGV_VEHICLE (default
// thesis-tank, vehicles/), from a header cmake/vehicle_header.cmake generates
// out of that file at build time. Ordered by the one list
// (nodes/master/vehicle_params.hpp): a parameter the file lacks is a compile
// error naming it, and so is a value out of its range. (The host's programs
// read the file itself.)
#include "nodes/master/default_vehicle_file.hpp"  // generated
#include "nodes/master/vehicle_params.hpp"

namespace ugv::nodes::master {

static_assert(default_vehicle_file::kParameterCount == kVehicleParamCount,
              "the vehicle file's master section does not hold the keys nodes/master/vehicle_params.hpp lists "
              "(one missing is named in an error here; the host's reader names one unknown: "
              "ugv sim --vehicle FILE)");

#define UGV_DEFAULT_VEHICLE_RANGE(group, key, unit, kind, bounds, lo, hi, field)                                  \
  static_assert(kVehicleParams[static_cast<size_t>(VehicleParam::group##_##key)].contains(                        \
                    default_vehicle_file::group::key) &&                                                           \
                    (VehicleParamKind::kind != VehicleParamKind::Whole ||                                          \
                     default_vehicle_file::group::key == static_cast<double>(static_cast<int64_t>(                 \
                                                             default_vehicle_file::group::key))),                  \
                "the built-in vehicle's master/" #group "/" #key " is out of its range (vehicles/SCHEMA.md)");
UGV_MASTER_VEHICLE_PARAMS(UGV_DEFAULT_VEHICLE_RANGE)
#undef UGV_DEFAULT_VEHICLE_RANGE

#define UGV_DEFAULT_VEHICLE_VALUE(group, key, unit, kind, bounds, lo, hi, field) default_vehicle_file::group::key,
inline constexpr VehicleValues kDefaultVehicle = {UGV_MASTER_VEHICLE_PARAMS(UGV_DEFAULT_VEHICLE_VALUE)};
#undef UGV_DEFAULT_VEHICLE_VALUE

inline constexpr const char* kDefaultVehicleName = default_vehicle_file::kName;

// The built-in vehicle's master on Config's default mission: plain stores of
// the constants (checked above), which the compiler merges with Config's own.
inline void apply_default_vehicle(Config& c) {
#define UGV_DEFAULT_VEHICLE_STORE(group, key, unit, kind, bounds, lo, hi, field) \
  c.field = static_cast<decltype(std::declval<Config&>().field)>(default_vehicle_file::group::key);
  UGV_MASTER_VEHICLE_PARAMS(UGV_DEFAULT_VEHICLE_STORE)
#undef UGV_DEFAULT_VEHICLE_STORE
}

}  // namespace ugv::nodes::master
