#include "hostsim/pil/qemu_node.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ugv::hostsim::pil {
namespace link = boards::pil;

namespace {

std::filesystem::path make_temp_dir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "ugv-pil-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("cannot create a temporary folder: " + std::string(std::strerror(errno)));
  return tmpl;
}

std::string tail_of(const std::filesystem::path& file, size_t max_bytes = 600) {
  std::ifstream f(file, std::ios::binary);
  if (!f) return {};
  std::stringstream ss;
  ss << f.rdbuf();
  std::string s = ss.str();
  if (s.size() > max_bytes) s = "…" + s.substr(s.size() - max_bytes);
  return s;
}

}  // namespace

QemuNode::QemuNode(std::string name, const std::filesystem::path& elf, const QemuOptions& options)
    : name_(std::move(name)), elf_(elf), options_(options) {
  if (!std::filesystem::is_regular_file(elf_)) {
    throw std::runtime_error(name_ + ": firmware image " + elf_.string() +
                             " not found (build it: cmake --preset cortex-m3 && cmake --build build/cortex-m3)");
  }
  dir_ = make_temp_dir();
  const std::filesystem::path sock = dir_ / "link.sock";
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (sock.string().size() >= sizeof addr.sun_path) fail("socket path too long: " + sock.string());
  std::strcpy(addr.sun_path, sock.c_str());
  if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(listen_fd_, 1) != 0) {
    fail("cannot listen on " + sock.string() + ": " + std::strerror(errno));
  }
  if (options_.console_log.empty()) options_.console_log = dir_ / "console.log";

  const std::string chardev = "socket,id=link,path=" + sock.string();
  std::vector<std::string> args = {options_.qemu,   "-M",       "mps2-an385", "-display", "none",
                                   "-monitor",      "none",     "-icount",    "shift=0,sleep=off",
                                   "-semihosting-config", "enable=on,target=native",
                                   "-chardev",      chardev,    "-serial",    "chardev:link",
                                   "-kernel",       elf_.string()};
  pid_ = ::fork();
  if (pid_ < 0) fail(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    const int log = ::open(options_.console_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) {
      ::dup2(log, 1);
      ::dup2(log, 2);
    }
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, 0);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execvp(argv[0], argv.data());
    std::fprintf(stderr, "cannot run %s: %s (Debian package qemu-system-arm)\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  // QEMU connects as the socket's client when it starts.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.answer_timeout_s);
  for (;;) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      fd_ = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd_ >= 0) break;
    }
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      fail("QEMU exited before connecting its link");
    }
    if (std::chrono::steady_clock::now() > deadline) fail("QEMU did not connect its link");
  }
  const std::vector<Frame> frames = collect_until(link::ToHost::Hello);
  link::Reader r = frames.back().reader();
  hello_.node = r.u8();
  hello_.slot_count = r.u8();
  hello_.loop_instructions = r.u32();
  hello_.loop_timer_counts = r.u32();
  hello_.instructions_per_count = r.u32();
}

QemuNode::~QemuNode() {
  if (fd_ >= 0) ::close(fd_);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void QemuNode::fail(const std::string& what) {
  std::string msg = name_ + " (" + elf_.filename().string() + " in QEMU): " + what;
  const std::string console = dir_.empty() ? std::string() : tail_of(options_.console_log);
  if (!console.empty()) msg += "\n  QEMU console: " + console;
  throw std::runtime_error(msg);
}

void QemuNode::send(link::Writer& frame) {
  uint8_t buf[link::kMaxEncoded];
  const size_t n = frame.encode(tx_seq_, buf);
  if (n == 0) fail("a frame for the node overflowed its payload");
  ++tx_seq_;
  out_.insert(out_.end(), buf, buf + n);
}

void QemuNode::flush() {
  size_t off = 0;
  while (off < out_.size()) {
    const ssize_t n = ::send(fd_, out_.data() + off, out_.size() - off, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN) {
        pollfd p{fd_, POLLOUT, 0};
        ::poll(&p, 1, 100);
        continue;
      }
      fail(std::string("link write: ") + std::strerror(errno));
    }
    off += static_cast<size_t>(n);
  }
  bytes_sent_ += out_.size();
  out_.clear();
}

bool QemuNode::read_some(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r <= 0) return false;
  uint8_t buf[4096];
  const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
  if (n == 0) {
    int status = 0;
    if (pid_ > 0 && ::waitpid(pid_, &status, 0) == pid_) pid_ = -1;
    fail("the link closed (QEMU exited)");
  }
  if (n < 0) {
    if (errno == EINTR || errno == EAGAIN) return true;
    fail(std::string("link read: ") + std::strerror(errno));
  }
  bytes_received_ += static_cast<uint64_t>(n);
  for (ssize_t i = 0; i < n; ++i) {
    if (decoder_.feed(buf[i])) {
      Frame f;
      f.type = decoder_.type();
      f.payload.assign(decoder_.payload(), decoder_.payload() + decoder_.payload_size());
      pending_.push_back(std::move(f));
    }
  }
  return true;
}

std::vector<Frame> QemuNode::collect_until(link::ToHost type) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.answer_timeout_s);
  size_t scanned = 0;
  for (;;) {
    for (; scanned < pending_.size(); ++scanned) {
      const Frame& f = pending_[scanned];
      if (f.is(link::ToHost::Fault)) {
        fail("the node refused: " + std::string(f.payload.begin(), f.payload.end()));
      }
      if (f.type == static_cast<uint8_t>(type)) {
        std::vector<Frame> out(std::make_move_iterator(pending_.begin()),
                               std::make_move_iterator(pending_.begin() + static_cast<std::ptrdiff_t>(scanned + 1)));
        pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(scanned + 1));
        return out;
      }
    }
    if (!read_some(200) && std::chrono::steady_clock::now() > deadline) {
      fail("no answer within " + std::to_string(options_.answer_timeout_s) + " s");
    }
  }
}

}  // namespace ugv::hostsim::pil
