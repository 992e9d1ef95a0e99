// The plant's pseudo-terminals, end to end through the node's own serial port
// (boards/host SerialPort): bytes both ways, the node's rate seen from the
// plant's side, raw mode from the start, the link made and removed.
#include "hostsim/plant/pty.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "boards/host/serial_port.hpp"

using ugv::boards::host::SerialPort;
using ugv::hostsim::plant::Pty;

namespace {

std::string read_for(SerialPort& port, size_t want) {
  std::string got;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  uint8_t buf[256];
  while (got.size() < want && std::chrono::steady_clock::now() < until) {
    const size_t n = port.read_some(buf, sizeof buf);
    got.append(reinterpret_cast<char*>(buf), n);
    if (n == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return got;
}

std::string read_for(Pty& pty, size_t want, int ms = 2000) {
  std::string got;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  uint8_t buf[256];
  while (got.size() < want && std::chrono::steady_clock::now() < until) {
    const size_t n = pty.read_some(buf, sizeof buf);
    got.append(reinterpret_cast<char*>(buf), n);
    if (n == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return got;
}

}  // namespace

TEST(PlantPty, BytesBothWaysAndTheNodesRate) {
  const std::string link = ::testing::TempDir() + "ugv-pty-test-lrf-" + std::to_string(getpid());
  {
    Pty pty("LRF", link);
    EXPECT_EQ(pty.device(), link);
    ASSERT_TRUE(std::filesystem::is_symlink(link));
    EXPECT_EQ(std::filesystem::read_symlink(link).string(), pty.slave_path());
    // Nobody has the line yet: what the plant writes must not come back (raw, no echo).
    const std::string early = "QT\n";
    pty.write_some(reinterpret_cast<const uint8_t*>(early.data()), early.size());
    EXPECT_EQ(read_for(pty, 1, 100), "");

    SerialPort node(link, 115200);  // flushes what came before it
    EXPECT_EQ(pty.line_baud(), 115200u);
    std::string sensor;
    for (int i = 0; i < 256; ++i) sensor.push_back(static_cast<char>(i));  // every byte value, CR and LF too
    ASSERT_EQ(pty.write_some(reinterpret_cast<const uint8_t*>(sensor.data()), sensor.size()), sensor.size());
    EXPECT_EQ(read_for(node, sensor.size()), sensor);
    const std::string command = "SS750000\n";
    ASSERT_EQ(node.write_some(reinterpret_cast<const uint8_t*>(command.data()), command.size()), command.size());
    EXPECT_EQ(read_for(pty, command.size()), command);
    node.set_baud(750000);  // a rate termios has no constant for
    EXPECT_EQ(pty.line_baud(), 750000u);
  }
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link))) << "link left behind";
}

TEST(PlantPty, RefusesToReplaceAFile) {
  const std::string path = ::testing::TempDir() + "ugv-pty-test-file-" + std::to_string(getpid());
  { std::FILE* f = std::fopen(path.c_str(), "w"); ASSERT_NE(f, nullptr); std::fclose(f); }
  try {
    Pty pty("GPS", path);
    FAIL() << "replaced " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("GPS"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(path));
  std::filesystem::remove(path);
}
