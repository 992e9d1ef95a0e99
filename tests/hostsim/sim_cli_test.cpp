// `ugv sim` as a user runs it: help, errors that name what is wrong, exit status.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/run_ugv.hpp"

using ugv::testing::run_ugv;

TEST(SimCli, HelpNamesTheFilesItWrites) {
  const auto r = run_ugv("sim --help");
  EXPECT_EQ(r.status, 0);
  for (const char* word : {"summary.json", "can.log", "trajectory.svg", "heading.svg", "--seed", "--out"}) {
    EXPECT_NE(r.output.find(word), std::string::npos) << word;
  }
}

TEST(SimCli, AnUnknownScenarioIsNamedWithTheKnownOnes) {
  const auto r = run_ugv("sim no-such-mission --quiet");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no-such-mission"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("thesis-obstacle-1"), std::string::npos) << r.output;
}

TEST(SimCli, BadOptionsAreUsageErrors) {
  EXPECT_EQ(run_ugv("sim --seed").status, 2);
  EXPECT_EQ(run_ugv("sim --seed -3").status, 2);
  EXPECT_EQ(run_ugv("sim --time-limit 0").status, 2);
  EXPECT_EQ(run_ugv("sim --frobnicate").status, 2);
}

TEST(SimCli, AnUnfinishedMissionExitsOneAndStillWritesItsFiles) {
  const auto dir = std::filesystem::temp_directory_path() / ("ugv_sim_cli_" + std::to_string(::getpid()));
  const auto r = run_ugv("sim thesis-waypoints --quiet --time-limit 5 --out " + dir.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("FAILED"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "summary.json"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "trajectory.svg"));
  std::filesystem::remove_all(dir);
}

TEST(SimCli, ReproducibleRunsWriteIdenticalFiles) {
  const auto base = std::filesystem::temp_directory_path() / ("ugv_sim_repro_" + std::to_string(::getpid()));
  for (const char* run : {"a", "b"}) {
    const auto r = run_ugv("sim thesis-obstacle-1 --quiet --reproducible --time-limit 8 --out " + (base / run).string());
    ASSERT_EQ(r.status, 1) << r.output;  // 8 s is not the whole mission
  }
  auto read = [](const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  for (const char* file : {"can.log", "master.ticklog", "gps_lrf.ticklog", "compass.ticklog", "trajectory.svg"}) {
    const std::string a = read(base / "a" / file), b = read(base / "b" / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == b) << file << " differs between two runs";
  }
  std::filesystem::remove_all(base);
}

TEST(SimCli, SuccessAndTheExitStatusAreTheTruths) {
  const auto dir = std::filesystem::temp_directory_path() / ("ugv_sim_truth_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto summary = [](const std::filesystem::path& d) {
    std::ifstream f(d / "summary.json");
    return nlohmann::json::parse(f);
  };
  {
    const auto r = run_ugv("sim thesis-prefed-1 --quiet --reproducible --out " + (dir / "good").string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("truly reached (the true vehicle within 0.70 m) 5/5"), std::string::npos) << r.output;
    const nlohmann::json j = summary(dir / "good");
    EXPECT_TRUE(j["success"].get<bool>());
    EXPECT_TRUE(j["believed_success"].get<bool>());
    EXPECT_EQ(j["true_waypoints_reached"].get<int>(), 5);
    EXPECT_EQ(j["worst_miss_m"].get<double>(), 0.0);
  }
  // The same mission with a GPS off by a few metres all along (a schema-legal
  // scenario): the master reaches every waypoint it believes in, the vehicle none.
  std::ifstream in(std::filesystem::path(UGV_SOURCE_DIR) / "scenarios" / "thesis-waypoints.json");
  nlohmann::json sc = nlohmann::json::parse(in);
  nlohmann::json steady = {{"sigma_m", 4.0}, {"tau_s", 1e6}};
  sc["gps"]["errors"] = {{"single", steady},           {"differential", steady},     {"rtk_float", steady},
                         {"rtk_fixed_static", steady}, {"rtk_fixed_moving", steady}};
  const auto file = dir / "gps-bias.json";
  std::ofstream(file) << sc.dump(2);
  const auto r = run_ugv("sim " + file.string() + " --quiet --reproducible --out " + (dir / "bias").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("FAILED — waypoint missed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 missed by "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the master believed every waypoint reached"), std::string::npos) << r.output;
  const nlohmann::json j = summary(dir / "bias");
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_TRUE(j["believed_success"].get<bool>());
  EXPECT_EQ(j["waypoints_reached"].size(), 5u);
  EXPECT_TRUE(j["true_waypoints"][0]["t_s"].is_null());
  EXPECT_GT(j["true_waypoints"][0]["miss_m"].get<double>(), 1.0);
  EXPECT_GT(j["worst_miss_m"].get<double>(), 1.0);
  std::filesystem::remove_all(dir);
}
