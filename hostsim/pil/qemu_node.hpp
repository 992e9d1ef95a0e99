#pragma once
// One node's PIL firmware image running in its own `qemu-system-arm -M
// mps2-an385`. The PIL link is a pair of FIFOs in a temporary folder that is
// QEMU's working folder: the image reads pil-to-node and writes pil-from-node by
// semihosting, a whole buffer per trap (boards/qemu_mps2_an385/pil_board.cpp).
// Instruction counted (-icount shift=0: one instruction per
// nanosecond of virtual time), idle skipped, so what the node computes and the
// instructions its slots take are the same on every run.
//
// Lockstep: send() buffers frames; flush() writes them; collect_until() reads
// frames until one of a given type, returning every frame on the way. A node that
// does not answer within the timeout, exits, or sends Fault is an error naming
// the node and its image (std::runtime_error).
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "boards/pil/link.hpp"

namespace ugv::hostsim::pil {

struct QemuOptions {
  std::string qemu = "qemu-system-arm";
  double answer_timeout_s = 60.0;  // wall seconds to wait for one answer
  std::filesystem::path console_log;  // QEMU's stdout/stderr (semihosting console); empty: discarded
};

struct Frame {
  uint8_t type = 0;
  std::vector<uint8_t> payload;
  boards::pil::Reader reader() const { return boards::pil::Reader(payload.data(), payload.size()); }
  bool is(boards::pil::ToHost t) const { return type == static_cast<uint8_t>(t); }
};

struct Hello {
  uint8_t node = 0;
  uint8_t slot_count = 0;
  uint32_t loop_instructions = 0;     // the calibration loop's known length
  uint32_t loop_timer_counts = 0;     // what the board's timer measured for it
  uint32_t instructions_per_count = 0;
  // Measured instructions / known instructions (1 within the timer's resolution
  // when QEMU runs at -icount shift=0).
  double clock_ratio() const {
    return loop_instructions == 0 ? 0.0
                                  : static_cast<double>(loop_timer_counts) * instructions_per_count / loop_instructions;
  }
};

class QemuNode {
 public:
  // Starts QEMU with `elf` and waits for the image's Hello. Throws if the image
  // is missing, QEMU cannot start, or the image does not answer.
  QemuNode(std::string name, const std::filesystem::path& elf, const QemuOptions& options = {});
  ~QemuNode();
  QemuNode(const QemuNode&) = delete;
  QemuNode& operator=(const QemuNode&) = delete;

  const std::string& name() const { return name_; }
  const Hello& hello() const { return hello_; }

  void send(boards::pil::Writer& frame);
  void flush();
  // Frames up to and including the first of `type`.
  std::vector<Frame> collect_until(boards::pil::ToHost type);

  const boards::pil::LinkStats& link_stats() const { return decoder_.stats(); }
  uint64_t bytes_sent() const { return bytes_sent_; }
  uint64_t bytes_received() const { return bytes_received_; }
  // Wall seconds spent waiting for the node's answers (collect_until).
  double wait_s() const { return wait_s_; }

 private:
  [[noreturn]] void fail(const std::string& what);
  bool read_some(int timeout_ms);
  void check_alive();

  std::string name_;
  std::filesystem::path elf_;
  QemuOptions options_;
  std::filesystem::path dir_;
  pid_t pid_ = -1;
  int to_fd_ = -1, from_fd_ = -1;
  uint8_t tx_seq_ = 0;
  std::vector<uint8_t> out_;
  std::vector<Frame> pending_;
  boards::pil::Decoder decoder_;
  Hello hello_;
  uint64_t bytes_sent_ = 0, bytes_received_ = 0;
  double wait_s_ = 0;
};

}  // namespace ugv::hostsim::pil
