#pragma once
// A serial line of the Linux host board (a USB-serial adapter, an RS-232 port, a
// pseudo-terminal): termios raw mode, 8 data bits, no parity, one stop bit, no
// flow control, non-blocking, so that a node's tick never waits on its UART.
//
// Bit rates: the standard termios ones (B4800 … B4000000), and any other — the
// URG-04LX's 250000 and 750000 — through termios2 with BOTHER, which Linux
// serial drivers accept when their clock can divide to it.
#include <cstddef>
#include <cstdint>
#include <string>

namespace ugv::boards::host {

class SerialPort {
 public:
  // Opens and configures the device. Throws std::runtime_error naming the device
  // and the reason: missing, not a terminal, permission, a rate it refuses.
  SerialPort(const std::string& device, uint32_t baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Changes the bit rate (the LRF after its SS command). Throws as above.
  void set_baud(uint32_t baud);
  uint32_t baud() const { return baud_; }

  // Whatever has arrived, up to max bytes; 0 when nothing has. Throws when the
  // line is gone (the adapter was unplugged).
  size_t read_some(uint8_t* out, size_t max);
  // As much as the driver takes now; the caller keeps the rest for the next tick.
  size_t write_some(const uint8_t* data, size_t size);

  const std::string& device() const { return device_; }
  int fd() const { return fd_; }

 private:
  std::string device_;
  int fd_ = -1;
  uint32_t baud_ = 0;
};

// Sets fd's bit rate (both directions) to any value; false if the driver refuses.
// In its own file: <asm/termbits.h> and <termios.h> cannot share one.
bool set_any_baud(int fd, uint32_t baud);

}  // namespace ugv::boards::host
