// The scenario loader: defaults, and errors that name the file and the key's
// JSON path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "hostsim/scenario/scenario.hpp"

namespace sc = ugv::hostsim::scenario;

namespace {

const char* kMinimal = R"({ "mission": { "waypoints": [ { "x_m": 1, "y_m": 2 } ] } })";

// The error message parse_scenario gives for the text, or "" if it loads.
std::string error_of(const std::string& json) {
  try {
    (void)sc::parse_scenario(json, "t.json");
  } catch (const sc::ScenarioError& e) {
    return e.what();
  }
  return "";
}

// kMinimal with one more top-level member.
std::string with(const std::string& member) {
  return std::string(R"({ "mission": { "waypoints": [ { "x_m": 1, "y_m": 2 } ] }, )") + member + " }";
}

std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ugv-scenario-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

TEST(ScenarioLoader, MinimalScenarioTakesTheDocumentedDefaults) {
  const sc::Scenario s = sc::parse_scenario(kMinimal, "t.json");
  ASSERT_EQ(s.mission.waypoints.size(), 1u);
  EXPECT_EQ(s.mission.waypoints[0].y_m, 2.0);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.mission.proximity_m, 0.7);
  EXPECT_EQ(s.mission.vt_proximity_m, 0.4);
  EXPECT_EQ(s.vehicle.name, "thesis-tank");
  EXPECT_EQ(s.tank.length_m, 0.60);  // from the vehicle
  EXPECT_EQ(s.tank.drift_deg_per_10m, 10.0);
  EXPECT_EQ(s.lrf.baud, 115200u);
  EXPECT_EQ(s.lrf.range_sigma_m, 0.010);
  EXPECT_EQ(s.compass.baud, 9600u);
  EXPECT_EQ(s.compass.rate_hz, 20.0);
  EXPECT_EQ(s.compass.variation_deg, 4.4);  // from the site
  EXPECT_EQ(s.gps.rate_hz, 10.0);
  EXPECT_EQ(s.gps.mode, ugv::hostsim::sensors::GpsParams::Mode::Rtk);
  EXPECT_EQ(s.gps.start_utc_ms, 1239811200000);
  EXPECT_EQ(s.site.origin_lat_deg, 32.7299);
  EXPECT_EQ(s.ptem.source, sc::Ptem::Source::Mapped);
  EXPECT_TRUE(s.obstacles.cylinders.empty());
}

TEST(ScenarioLoader, ValuesAreReadIntoTheirModels) {
  const sc::Scenario s = sc::parse_scenario(
      with(R"("seed": 18446744073709551615, "start": { "heading_deg": 90 },
              "walls": [ { "from": { "x_m": 5, "y_m": -1 }, "to": { "x_m": 5, "y_m": 1 } } ],
              "tank": { "slip_left": 0.1 }, "lrf": { "baud": 750000, "fault": { "mode": "stall", "at_s": 3 } },
              "compass": { "sentence": "HDG", "deviation_deg": -2 },
              "gps": { "mode": "single", "rtk": { "drop_to": "differential" },
                       "errors": { "single": { "sigma_m": 2 } } },
              "site": { "declination_deg": -3 })"),
      "t.json");
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  EXPECT_NEAR(s.start.heading_rad, std::numbers::pi / 2, 1e-15);
  ASSERT_EQ(s.obstacles.walls.size(), 1u);
  EXPECT_EQ(s.obstacles.walls[0].b_m.y(), 1.0);
  EXPECT_EQ(s.tank.slip_left, 0.1);
  EXPECT_EQ(s.lrf.baud, 750000u);
  EXPECT_EQ(s.lrf.fault.mode, ugv::hostsim::sensors::LrfFault::Mode::Stall);
  EXPECT_EQ(s.compass.sentence, ugv::hostsim::sensors::CompassParams::Sentence::Hdg);
  EXPECT_EQ(s.compass.variation_deg, -3.0);
  EXPECT_EQ(s.gps.variation_deg, -3.0);
  EXPECT_EQ(s.gps.drop_to, ugv::hostsim::sensors::GpsSolution::Differential);
  EXPECT_EQ(s.gps.single.sigma_m, 2.0);
  EXPECT_EQ(s.gps.single.tau_s, 60.0);
}

TEST(ScenarioLoader, OutOfRangeValueNamesFileAndPath) {
  // The file's name, not its directory, leads the message.
  const auto dir = temp_dir();
  const auto file = dir / "thesis-obstacle-1.json";
  std::ofstream(file) << with(R"("obstacles": [ { "x_m": 2.74, "y_m": 5.94, "radius_m": -1 } ])");
  try {
    (void)sc::load_scenario(file);
    FAIL() << "loaded";
  } catch (const sc::ScenarioError& e) {
    EXPECT_STREQ(e.what(), "scenario thesis-obstacle-1.json: /obstacles/0/radius_m: must be > 0, got -1");
  }
  std::filesystem::remove_all(dir);
}

