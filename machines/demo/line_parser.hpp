#pragma once
// LineParser: event-fed, one byte per evaluation. Reads "$SET,<n>\n" lines of a
// tiny command protocol and publishes the set point.
//
//            '$'                      '\n' (valid "SET,<n>")
//   ┌──────┐ start  ┌────────┐ line   ┌──────┐
//   │ Idle │──────▶│ InLine │───────▶│ Idle │
//   └──────┘        └────────┘        └──────┘
//      ▲             │  ▲  │ '$' restart (self)
//      │   resync    │  └──┘
//      │   '\n'      │ > kMaxLine chars: overflow
//   ┌─────────┐◀─────┘         (also '\n' on a line that does not parse: reject)
//   │ Discard │
//   └─────────┘
#include <cstdint>

#include "runtime/machine.hpp"
#include "runtime/port.hpp"

namespace ugv::demo {

class LineParser;

enum class LineState : uint8_t { Idle, InLine, Discard };
enum class LineEdge : uint8_t { start, restart, line, reject, overflow, resync };

class LineParser final : public rt::EventMachine<LineParser, LineState, LineEdge, uint8_t> {
 public:
  using State = LineState;
  using E = LineEdge;
  static constexpr const char* kName = "demo.line_parser";
  static constexpr const char* kStateNames[] = {"Idle", "InLine", "Discard"};
  static constexpr rt::Edge<State, E> kTable[] = {
      {E::start, State::Idle, State::InLine, "start"},
      {E::restart, State::InLine, State::InLine, "restart"},
      {E::line, State::InLine, State::Idle, "line"},
      {E::reject, State::InLine, State::Idle, "reject"},
      {E::overflow, State::InLine, State::Discard, "overflow"},
      {E::resync, State::Discard, State::Idle, "resync"},
  };
  static constexpr uint8_t kMaxLine = 16;

  explicit LineParser(const char* instance_name = nullptr)
      : EventMachine(instance_name, State::Idle) {}

  rt::Out<int32_t> setpoint_out;

  void on_item(uint8_t byte);

  // The last accepted set point and how many lines were accepted / refused.
  int32_t setpoint() const { return setpoint_; }
  uint32_t lines() const { return lines_; }
  uint32_t rejected() const { return rejected_; }

 private:
  bool parse_line();

  char line_[kMaxLine];
  uint8_t length_ = 0;
  int32_t setpoint_ = 0;
  uint32_t lines_ = 0;
  uint32_t rejected_ = 0;
};

}  // namespace ugv::demo
