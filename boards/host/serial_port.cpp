#include "boards/host/serial_port.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <termios.h>
#include <unistd.h>

namespace ugv::boards::host {
namespace {

speed_t standard_speed(uint32_t baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    case 4000000: return B4000000;
    default: return B0;
  }
}

[[noreturn]] void fail(const std::string& device, const std::string& what) {
  throw std::runtime_error("serial port " + device + ": " + what);
}

}  // namespace

SerialPort::SerialPort(const std::string& device, uint32_t baud) : device_(device) {
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) fail(device, std::strerror(errno));
  if (!isatty(fd_)) {
    ::close(fd_);
    fail(device, "not a serial line (a terminal device)");
  }
  termios t{};
  if (tcgetattr(fd_, &t) != 0) {
    const int e = errno;
    ::close(fd_);
    fail(device, std::strerror(e));
  }
  cfmakeraw(&t);  // no echo, no line editing, no CR/LF translation, 8 bits
  t.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CSIZE | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (tcsetattr(fd_, TCSANOW, &t) != 0) {
    const int e = errno;
    ::close(fd_);
    fail(device, std::string("cannot set raw 8N1: ") + std::strerror(e));
  }
  try {
    set_baud(baud);
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  tcflush(fd_, TCIOFLUSH);  // nothing from before we were listening
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

void SerialPort::set_baud(uint32_t baud) {
  const speed_t s = standard_speed(baud);
  if (s != B0) {
    termios t{};
    if (tcgetattr(fd_, &t) != 0 || cfsetispeed(&t, s) != 0 || cfsetospeed(&t, s) != 0 ||
        tcsetattr(fd_, TCSANOW, &t) != 0) {
      fail(device_, "cannot set " + std::to_string(baud) + " baud: " + std::strerror(errno));
    }
  } else if (baud == 0 || !set_any_baud(fd_, baud)) {
    fail(device_, "the driver refuses " + std::to_string(baud) + " baud");
  }
  baud_ = baud;
}

size_t SerialPort::read_some(uint8_t* out, size_t max) {
  const ssize_t n = ::read(fd_, out, max);
  if (n > 0) return static_cast<size_t>(n);
  if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
  // EIO: the other end of a pseudo-terminal closed, or the adapter went away.
  fail(device_, std::string("read: ") + std::strerror(errno));
}

size_t SerialPort::write_some(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const ssize_t n = ::write(fd_, data, size);
  if (n >= 0) return static_cast<size_t>(n);
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
  fail(device_, std::string("write: ") + std::strerror(errno));
}

}  // namespace ugv::boards::host