TEST(ScenarioLoader, UnknownKeysAreErrorsAtEveryDepth) {
  EXPECT_EQ(error_of(with(R"("colour": "red")")).substr(0, 43), "scenario t.json: /colour: unknown key (know");
  const std::string nested = error_of(with(R"("tank": { "slip_lefft": 0.1 })"));
  EXPECT_EQ(nested.substr(0, 46), "scenario t.json: /tank/slip_lefft: unknown key");
  EXPECT_NE(nested.find("slip_left"), std::string::npos) << nested;  // the known keys are listed
  EXPECT_EQ(error_of(with(R"("gps": { "errors": { "single": { "sigma": 1 } } })")).substr(0, 50),
            "scenario t.json: /gps/errors/single/sigma: unknown");
  EXPECT_EQ(error_of(R"({ "mission": { "waypoints": [ { "x_m": 1, "y_m": 2, "z_m": 0 } ] } })").substr(0, 48),
            "scenario t.json: /mission/waypoints/0/z_m: unkno");
}

TEST(ScenarioLoader, RangeAndTypeErrorsSayWhatIsExpected) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"("tank": { "slip_left": 1 })", "/tank/slip_left: must be in [0, 1), got 1"},
      {R"("tank": { "drift_deg_per_10m": "left" })", "/tank/drift_deg_per_10m: must be a number, got string \"left\""},
      {R"("vehicle": 3)", "/vehicle: must be a string, got 3"},
      {R"("seed": -3)", "/seed: must be >= 0, got -3"},
      {R"("seed": 1.5)", "/seed: must be a whole number from 0 to 18446744073709551615, got 1.5"},
      {R"("start": { "heading_deg": 360 })", "/start/heading_deg: must be in [0, 360), got 360"},
      {R"("lrf": { "baud": 9600 })",
       "/lrf/baud: must be one of 19200, 38400, 57600, 115200, 250000, 500000, 750000, got 9600"},
      {R"("lrf": { "boots_in_scip2": 1 })", "/lrf/boots_in_scip2: must be true or false, got 1"},
      {R"("lrf": { "reliable_range_m": 4.5 })", "/lrf/reliable_range_m: must be <= max_range_m (4), got 4.5"},
      {R"("lrf": { "fault": { "mode": "smoke" } })",
       "/lrf/fault/mode: must be one of \"none\", \"stall\", \"garble\", got \"smoke\""},
      {R"("gps": { "rate_hz": 50 })", "/gps/rate_hz: must be in [2, 20], got 50"},
      {R"("gps": { "minute_decimals": 3 })", "/gps/minute_decimals: must be in [4, 10], got 3"},
      {R"("gps": { "talker": "gp" })", "/gps/talker: must be two capital letters, got \"gp\""},
      {R"("gps": { "rtk": { "recover_min_s": 5, "recover_max_s": 3 } })",
       "/gps/rtk/recover_max_s: must be >= recover_min_s (5), got 3"},
      {R"("compass": { "baud": 4800, "sentence": "HDG" })",
       "/compass/rate_hz: HDG sentences of 29 bytes at 20 Hz need more than 4800 baud carries (at most 16.6 Hz)"},
      {R"("site": { "start_utc": "yesterday" })", "/site/start_utc: UTC time 'yesterday': "},
      {R"("ptem": { "source": "prefed" })", "/ptem/prefed: needs at least one obstacle when source is \"prefed\""},
      {R"("ptem": { "prefed": [ { "x_m": 1, "y_m": 1, "radius_m": 0.1 } ] })",
       "/ptem/prefed: is given but source is \"mapped\""},
      {R"("obstacles": [ { "x_m": 1 } ])", "/obstacles/0/y_m: is required (a number)"},
      {R"("obstacles": [ { "x_m": 0.2, "y_m": 0, "radius_m": 0.2 } ])",
       "/obstacles/0: overlaps the vehicle at the start (clearance -0.3 m)"},
      {R"("obstacles": { "x_m": 1 })", "/obstacles: must be an array, got object"},
      {R"("walls": [ { "from": { "x_m": 1, "y_m": 1 }, "to": { "x_m": 1, "y_m": 1 } } ])",
       "/walls/0: a wall needs two different ends"},
      {R"("tank": 3)", "/tank: must be an object, got 3"},
  };
  for (const auto& [member, expect] : cases) {
    const std::string e = error_of(with(member));
    EXPECT_EQ(e.substr(0, 17 + expect.size()), "scenario t.json: " + expect) << member;
  }
  EXPECT_EQ(error_of(R"({ "mission": { "waypoints": [] } })"),
            "scenario t.json: /mission/waypoints: needs at least one waypoint");
  EXPECT_EQ(error_of(R"({ })"), "scenario t.json: /mission/waypoints: needs at least one waypoint");
}

TEST(ScenarioLoader, MalformedJsonAndMissingFilesAreNamed) {
  EXPECT_EQ(error_of("{ \"seed\": 1, }").substr(0, 37), "scenario t.json: not valid JSON: [jso");
  try {
    (void)sc::load_scenario("no/such/dir/x.json");
    FAIL();
  } catch (const sc::ScenarioError& e) {
    EXPECT_STREQ(e.what(), "scenario file not found: no/such/dir/x.json");
  }
}

TEST(ScenarioLoader, ResolvesNamesInTheScenariosFolder) {
  const std::filesystem::path dir = std::filesystem::path(UGV_SOURCE_DIR) / "scenarios";
  EXPECT_EQ(sc::resolve_scenario("thesis-obstacle-1", dir), dir / "thesis-obstacle-1.json");
  try {
    (void)sc::resolve_scenario("thesis-obstacle-9", dir);
    FAIL();
  } catch (const sc::ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("scenario file not found: thesis-obstacle-9", 0), 0u) << m;
    EXPECT_NE(m.find("thesis-obstacle-2, thesis-prefed-1, thesis-waypoints"), std::string::npos) << m;
  }
}
