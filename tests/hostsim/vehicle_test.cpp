// Vehicle files: the default vehicle is the one the thesis scenarios
// validated, the images' built-in vehicle equals its file, `ugv node master`
// without arguments runs it, and a bad file says what is wrong where.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>

#include "hostsim/scenario/scenario.hpp"
#include "hostsim/scenario/vehicle.hpp"
#include "hostsim/sim/master_config.hpp"
#include "machines/ptem/ptem.hpp"
#include "nodes/master/default_vehicle.hpp"

namespace sc = ugv::hostsim::scenario;
namespace sim = ugv::hostsim::sim;
namespace master = ugv::nodes::master;

namespace {

const std::filesystem::path kSource(UGV_SOURCE_DIR);

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t at(master::VehicleParam p) { return static_cast<size_t>(p); }

// What the master of the thesis scenarios ran with when hostsim computed it
// from the scenario's tank (hostsim/sim/master_config.cpp before vehicle
// files): the calibrated counts per metre of ground (encoder 8000 per metre of
// sprocket, 2 % slip), b_eff, sprocket radius and top speed of the scenario's
// default tank, the laser at the centre, the hull's circumradius, f_r 0.01,
// and the rest as Config's defaults. Kept here as the record of what
// `ugv sim` validated.
master::Config validated_master() {
  const double ticks_per_m = 8000.0, slip = 0.02, b_eff = 0.55, sprocket = 0.04, top_speed = 0.5;
  const double length = 0.60, width = 0.50, lrf_mount = 0.0, threshold = 0.01;
  master::Config c;
  c.dead_reckoning.left_counts_per_m = ticks_per_m / (1.0 - slip);
  c.dead_reckoning.right_counts_per_m = ticks_per_m / (1.0 - slip);
  c.dead_reckoning.track_width_m = b_eff;
  c.controller.wheel_radius_m = sprocket;
  c.controller.track_width_m = b_eff;
  c.controller.omega_max_radps = top_speed / sprocket;
  c.controller.max_speed_mps = top_speed;
  c.pwm.omega_max_radps = c.controller.omega_max_radps;
  c.mapper.transform.mount_x_fwd_m = lrf_mount;
  c.mapper.vehicle_half_width_m = std::hypot(0.5 * length, 0.5 * width);
  c.mapper.restricted_level = threshold;
  // The estimate must be inside the circle by the navigation error (5–15 cm)
  // for the true vehicle to be inside it.
  c.waypoints.arrival_margin_m = 0.15;
  return c;
}

void expect_same_vehicle(const master::VehicleValues& got, const master::VehicleValues& want, const std::string& what) {
  for (size_t i = 0; i < master::kVehicleParamCount; ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(got[i]), std::bit_cast<uint64_t>(want[i]))
        << what << ": master/" << master::kVehicleParams[i].group << "/" << master::kVehicleParams[i].key << " is "
        << got[i] << ", validated " << want[i];
  }
}

// Config field for field: the vehicle's list, then the mission.
void expect_same_config(const master::Config& got, const master::Config& want, const std::string& what) {
  expect_same_vehicle(master::vehicle_values(got), master::vehicle_values(want), what);
  EXPECT_EQ(got.gps.origin_given, want.gps.origin_given) << what;
  EXPECT_EQ(got.gps.origin_lat_deg, want.gps.origin_lat_deg) << what;
  EXPECT_EQ(got.gps.origin_lon_deg, want.gps.origin_lon_deg) << what;
  EXPECT_EQ(got.gps.origin_qualities, want.gps.origin_qualities) << what;
  EXPECT_EQ(got.mission_count, want.mission_count) << what;
  // Beyond the count the waypoints are not set (Eigen leaves them as they were).
  for (size_t i = 0; i < got.mission_count && i < want.mission_count; ++i) {
    EXPECT_EQ(got.mission[i], want.mission[i]) << what;
  }
  EXPECT_EQ(got.waypoints.proximity_m, want.waypoints.proximity_m) << what;
  EXPECT_EQ(got.follower.vt_proximity_m, want.follower.vt_proximity_m) << what;
  EXPECT_EQ(got.start_x_m, want.start_x_m) << what;
  EXPECT_EQ(got.start_y_m, want.start_y_m) << what;
  EXPECT_EQ(got.start_heading_rad, want.start_heading_rad) << what;
  EXPECT_EQ(got.use_prefed, want.use_prefed) << what;
  EXPECT_EQ(got.prefed_count, want.prefed_count) << what;
  for (size_t i = 0; i < master::kMaxPrefed; ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(got.prefed[i].x_m), std::bit_cast<uint64_t>(want.prefed[i].x_m)) << what;
    EXPECT_EQ(std::bit_cast<uint64_t>(got.prefed[i].y_m), std::bit_cast<uint64_t>(want.prefed[i].y_m)) << what;
    EXPECT_EQ(std::bit_cast<uint64_t>(got.prefed[i].radius_m), std::bit_cast<uint64_t>(want.prefed[i].radius_m))
        << what;
  }
}

