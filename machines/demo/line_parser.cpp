#include "machines/demo/line_parser.hpp"

namespace ugv::demo {

void LineParser::on_item(uint8_t byte) {
  switch (state()) {
    case State::Idle:
      if (byte == '$') {
        length_ = 0;
        go(E::start);
      }
      break;
    case State::InLine:
      if (byte == '$') {
        length_ = 0;
        go(E::restart);
      } else if (byte == '\n') {
        if (parse_line()) {
          ++lines_;
          setpoint_out.write(current_release().tick, setpoint_);
          go(E::line);
        } else {
          ++rejected_;
          go(E::reject);
        }
      } else if (length_ == kMaxLine) {
        ++rejected_;
        go(E::overflow);
      } else {
        line_[length_++] = static_cast<char>(byte);
      }
      break;
    case State::Discard:
      if (byte == '\n') go(E::resync);
      break;
  }
}

bool LineParser::parse_line() {
  static constexpr char kPrefix[] = "SET,";
  if (length_ <= 4) return false;
  for (uint8_t i = 0; i < 4; ++i) {
    if (line_[i] != kPrefix[i]) return false;
  }
  int32_t value = 0;
  for (uint8_t i = 4; i < length_; ++i) {
    if (line_[i] < '0' || line_[i] > '9' || value > 100000) return false;
    value = value * 10 + (line_[i] - '0');
  }
  setpoint_ = value;
  return true;
}

}  // namespace ugv::demo

UGV_REGISTER_MACHINE(ugv::demo::LineParser);
