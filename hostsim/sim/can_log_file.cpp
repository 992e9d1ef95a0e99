#include "hostsim/sim/can_log_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace ugv::hostsim::sim {

CanLogFile::CanLogFile(const std::string& path, std::string channel, size_t chunk_frames)
    : path_(path),
      channel_(std::move(channel)),
      filling_(chunk_frames < 1 ? 1 : chunk_frames),
      writing_(filling_.size()) {
  // A file that cannot be created is named here. Truncating the log an earlier
  // run left (megabytes in the page cache) takes the kernel about a
  // millisecond: the thread does it, opening the file, while the run starts.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) throw std::runtime_error("cannot open candump file '" + path + "' for writing: " + std::strerror(errno));
  ::close(fd);
  thread_ = std::thread(&CanLogFile::write_loop, this);
}

CanLogFile::~CanLogFile() {
  try {
    close();
  } catch (const std::exception&) {
    // Whoever wanted to know called close().
  }
}

void CanLogFile::write_loop() {
  std::string open_error;
  try {
    writer_.emplace(path_, channel_);
  } catch (const std::exception& e) {
    open_error = e.what();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  if (error_.empty()) error_ = std::move(open_error);
  for (;;) {
    cv_.wait(lock, [this] { return job_ != 0 || stop_; });
    if (job_ == 0) break;  // stopped with nothing left
    const size_t n = job_;
    const bool failed = !error_.empty();
    lock.unlock();
    std::string error;
    if (!failed) {
      try {
        writer_->write(writing_.data(), n);
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    lock.lock();
    if (error_.empty()) error_ = std::move(error);
    job_ = 0;
    cv_.notify_all();
  }
  lock.unlock();
  if (!writer_) return;
  try {
    writer_->flush();
  } catch (const std::exception& e) {
    lock.lock();
    if (error_.empty()) error_ = e.what();
  }
}

void CanLogFile::hand_over() {
  if (filled_ == 0) return;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return job_ == 0; });  // writing_ is free again
    if (!error_.empty()) throw std::runtime_error("cannot write " + path_ + ": " + error_);
    std::swap(filling_, writing_);
    job_ = filled_;
  }
  cv_.notify_all();
  filled_ = 0;
}

void CanLogFile::close() {
  if (closed_) return;
  closed_ = true;
  std::string error;
  try {
    hand_over();
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (thread_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  if (error.empty() && !error_.empty()) error = "cannot write " + path_ + ": " + error_;
  if (!error.empty()) throw std::runtime_error(error);
}

}  // namespace ugv::hostsim::sim
