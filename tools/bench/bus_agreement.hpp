#pragma once
// Do the logs that the nodes of one bus recorded (ugv node … --log, ugv plant
// --log) tell the same story? For each sender A and each other log B: the
// frames A sent that B's filters accept (the message map's receivers; the
// plant takes every frame) must be, in B's log, the same frames in the same
// order with none missing — a contiguous run of A's, covering the time both
// were recording. The sender of a frame is the message map's sender of its id.
#include <cstdint>
#include <string>
#include <vector>

#include "machines/can/can_frame.hpp"

namespace ugv::tools::bench {

struct Recording {
  std::string path;
  std::string node;  // from the log's header
  std::vector<int64_t> t_ns;
  std::vector<can::CanFrame> frames;
};

// Reads a node log; throws std::runtime_error naming the file when it has no
// node header or a malformed line.
Recording read_recording(const std::string& path);

struct PairAgreement {
  std::string sender, receiver;
  size_t sent = 0;      // frames the sender sent that the receiver accepts
  size_t received = 0;  // frames of that sender in the receiver's log
  size_t overlap = 0;   // of the sent ones, those sent while both were recording
  bool agree = false;
  std::string problem;  // why not
};

std::vector<PairAgreement> check_agreement(const std::vector<Recording>& logs);

}  // namespace ugv::tools::bench