nlohmann::json thesis_tank_json() { return nlohmann::json::parse(read_text(kSource / "vehicles/thesis-tank.json")); }

// The error parse_vehicle gives for the text, or "" if it loads.
std::string error_of(const nlohmann::json& j) {
  try {
    (void)sc::parse_vehicle(j.dump(), "t.json");
  } catch (const sc::ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ugv-vehicle-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

TEST(VehicleFile, TheThesisScenariosRunTheMasterTheyValidated) {
  for (const char* name : {"thesis-waypoints", "thesis-obstacle-1", "thesis-obstacle-2", "thesis-prefed-1"}) {
    const sc::Scenario s = sc::load_scenario(kSource / "scenarios" / (std::string(name) + ".json"));
    EXPECT_EQ(s.vehicle.name, "thesis-tank") << name;
    // The mission as master_config put it under the validated vehicle; a
    // prefed σ became a radius under f_r and the inflation of the validated one.
    master::Config want = validated_master();
    const master::Config got = sim::master_config(s);
    want.gps.origin_given = true;
    want.gps.origin_lat_deg = s.site.origin_lat_deg;
    want.gps.origin_lon_deg = s.site.origin_lon_deg;
    want.mission_count = static_cast<uint8_t>(s.mission.waypoints.size());
    for (size_t i = 0; i < s.mission.waypoints.size(); ++i) {
      want.mission[i] = Eigen::Vector2d(s.mission.waypoints[i].x_m, s.mission.waypoints[i].y_m);
    }
    want.waypoints.proximity_m = s.mission.proximity_m;
    want.follower.vt_proximity_m = s.mission.vt_proximity_m;
    want.start_x_m = s.start.x_m;
    want.start_y_m = s.start.y_m;
    want.start_heading_rad = s.start.heading_rad;
    want.use_prefed = s.ptem.source == sc::Ptem::Source::Prefed;
    want.prefed_count = static_cast<uint8_t>(s.ptem.prefed.size());
    for (size_t i = 0; i < s.ptem.prefed.size(); ++i) {
      const sc::PrefedObstacle& o = s.ptem.prefed[i];
      const double grow = want.mapper.vehicle_half_width_m + want.mapper.margin_m;
      want.prefed[i] = {o.x_m, o.y_m,
                        o.sigma_m ? ugv::ptem::boundary_radius_m(*o.sigma_m * *o.sigma_m, 0.01) - grow : o.radius_m};
    }
    expect_same_config(got, want, name);
    EXPECT_TRUE(got.gps.origin_given) << name;
    EXPECT_EQ(got.gps.origin_lat_deg, 32.7299) << name;
  }
}

TEST(VehicleFile, TheThesisScenariosTruthIsTheTankTheyValidated) {
  // Scenario defaults of the tank before vehicle files (world::TankParams{}).
  const ugv::hostsim::world::TankParams want{};
  const sc::Scenario s = sc::load_scenario(kSource / "scenarios/thesis-obstacle-1.json");
  const ugv::hostsim::world::TankParams& t = s.tank;
  for (const auto& [got, expect, key] :
       std::initializer_list<std::tuple<double, double, const char*>>{
           {t.length_m, want.length_m, "length_m"},
           {t.width_m, want.width_m, "width_m"},
           {t.effective_track_m, want.effective_track_m, "effective_track_m"},
           {t.sprocket_radius_m, want.sprocket_radius_m, "sprocket_radius_m"},
           {t.top_speed_mps, want.top_speed_mps, "top_speed_mps"},
           {t.stall_duty, want.stall_duty, "stall_duty"},
           {t.motor_lag_s, want.motor_lag_s, "motor_lag_s"},
           {t.slip_left, want.slip_left, "slip_left"},
           {t.slip_right, want.slip_right, "slip_right"},
           {t.drift_deg_per_10m, want.drift_deg_per_10m, "drift_deg_per_10m"},
           {t.encoder_ticks_per_m, want.encoder_ticks_per_m, "encoder_ticks_per_m"},
           {t.motor_current_full_a, want.motor_current_full_a, "motor_current_full_a"},
           {s.lrf.mount_forward_m, 0.0, "lrf mount_forward_m"},
           {s.gps.antenna_forward_m, 0.0, "gps antenna_forward_m"}}) {
    EXPECT_EQ(std::bit_cast<uint64_t>(got), std::bit_cast<uint64_t>(expect)) << key;
  }
}

TEST(VehicleFile, NodeMasterWithoutArgumentsRunsTheValidatedVehicle) {
  const sim::MasterSetup m = sim::master_setup("", "", kSource / "scenarios");
  EXPECT_EQ(m.vehicle_name, "thesis-tank");
  EXPECT_TRUE(m.scenario_file.empty());
  // The validated vehicle on Config's default mission, the origin at the first fix.
  expect_same_config(m.config, validated_master(), "ugv node master");
  EXPECT_FALSE(m.config.gps.origin_given);
  // With a scenario, its vehicle and mission, as `ugv sim` runs them.
  const sim::MasterSetup s = sim::master_setup("thesis-obstacle-2", "", kSource / "scenarios");
  expect_same_config(s.config, sim::master_config(sc::load_scenario(kSource / "scenarios/thesis-obstacle-2.json")),
                     "ugv node master --scenario thesis-obstacle-2");
}

TEST(VehicleFile, TheImagesBuiltInVehicleEqualsItsFile) {
  // The build's vehicle (UGV_VEHICLE) is thesis-tank unless configured otherwise.
  const sc::Vehicle file = sc::load_vehicle(kSource / master::default_vehicle_file::kSource);
  EXPECT_EQ(file.name, master::kDefaultVehicleName);
  expect_same_vehicle(master::kDefaultVehicle, file.master, "generated header");
  // And the copy of the file in the host's programs.
  const sc::Vehicle built_in = sc::find_vehicle(master::kDefaultVehicleName, temp_dir());
  EXPECT_EQ(built_in.file, master::kDefaultVehicleName);
  expect_same_vehicle(built_in.master, file.master, "built-in text");
  EXPECT_EQ(built_in.tank.encoder_ticks_per_m, file.tank.encoder_ticks_per_m);
}

TEST(VehicleFile, TheDefaultVehicleIsThesisTank) {
  EXPECT_STREQ(master::kDefaultVehicleName, "thesis-tank");
  expect_same_vehicle(master::kDefaultVehicle, master::vehicle_values(validated_master()), "built-in vehicle");
}

TEST(VehicleFile, EveryMissingKeyNamesItself) {
  const nlohmann::json full = thesis_tank_json();
  ASSERT_EQ(error_of(full), "");
  for (const auto& [key, value] : full["tank"].items()) {
    nlohmann::json j = full;
    j["tank"].erase(key);
    EXPECT_EQ(error_of(j), "vehicle t.json: /tank/" + key + ": is required (a number)");
  }
  for (const master::VehicleParamInfo& p : master::kVehicleParams) {
    nlohmann::json j = full;
    ASSERT_EQ(j["master"][p.group].erase(p.key), 1u) << p.group << "/" << p.key << " is not in thesis-tank.json";
    const char* what = p.kind == master::VehicleParamKind::Whole ? "a whole number" : "a number";
    EXPECT_EQ(error_of(j), std::string("vehicle t.json: /master/") + p.group + "/" + p.key + ": is required (" +
                               what + ")");
  }
  nlohmann::json j = full;
  j.erase("master");
  EXPECT_EQ(error_of(j), "vehicle t.json: /master/dead_reckoning/left_counts_per_m: is required (a number)");
}

TEST(VehicleFile, WrongTypesRangesAndKeysAreNamed) {
  const nlohmann::json full = thesis_tank_json();
  const struct {
    const char* pointer;
    nlohmann::json value;
    const char* error;
  } cases[] = {
      {"/master/mapper/margin_m", "wide", "/master/mapper/margin_m: must be a number, got string \"wide\""},
      {"/master/mapper/margin_m", -1, "/master/mapper/margin_m: must be in [0, 5], got -1"},
      {"/master/mapper/restricted_level", 0, "/master/mapper/restricted_level: must be in (0, 100], got 0"},
      {"/master/dead_reckoning/left_counts_per_m", 0,
       "/master/dead_reckoning/left_counts_per_m: must be in [-10000000, 10000000] and not 0, got 0"},
      {"/master/follower/max_side_switches", 4.5, "/master/follower/max_side_switches: must be a whole number, got 4.5"},
      {"/master/follower/max_side_switches", 256, "/master/follower/max_side_switches: must be in [0, 255], got 256"},
      {"/master/controller/speed_gain", true, "/master/controller/speed_gain: must be a number, got boolean true"},
      {"/master/pwm", 12.5, "/master/pwm: must be an object, got 12.5"},
      {"/tank/stall_duty", 1, "/tank/stall_duty: must be in [0, 1), got 1"},
      {"/tank/length_m", 0, "/tank/length_m: must be in (0, 5], got 0"},
      {"/master/controller/gain", 1, "/master/controller/gain: unknown key (known here: "},
      {"/master/steering", nlohmann::json::object(), "/master/steering: unknown key (known here: "},
      {"/colour", "green", "/colour: unknown key (known here: "},
  };
  for (const auto& c : cases) {
    nlohmann::json j = full;
    j[nlohmann::json::json_pointer(c.pointer)] = c.value;
    const std::string want = std::string("vehicle t.json: ") + c.error;
    EXPECT_EQ(error_of(j).substr(0, want.size()), want) << c.pointer;
  }
  EXPECT_EQ(error_of(nlohmann::json::array()), "vehicle t.json: /: must be an object, got array []");
  try {
    (void)sc::parse_vehicle("{ \"tank\": ", "t.json");
    FAIL() << "parsed";
  } catch (const sc::ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("vehicle t.json: not valid JSON: ", 0), 0u) << e.what();
  }
}

TEST(VehicleFile, AnUnknownVehicleListsTheKnownOnes) {
  try {
    (void)sc::find_vehicle("tiger", kSource / "vehicles");
    FAIL() << "found";
  } catch (const sc::ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("vehicle file not found: tiger (nor ", 0), 0u) << m;
    EXPECT_NE(m.find("known: thesis-tank"), std::string::npos) << m;
  }
  EXPECT_THROW((void)sc::load_vehicle("no/such/tank.json"), sc::ScenarioError);
}

