// ugv node, ugv plant, ugv replay and ugv bus as a user runs them: help, errors
// naming what is wrong, and the replay of a run driven through drive frames.
// (Against a real CAN stack they run in the VM test, tests/vm.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/run_ugv.hpp"

using ugv::testing::run_ugv;

namespace {
bool has(const std::string& text, const std::string& word) { return text.find(word) != std::string::npos; }
}  // namespace

TEST(NodeCli, HelpAndUsageErrors) {
  for (const char* cmd : {"node --help", "plant --help", "replay --help", "bus --help"}) {
    EXPECT_EQ(run_ugv(cmd).status, 0) << cmd;
  }
  auto r = run_ugv("node");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.output, "compass, gps-lrf or master")) << r.output;
  r = run_ugv("node rudder --can vcan0");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.output, "unknown node 'rudder'")) << r.output;
  r = run_ugv("node compass --can vcan0");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.output, "compass needs --compass DEV")) << r.output;
  r = run_ugv("node gps-lrf --can vcan0 --compass /dev/ttyS0");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.output, "--compass is for the compass node")) << r.output;
  r = run_ugv("node master --time-scale 0");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.output, "time scale")) << r.output;
  r = run_ugv("node master --scenario no-such-mission");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.output, "no-such-mission")) << r.output;
  r = run_ugv("plant --frobnicate");
  EXPECT_EQ(r.status, 2);
  r = run_ugv("bus agree only-one.log");
  EXPECT_EQ(r.status, 2);
  r = run_ugv("replay");
  EXPECT_EQ(r.status, 2);
  r = run_ugv("replay /nonexistent/can.log");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.output, "/nonexistent/can.log")) << r.output;
}

// Here the kernel has no CAN support or no such interface: either way the
// error names the interface and why.
TEST(NodeCli, AMissingCanInterfaceIsNamed) {
  auto r = run_ugv("node master --can ugvcan-missing --duration 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.output, "CAN interface ugvcan-missing")) << r.output;
  EXPECT_TRUE(has(r.output, "no CAN support") || has(r.output, "no such interface")) << r.output;
  r = run_ugv("plant --can ugvcan-missing --quiet");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.output, "CAN interface ugvcan-missing")) << r.output;
}

// The thesis's obstacle mission with the bench's wiring (encoders and duties as
// drive frames on the simulated bus) still succeeds, and its can.log replayed
// makes the master send the same duties and telemetry frame for frame. A log
// with one encoder count changed must not replay the same.
TEST(NodeCli, ARunWithDriveFramesReplaysToTheSameDecisions) {
  const auto dir = std::filesystem::temp_directory_path() / ("ugv_replay_cli_" + std::to_string(::getpid()));
  const auto sim = run_ugv("sim thesis-obstacle-1 --drive-frames --quiet --out " + dir.string());
  ASSERT_EQ(sim.status, 0) << sim.output;
  EXPECT_TRUE(has(sim.output, "SUCCESS")) << sim.output;
  const auto log = (dir / "can.log").string();
  auto r = run_ugv("replay " + log + " --every 10");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "the replay sent what the logged master sent")) << r.output;
  EXPECT_TRUE(has(r.output, "heading_deg")) << r.output;
  std::printf("%s", r.output.substr(r.output.rfind("replayed")).c_str());

  // Tamper with one plant_encoders frame 20 s into the run.
  std::ifstream in(log);
  std::ostringstream out;
  std::string line;
  bool changed = false;
  while (std::getline(in, line)) {
    if (!changed && line.rfind("(0000000020.", 0) == 0 && line.find(" 041#") != std::string::npos) {
      const size_t hash = line.find('#');
      line[hash + 1] = line[hash + 1] == '0' ? '8' : '0';  // the left count's low byte, high nibble
      changed = true;
    }
    out << line << '\n';
  }
  ASSERT_TRUE(changed);
  const auto bad = (dir / "tampered.log").string();
  std::ofstream(bad) << out.str();
  r = run_ugv("replay " + bad + " --scenario thesis-obstacle-1 --quiet");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(has(r.output, "DIFFERS")) << r.output;
  std::filesystem::remove_all(dir);
}
