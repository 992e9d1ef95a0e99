// `ugv sim` as a user runs it: help, errors that name what is wrong, exit status.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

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
