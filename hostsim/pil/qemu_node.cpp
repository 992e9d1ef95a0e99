#include "hostsim/pil/qemu_node.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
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
  const std::filesystem::path to_node = dir_ / "pil-to-node", from_node = dir_ / "pil-from-node";
  if (::mkfifo(to_node.c_str(), 0600) != 0 || ::mkfifo(from_node.c_str(), 0600) != 0) {
    fail("cannot create the link's FIFOs in " + dir_.string() + ": " + std::strerror(errno));
  }
  // Opened before QEMU starts, so that neither side waits in open(): the node's
  // input read-write (a FIFO so opened never blocks, and the node's read sees end
  // of file only when this side closes it), its output read-only non-blocking.
  to_fd_ = ::open(to_node.c_str(), O_RDWR | O_CLOEXEC);
  from_fd_ = ::open(from_node.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (to_fd_ < 0 || from_fd_ < 0) fail("cannot open the link's FIFOs: " + std::string(std::strerror(errno)));
  if (options_.console_log.empty()) options_.console_log = dir_ / "console.log";
  const std::filesystem::path elf_abs = std::filesystem::absolute(elf_);
  const std::filesystem::path log_abs = std::filesystem::absolute(options_.console_log);

  std::vector<std::string> args = {options_.qemu,   "-M",       "mps2-an385", "-display", "none",
                                   "-monitor",      "none",     "-serial",    "null",
                                   "-icount",       "shift=0,sleep=off",
                                   "-semihosting-config", "enable=on,target=native",
                                   "-kernel",       elf_abs.string()};
  pid_ = ::fork();
  if (pid_ < 0) fail(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    const int log = ::open(log_abs.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) {
      ::dup2(log, 1);
      ::dup2(log, 2);
    }
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, 0);
    // The image opens the FIFOs by these names, relative to its working folder.
    if (::chdir(dir_.c_str()) != 0) ::_exit(126);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execvp(argv[0], argv.data());
    std::fprintf(stderr, "cannot run %s: %s (Debian package qemu-system-arm)\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  const std::vector<Frame> frames = collect_until(link::ToHost::Hello);
  link::Reader r = frames.back().reader();
  hello_.node = r.u8();
  hello_.slot_count = r.u8();
  hello_.loop_instructions = r.u32();
  hello_.loop_timer_counts = r.u32();
  hello_.instructions_per_count = r.u32();
  wait_s_ = 0;  // the start-up is not the run's
}

QemuNode::~QemuNode() {
  // Closing the node's input ends its blocking read: the image exits by itself.
  if (to_fd_ >= 0) ::close(to_fd_);
  if (from_fd_ >= 0) ::close(from_fd_);
  if (pid_ > 0) {
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      ::usleep(2000);
    }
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
    const ssize_t n = ::write(to_fd_, out_.data() + off, out_.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(std::string("link write: ") + std::strerror(errno));
    }
    off += static_cast<size_t>(n);
  }
  bytes_sent_ += out_.size();
  out_.clear();
}

void QemuNode::check_alive() {
  int status = 0;
  if (pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) {
    pid_ = -1;
    fail("QEMU exited (status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
}

bool QemuNode::read_some(int timeout_ms) {
  // Before the image has opened its end, poll reports nothing (not a hang-up).
  pollfd p{from_fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r <= 0) {
    check_alive();
    return false;
  }
  uint8_t buf[4096];
  const ssize_t n = ::read(from_fd_, buf, sizeof buf);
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
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::duration<double>(options_.answer_timeout_s);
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
        wait_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return out;
      }
    }
    if (!read_some(200) && std::chrono::steady_clock::now() > deadline) {
      fail("no answer within " + std::to_string(options_.answer_timeout_s) + " s");
    }
  }
}

}  // namespace ugv::hostsim::pil
