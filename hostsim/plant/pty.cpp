#include "hostsim/plant/pty.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

namespace ugv::hostsim::plant {

// In its own file like boards/host's serial_any_baud.cpp: <asm/termbits.h>
// (termios2, any rate) cannot share a file with <termios.h>.
uint32_t termios2_ospeed(int fd);

namespace {
[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw std::runtime_error("pseudo-terminal for the " + name + ": " + what);
}
}  // namespace

Pty::Pty(const std::string& name, const std::string& link_path) : name_(name) {
  master_fd_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_fd_ < 0) fail(name, std::string("posix_openpt: ") + std::strerror(errno));
  char buf[128];
  if (grantpt(master_fd_) != 0 || unlockpt(master_fd_) != 0 || ptsname_r(master_fd_, buf, sizeof buf) != 0) {
    const int e = errno;
    ::close(master_fd_);
    fail(name, std::strerror(e));
  }
  slave_path_ = buf;
  slave_fd_ = ::open(buf, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  termios t{};
  if (slave_fd_ < 0 || tcgetattr(slave_fd_, &t) != 0) {
    const int e = errno;
    if (slave_fd_ >= 0) ::close(slave_fd_);
    ::close(master_fd_);
    fail(name, slave_path_ + ": " + std::strerror(e));
  }
  cfmakeraw(&t);
  tcsetattr(slave_fd_, TCSANOW, &t);
  if (!link_path.empty()) {
    struct stat st {};
    if (lstat(link_path.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        ::close(slave_fd_);
        ::close(master_fd_);
        fail(name, link_path + " exists and is not a symbolic link: not replaced");
      }
      ::unlink(link_path.c_str());
    }
    if (symlink(slave_path_.c_str(), link_path.c_str()) != 0) {
      const int e = errno;
      ::close(slave_fd_);
      ::close(master_fd_);
      fail(name, "cannot link " + link_path + " to " + slave_path_ + ": " + std::strerror(e));
    }
    link_path_ = link_path;
  }
}

Pty::~Pty() {
  if (!link_path_.empty()) {
    char target[128];
    const ssize_t n = readlink(link_path_.c_str(), target, sizeof target - 1);
    // Only our own link: another plant may have replaced it since.
    if (n > 0 && std::string(target, static_cast<size_t>(n)) == slave_path_) ::unlink(link_path_.c_str());
  }
  if (slave_fd_ >= 0) ::close(slave_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
}

size_t Pty::write_some(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const ssize_t n = ::write(master_fd_, data, size);
  if (n > 0) return static_cast<size_t>(n);
  if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
    fail(name_, std::string("write: ") + std::strerror(errno));
  }
  return 0;
}

size_t Pty::read_some(uint8_t* out, size_t max) {
  const ssize_t n = ::read(master_fd_, out, max);
  if (n > 0) return static_cast<size_t>(n);
  // EIO: no slave open at the moment (we hold one, so only while closing).
  if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != EIO) {
    fail(name_, std::string("read: ") + std::strerror(errno));
  }
  return 0;
}

uint32_t Pty::line_baud() const { return termios2_ospeed(master_fd_); }

}  // namespace ugv::hostsim::plant
