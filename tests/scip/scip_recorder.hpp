#pragma once
// Records everything a ScipParser reports, for the host tests.
#include <deque>
#include <string>
#include <vector>

#include "machines/scip/scip_parser.hpp"

namespace scip_test {

struct Recorder {
  // Each with its ranges copied (a Scan's range_mm points into the parser's
  // array, which the next scan overwrites).
  std::vector<ugv::scip::Scan> scans;
  std::deque<std::vector<uint16_t>> ranges;
  std::vector<ugv::scip::Reply> replies;
  std::vector<ugv::scip::Error> errors;
  std::vector<std::string> info;
  // Every event in order, as text (ticks left out: see log_with_ticks).
  std::vector<std::string> log;
  std::vector<std::string> log_with_ticks;

  ugv::scip::Listener listener() {
    ugv::scip::Listener l;
    l.context = this;
    l.scan = [](void* c, const ugv::scip::Scan& s) {
      auto* self = static_cast<Recorder*>(c);
      self->ranges.emplace_back(s.range_mm, s.range_mm + s.count);
      self->scans.push_back(s);
      self->scans.back().range_mm = self->ranges.back().data();
      std::string e = std::string("scan ") + ugv::scip::command_name(s.echo.command) + " " + s.status.code +
                      " t=" + std::to_string(s.timestamp_ms) + " n=" + std::to_string(s.count) +
                      " @" + std::to_string(s.reply_offset);
      for (uint16_t i = 0; i < s.count; ++i) e += " " + std::to_string(s.range_mm[i]);
      self->add(e, s.reply_tick);
    };
    l.reply = [](void* c, const ugv::scip::Reply& r) {
      auto* self = static_cast<Recorder*>(c);
      self->replies.push_back(r);
      self->add(std::string("reply ") + ugv::scip::command_name(r.echo.command) + " " + r.status.code +
                    " info=" + std::to_string(r.info_lines) + " @" + std::to_string(r.reply_offset),
                r.reply_tick);
    };
    l.error = [](void* c, const ugv::scip::Error& e) {
      auto* self = static_cast<Recorder*>(c);
      self->errors.push_back(e);
      self->add(std::string("error ") + ugv::scip::error_kind_name(e.kind) + "/" +
                    ugv::scip::framing_name(e.framing) + " " + ugv::scip::command_name(e.command) + " " +
                    e.status.code + " @" + std::to_string(e.offset),
                0);
    };
    l.info_line = [](void* c, const uint8_t* text, uint8_t n) {
      auto* self = static_cast<Recorder*>(c);
      self->info.emplace_back(reinterpret_cast<const char*>(text), n);
      self->add("info " + self->info.back(), 0);
    };
    return l;
  }

  void add(const std::string& e, uint32_t tick) {
    log.push_back(e);
    log_with_ticks.push_back(e + " tick=" + std::to_string(tick));
  }
};

inline void feed(ugv::scip::ScipParserCore& p, const std::string& bytes) {
  p.feed(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

}  // namespace scip_test
