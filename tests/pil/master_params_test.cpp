// The master's configuration over the PIL link: what the host reads out of a
// Config field by field, set into a fresh one on the target, gives the same
// vehicle and mission.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "boards/pil/master_params.hpp"

namespace pil = ugv::boards::pil;
namespace master = ugv::nodes::master;

namespace {

// Every parameter of `from`, as qemu_node_set.cpp sends them, set into a Config{}.
master::Config transferred(master::Config from) {
  master::Config to{};
  for (uint8_t id = 1; id < static_cast<uint8_t>(pil::MasterParam::End); ++id) {
    const auto p = static_cast<pil::MasterParam>(id);
    for (uint8_t i = 0; i < pil::master_param_indices(from, p); ++i) {
      EXPECT_TRUE(pil::set_master_param(to, p, i, pil::get_master_param(from, p, i))) << int(id) << "/" << int(i);
    }
  }
  return to;
}

}  // namespace

TEST(PilMasterParams, AVehicleAndAMissionCrossFieldByField) {
  master::Config c;
  for (size_t i = 0; i < master::kVehicleParamCount; ++i) {
    const master::VehicleParamInfo& p = master::kVehicleParams[i];
    const double v = p.kind == master::VehicleParamKind::Whole ? 7.0 : p.lo + (p.hi - p.lo) * (0.37 + 0.01 * i);
    ASSERT_TRUE(master::set_vehicle_param(c, i, v)) << p.key;
  }
  c.gps.origin_given = true;
  c.gps.origin_lat_deg = 32.7299;
  c.gps.origin_lon_deg = -97.1139;
  c.mission_count = 3;
  c.mission[2] = Eigen::Vector2d(-1.25, 7.5);
  c.waypoints.proximity_m = 0.55;
  c.follower.vt_proximity_m = 0.35;
  c.start_heading_rad = 0.785;
  c.use_prefed = true;
  c.prefed_count = 2;
  c.prefed[1] = master::PrefedObstacle{2.74, 5.94, 0.127};

  const master::Config t = transferred(c);
  const master::VehicleValues a = master::vehicle_values(c), b = master::vehicle_values(t);
  for (size_t i = 0; i < master::kVehicleParamCount; ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(a[i]), std::bit_cast<uint64_t>(b[i])) << master::kVehicleParams[i].key;
  }
  EXPECT_TRUE(t.gps.origin_given);
  EXPECT_EQ(t.gps.origin_lon_deg, -97.1139);
  EXPECT_EQ(t.mission_count, 3);
  EXPECT_EQ(t.mission[2], Eigen::Vector2d(-1.25, 7.5));
  EXPECT_EQ(t.waypoints.proximity_m, 0.55);
  EXPECT_EQ(t.follower.vt_proximity_m, 0.35);
  EXPECT_EQ(t.start_heading_rad, 0.785);
  EXPECT_TRUE(t.use_prefed);
  EXPECT_EQ(t.prefed_count, 2);
  EXPECT_EQ(t.prefed[1].radius_m, 0.127);
}

TEST(PilMasterParams, TheTargetRefusesWhatItCannotHold) {
  master::Config c;
  EXPECT_FALSE(pil::set_master_param(c, pil::MasterParam::Vehicle, master::kVehicleParamCount, 1.0));
  const auto switches = static_cast<uint8_t>(master::VehicleParam::follower_max_side_switches);
  EXPECT_FALSE(pil::set_master_param(c, pil::MasterParam::Vehicle, switches, 256.0));
  EXPECT_TRUE(pil::set_master_param(c, pil::MasterParam::Vehicle, switches, 6.0));
  EXPECT_EQ(c.follower.max_side_switches, 6);
  EXPECT_FALSE(pil::set_master_param(c, pil::MasterParam::MissionCount, 0, ugv::guidance::Waypoints::kCapacity + 1));
  EXPECT_FALSE(pil::set_master_param(c, pil::MasterParam::PrefedXM, master::kMaxPrefed, 1.0));
  EXPECT_FALSE(pil::set_master_param(c, pil::MasterParam::End, 0, 1.0));
}