TEST(VehicleFile, AScenarioNamesItsVehicleAndKeysOfTheVehicleAreRefused) {
  const std::string wp = R"("mission": { "waypoints": [ { "x_m": 1, "y_m": 2 } ] })";
  auto scenario_error = [](const std::string& text) {
    try {
      (void)sc::parse_scenario(text, "t.json");
    } catch (const sc::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(scenario_error("{ " + wp + R"(, "vehicle": "tiger" })").rfind(
                "scenario t.json: /vehicle: vehicle file not found: tiger", 0),
            0u);
  const std::string moved = " in the vehicle file the scenario names with \"vehicle\" (vehicles/SCHEMA.md)";
  EXPECT_EQ(scenario_error("{ " + wp + R"(, "tank": { "width_m": 0.5 } })"),
            "scenario t.json: /tank/width_m: is the vehicle's now: /tank/width_m" + moved);
  EXPECT_EQ(scenario_error("{ " + wp + R"(, "ptem": { "threshold": 0.01 } })"),
            "scenario t.json: /ptem/threshold: is the vehicle's now: /master/mapper/restricted_level" + moved);
  EXPECT_EQ(scenario_error("{ " + wp + R"(, "lrf": { "mount_forward_m": 0.1 } })"),
            "scenario t.json: /lrf/mount_forward_m: is the vehicle's now: /tank/lrf_mount_forward_m" + moved);
  EXPECT_EQ(scenario_error("{ " + wp + R"(, "gps": { "antenna_forward_m": 0.1 } })"),
            "scenario t.json: /gps/antenna_forward_m: is the vehicle's now: /tank/gps_antenna_forward_m" + moved);

  // A vehicle file by path; a broken one is named under the scenario.
  const auto dir = temp_dir();
  nlohmann::json wide = thesis_tank_json();
  wide["tank"]["width_m"] = 0.9;
  wide["tank"]["lrf_mount_forward_m"] = 0.2;
  wide["master"]["mapper"]["vehicle_radius_m"] = 0.6;
  std::ofstream(dir / "wide.json") << wide.dump(2);
  const sc::Scenario s = sc::parse_scenario(
      "{ " + wp + R"(, "vehicle": ")" + (dir / "wide.json").string() + R"(", "tank": { "slip_left": 0.05 } })",
      "t.json");
  EXPECT_EQ(s.vehicle.name, "wide");
  EXPECT_EQ(s.tank.width_m, 0.9);
  EXPECT_EQ(s.tank.slip_left, 0.05);  // the scenario's error model
  EXPECT_EQ(s.lrf.mount_forward_m, 0.2);
  EXPECT_FALSE(s.vehicle_replaced);
  EXPECT_EQ(sim::master_config(s).mapper.vehicle_half_width_m, 0.6);
  wide["master"]["gps_aiding"].erase("gain_dgps");
  std::ofstream(dir / "broken.json") << wide.dump(2);
  EXPECT_EQ(scenario_error("{ " + wp + R"(, "vehicle": ")" + (dir / "broken.json").string() + R"(" })"),
            "scenario t.json: /vehicle: vehicle broken.json: /master/gps_aiding/gain_dgps: is required (a number)");
  std::filesystem::remove_all(dir);
}

TEST(VehicleFile, AnotherVehicleUnderAScenarioKeepsItsErrorModelAndChecksTheStart) {
  sc::Scenario s = sc::parse_scenario(
      R"({ "mission": { "waypoints": [ { "x_m": 5, "y_m": 0 } ] }, "tank": { "slip_right": 0.04 },
           "obstacles": [ { "x_m": 0, "y_m": 0.6, "radius_m": 0.2 } ] })",
      "t.json");
  sc::Vehicle v = sc::find_vehicle("thesis-tank", kSource / "vehicles");
  v.name = "long";
  v.tank.length_m = 1.2;
  v.master[at(master::VehicleParam::controller_max_speed_mps)] = 0.3;
  sc::use_vehicle(s, v);
  EXPECT_TRUE(s.vehicle_replaced);
  EXPECT_EQ(s.tank.length_m, 1.2);
  EXPECT_EQ(s.tank.slip_right, 0.04);
  EXPECT_EQ(sim::master_config(s).controller.max_speed_mps, 0.3);
  v.tank.width_m = 1.0;  // reaches the cylinder beside the start
  s.name = "t";
  try {
    sc::use_vehicle(s, v);
    FAIL() << "a vehicle over an obstacle";
  } catch (const sc::ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scenario t: /obstacles/0: overlaps the vehicle at the start", 0), 0u)
        << e.what();
  }
}

TEST(VehicleFile, TheSchemaDocumentsEveryParameter) {
  const std::string schema = read_text(kSource / "vehicles/SCHEMA.md");
  for (const master::VehicleParamInfo& p : master::kVehicleParams) {
    const std::string heading = std::string("## `master.") + p.group + "`";
    const size_t from = schema.find(heading);
    ASSERT_NE(from, std::string::npos) << heading;
    const size_t to = schema.find("\n## ", from + heading.size());
    const std::string section = schema.substr(from, to == std::string::npos ? std::string::npos : to - from);
    EXPECT_NE(section.find(std::string("| `") + p.key + "` | " + p.unit), std::string::npos)
        << p.group << "/" << p.key << " (unit " << p.unit << ") has no row in vehicles/SCHEMA.md";
  }
}
