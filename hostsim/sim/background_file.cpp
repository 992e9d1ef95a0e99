#include "hostsim/sim/background_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ugv::hostsim::sim {

BackgroundFile::BackgroundFile(const std::string& path, size_t buffer_bytes)
    : path_(path), size_(buffer_bytes < 1 ? 1 : buffer_bytes) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  for (auto& b : buffers_) b.reset(new char[size_]);
  setp(buffers_[0].get(), buffers_[0].get() + size_);
}

BackgroundFile::~BackgroundFile() {
  try {
    close();
  } catch (const std::exception&) {
    // Whoever wanted to know called close().
  }
}

void BackgroundFile::write_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return job_ != nullptr || stop_; });
    if (job_ == nullptr) return;  // stopped with nothing left
    const char* p = job_;
    size_t left = job_bytes_;
    int error = error_;
    lock.unlock();
    while (left > 0 && error == 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        error = errno;
        break;
      }
      p += n;
      left -= static_cast<size_t>(n);
    }
    lock.lock();
    error_ = error;
    job_ = nullptr;
    cv_.notify_all();
  }
}

bool BackgroundFile::hand_over() {
  const size_t bytes = static_cast<size_t>(pptr() - pbase());
  if (bytes == 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_ == 0;
  }
  if (!thread_.joinable()) thread_ = std::thread(&BackgroundFile::write_loop, this);
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return job_ == nullptr; });  // the other buffer is free again
    if (error_ != 0) return false;
    job_ = pbase();
    job_bytes_ = bytes;
  }
  cv_.notify_all();
  current_ = 1 - current_;
  setp(buffers_[current_].get(), buffers_[current_].get() + size_);
  return true;
}

BackgroundFile::int_type BackgroundFile::overflow(int_type c) {
  if (fd_ < 0 || !hand_over()) return traits_type::eof();
  if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
  *pptr() = traits_type::to_char_type(c);
  pbump(1);
  return c;
}

std::streamsize BackgroundFile::xsputn(const char* s, std::streamsize n) {
  std::streamsize done = 0;
  while (done < n) {
    if (pptr() == epptr() && (fd_ < 0 || !hand_over())) break;
    const std::streamsize room = epptr() - pptr();
    const std::streamsize k = n - done < room ? n - done : room;
    std::memcpy(pptr(), s + done, static_cast<size_t>(k));
    pbump(static_cast<int>(k));
    done += k;
  }
  return done;
}

void BackgroundFile::close() {
  if (fd_ < 0) return;
  hand_over();
  if (thread_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  const int error = error_;
  const int closed = ::close(fd_);
  fd_ = -1;
  setp(nullptr, nullptr);
  if (error != 0) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(error));
  if (closed != 0) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
}

}  // namespace ugv::hostsim::sim
