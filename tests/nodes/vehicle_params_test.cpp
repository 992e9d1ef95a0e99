// The one list of the master's vehicle parameters: every entry is a field of
// its own, reads back what was set, and refuses what its field cannot hold.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "nodes/master/vehicle_params.hpp"

namespace master = ugv::nodes::master;

namespace {

// A value inside parameter i's range that no default has.
double marker(size_t i) {
  const master::VehicleParamInfo& p = master::kVehicleParams[i];
  if (p.kind == master::VehicleParamKind::Whole) return std::floor(p.lo + 0.5 * (p.hi - p.lo)) + 1.0;
  return p.lo + (p.hi - p.lo) * (0.3 + 0.01 * static_cast<double>(i));
}

}  // namespace

TEST(VehicleParams, NamesAreUniqueAndGroupsContiguous) {
  std::set<std::string> names;
  std::set<std::string> groups_done;
  std::string group;
  for (const master::VehicleParamInfo& p : master::kVehicleParams) {
    EXPECT_TRUE(names.insert(std::string(p.group) + "/" + p.key).second) << p.group << "/" << p.key;
    if (group != p.group) {
      EXPECT_TRUE(groups_done.insert(p.group).second) << p.group << " is split in the list";
      group = p.group;
    }
    EXPECT_LT(p.lo, p.hi) << p.key;
  }
  EXPECT_EQ(names.size(), master::kVehicleParamCount);
}

TEST(VehicleParams, EachParameterIsAFieldOfItsOwn) {
  for (size_t i = 0; i < master::kVehicleParamCount; ++i) {
    master::Config c;
    const master::VehicleValues before = master::vehicle_values(c);
    const double v = marker(i);
    ASSERT_TRUE(master::kVehicleParams[i].contains(v)) << master::kVehicleParams[i].key;
    ASSERT_NE(before[i], v) << master::kVehicleParams[i].key;
    ASSERT_TRUE(master::set_vehicle_param(c, i, v)) << master::kVehicleParams[i].key;
    const master::VehicleValues after = master::vehicle_values(c);
    for (size_t j = 0; j < master::kVehicleParamCount; ++j) {
      EXPECT_EQ(after[j], j == i ? v : before[j])
          << "setting " << master::kVehicleParams[i].group << "/" << master::kVehicleParams[i].key << " moved "
          << master::kVehicleParams[j].group << "/" << master::kVehicleParams[j].key;
    }
  }
}

TEST(VehicleParams, ApplyAndReadBackTheWholeList) {
  master::VehicleValues v{};
  for (size_t i = 0; i < master::kVehicleParamCount; ++i) v[i] = marker(i);
  master::Config c;
  ASSERT_TRUE(master::apply_vehicle(c, v));
  EXPECT_EQ(master::vehicle_values(c), v);
  EXPECT_EQ(c.mapper.vehicle_half_width_m,
            v[static_cast<size_t>(master::VehicleParam::mapper_vehicle_radius_m)]);
  EXPECT_EQ(c.follower.max_side_switches,
            v[static_cast<size_t>(master::VehicleParam::follower_max_side_switches)]);
}

TEST(VehicleParams, RefusesAPlaceBeyondTheListAndWholeValuesBeyondTheirField) {
  master::Config c;
  EXPECT_FALSE(master::set_vehicle_param(c, master::kVehicleParamCount, 1.0));
  EXPECT_EQ(master::vehicle_param(c, master::kVehicleParamCount), 0.0);
  const size_t switches = static_cast<size_t>(master::VehicleParam::follower_max_side_switches);
  const uint8_t kept = c.follower.max_side_switches;
  for (double bad : {256.0, -1.0, std::nan("")}) {
    EXPECT_FALSE(master::set_vehicle_param(c, switches, bad)) << bad;
    EXPECT_EQ(c.follower.max_side_switches, kept);
  }
  // The reader refuses 4.5 in a file; what reaches the field is truncated.
  EXPECT_TRUE(master::set_vehicle_param(c, switches, 4.5));
  EXPECT_EQ(c.follower.max_side_switches, 4);
  master::VehicleValues v = master::vehicle_values(c);
  v[switches] = 300.0;
  EXPECT_FALSE(master::apply_vehicle(c, v));
}
