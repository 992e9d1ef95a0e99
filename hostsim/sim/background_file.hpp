#pragma once
// A file written by a thread of its own: the run fills one buffer while the
// other goes to the kernel, so that a log of some 70 kB per simulated second
// (can.log) costs the simulation a memcpy per line, not the file system's time.
// Bytes reach the file in the order they were put, whole buffers at a time;
// close() writes the rest and waits for the thread.
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <streambuf>
#include <string>
#include <thread>

namespace ugv::hostsim::sim {

class BackgroundFile final : public std::streambuf {
 public:
  // Creates or truncates the file; throws std::runtime_error naming it.
  explicit BackgroundFile(const std::string& path, size_t buffer_bytes = 64 * 1024);
  BackgroundFile(const BackgroundFile&) = delete;
  BackgroundFile& operator=(const BackgroundFile&) = delete;
  ~BackgroundFile() override;  // closes, errors ignored: call close() to see them

  // Writes what is buffered, stops the thread and closes the file. Throws
  // std::runtime_error naming the file if any write failed. Idempotent.
  void close();

 protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;

 private:
  // Gives the filled buffer to the thread and goes on in the other one; false
  // if a write has failed.
  bool hand_over();
  void write_loop();

  std::string path_;
  int fd_ = -1;
  size_t size_;
  std::unique_ptr<char[]> buffers_[2];
  int current_ = 0;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  const char* job_ = nullptr;  // the buffer being written, under mutex_
  size_t job_bytes_ = 0;
  bool stop_ = false;
  int error_ = 0;  // errno of the first failed write
};

}  // namespace ugv::hostsim::sim
