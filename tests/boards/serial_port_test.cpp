// The host board's serial port against a pseudo-terminal: bytes written at one
// end arrive intact through termios at the other, both ways, at several bit rates
// (a pty does not pace by them, but every rate must be accepted and applied);
// raw mode passes every byte value, CR and LF untouched; errors name the device.
#include "boards/host/serial_port.hpp"

#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

using ugv::boards::host::SerialPort;

namespace {

struct Pty {
  int master = -1;
  int slave = -1;
  std::string path;
  Pty() {
    char name[128] = {};
    if (openpty(&master, &slave, name, nullptr, nullptr) == 0) path = name;
    // The test's own end raw too, so that it neither echoes nor translates.
    termios t{};
    tcgetattr(master, &t);
    cfmakeraw(&t);
    tcsetattr(master, TCSANOW, &t);
  }
  ~Pty() {
    if (slave >= 0) close(slave);
    if (master >= 0) close(master);
  }
};

std::vector<uint8_t> every_byte_twice() {
  std::vector<uint8_t> v;
  for (int r = 0; r < 2; ++r) {
    for (int b = 0; b < 256; ++b) v.push_back(static_cast<uint8_t>(b));
  }
  return v;
}

// Reads from the port until n bytes came or a second passed.
std::vector<uint8_t> read_n(SerialPort& port, size_t n) {
  std::vector<uint8_t> got;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  uint8_t buf[256];
  while (got.size() < n && std::chrono::steady_clock::now() < until) {
    const size_t k = port.read_some(buf, sizeof buf);
    got.insert(got.end(), buf, buf + k);
    if (k == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return got;
}

}  // namespace

TEST(SerialPort, BytesArriveIntactBothWaysAtSeveralRates) {
  for (uint32_t baud : {4800u, 38400u, 115200u, 250000u, 750000u}) {
    Pty pty;
    ASSERT_FALSE(pty.path.empty());
    SerialPort port(pty.path, baud);
    EXPECT_EQ(port.baud(), baud);
    // The rate reached the line settings (standard or termios2).
    termios t{};
    ASSERT_EQ(tcgetattr(port.fd(), &t), 0);
    EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_EQ(t.c_cflag & (PARENB | CSTOPB), 0u);
    EXPECT_EQ(t.c_lflag & (ICANON | ECHO), 0u);

    const std::vector<uint8_t> sent = every_byte_twice();
    ASSERT_EQ(write(pty.master, sent.data(), sent.size()), static_cast<ssize_t>(sent.size()));
    EXPECT_EQ(read_n(port, sent.size()), sent) << baud << " baud";

    const std::string line = "$HEHDT,123.4,T*2C\r\n";
    size_t off = 0;
    while (off < line.size()) off += port.write_some(reinterpret_cast<const uint8_t*>(line.data()) + off, line.size() - off);
    std::string back(line.size(), '\0');
    size_t got = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (got < line.size() && std::chrono::steady_clock::now() < until) {
      const ssize_t k = read(pty.master, back.data() + got, line.size() - got);
      if (k > 0) got += static_cast<size_t>(k);
    }
    EXPECT_EQ(back, line) << baud << " baud";
  }
}

TEST(SerialPort, ReadingNothingDoesNotBlock) {
  Pty pty;
  SerialPort port(pty.path, 115200);
  uint8_t buf[16];
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port.read_some(buf, sizeof buf), 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(100));
}

TEST(SerialPort, TheRateCanChangeOnAnOpenLine) {
  Pty pty;
  SerialPort port(pty.path, 115200);
  port.set_baud(750000);  // what the LRF driver asks for after SS
  EXPECT_EQ(port.baud(), 750000u);
  port.set_baud(115200);
  termios t{};
  ASSERT_EQ(tcgetattr(port.fd(), &t), 0);
  EXPECT_EQ(cfgetospeed(&t), static_cast<speed_t>(B115200));
}

TEST(SerialPort, ErrorsNameTheDevice) {
  try {
    SerialPort port("/dev/no-such-serial-line", 115200);
    FAIL() << "opened a missing device";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/no-such-serial-line"), std::string::npos) << e.what();
  }
  try {
    SerialPort port("/dev/null", 115200);
    FAIL() << "took /dev/null for a serial line";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a serial line"), std::string::npos) << e.what();
  }
  Pty pty;
  try {
    SerialPort port(pty.path, 0);
    FAIL() << "accepted 0 baud";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(pty.path), std::string::npos) << e.what();
  }
}
