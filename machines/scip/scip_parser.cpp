#include "machines/scip/scip_parser.hpp"

namespace ugv::scip {

const char* error_kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Sum: return "sum";
    case ErrorKind::Status: return "status";
    case ErrorKind::Framing: return "framing";
  }
  return "?";
}

const char* framing_name(Framing framing) {
  switch (framing) {
    case Framing::None: return "none";
    case Framing::Garbage: return "garbage";
    case Framing::Overlong: return "overlong";
    case Framing::Truncated: return "truncated";
    case Framing::CutOff: return "cut_off";
    case Framing::Status: return "status_line";
    case Framing::Timestamp: return "timestamp";
    case Framing::Block: return "block";
    case Framing::Character: return "character";
    case Framing::Value: return "value";
    case Framing::Count: return "count";
    case Framing::Echo: return "echo";
    case Framing::Trailer: return "trailer";
    case Framing::Info: return "info";
  }
  return "?";
}

namespace {

bool digits(const uint8_t* p, uint8_t n, uint16_t& value) {
  uint16_t v = 0;
  for (uint8_t i = 0; i < n; ++i) {
    if (p[i] < '0' || p[i] > '9') return false;
    v = static_cast<uint16_t>(v * 10 + (p[i] - '0'));
  }
  value = v;
  return true;
}

// What may follow the parameters in an echo: nothing, or ';' and up to 16
// printable string characters.
bool string_part(const uint8_t* p, uint8_t n) {
  if (n == 0) return true;
  if (p[0] != ';' || n - 1 > kMaxStringChars) return false;
  for (uint8_t i = 1; i < n; ++i) {
    if (p[i] < 0x20 || p[i] > 0x7E) return false;
  }
  return true;
}

bool parse_echo(const uint8_t* p, uint8_t n, Echo& e) {
  if (n < 2) return false;
  static constexpr uint8_t kScip20[] = {'S', 'C', 'I', 'P', '2', '.', '0'};
  if (n == sizeof kScip20) {
    bool same = true;
    for (uint8_t i = 0; i < n; ++i) same = same && p[i] == kScip20[i];
    if (same) {
      e = Echo{};
      e.command = Command::Scip20;
      return true;
    }
  }
  uint16_t first = 0, last = 0, cluster = 0, interval = 0, scans = 0;
  if (p[0] == 'G' && p[1] >= '0' && p[1] <= '9') {
    // SCIP 1.1: "G" start(3) end(3) cluster(2), nothing after.
    if (n != 9 || !digits(p + 1, 3, first) || !digits(p + 4, 3, last) || !digits(p + 7, 2, cluster)) {
      return false;
    }
    e = Echo{Command::G, first, last, static_cast<uint8_t>(cluster), 0, 0};
    return true;
  }
  const uint8_t a = p[0], b = p[1];
  Command c = Command::None;
  if (a == 'M' && (b == 'D' || b == 'S')) {
    if (n < 15 || !digits(p + 2, 4, first) || !digits(p + 6, 4, last) || !digits(p + 10, 2, cluster) ||
        !digits(p + 12, 1, interval) || !digits(p + 13, 2, scans) || !string_part(p + 15, n - 15)) {
      return false;
    }
    e = Echo{b == 'D' ? Command::MD : Command::MS, first, last, static_cast<uint8_t>(cluster),
             static_cast<uint8_t>(interval), static_cast<uint8_t>(scans)};
    return true;
  }
  if (a == 'G' && (b == 'D' || b == 'S')) {
    if (n < 12 || !digits(p + 2, 4, first) || !digits(p + 6, 4, last) || !digits(p + 10, 2, cluster) ||
        !string_part(p + 12, n - 12)) {
      return false;
    }
    e = Echo{b == 'D' ? Command::GD : Command::GS, first, last, static_cast<uint8_t>(cluster), 0, 0};
    return true;
  }
  if (a == 'S' && b == 'S') {
    // "SS" and the 6-digit bit rate it asked for; the rate is not kept.
    uint16_t high = 0, low = 0;
    if (n < 8 || !digits(p + 2, 3, high) || !digits(p + 5, 3, low) || !string_part(p + 8, n - 8)) return false;
    e = Echo{};
    e.command = Command::SS;
    return true;
  }
  if (a == 'B' && b == 'M') c = Command::BM;
  if (a == 'Q' && b == 'T') c = Command::QT;
  if (a == 'R' && b == 'S') c = Command::RS;
  if (a == 'V' && b == 'V') c = Command::VV;
  if (a == 'P' && b == 'P') c = Command::PP;
  if (a == 'I' && b == 'I') c = Command::II;
  if (c == Command::None || !string_part(p + 2, n - 2)) return false;
  e = Echo{};
  e.command = c;
  return true;
}

// The whole values of a block. Kept apart from data_line() so that the loop
// gets the registers to itself (on the Cortex-M3 this halves its instructions).
struct Totals {
  uint32_t sum;  // byte sum, for the block's sum character
  uint32_t bad;  // bits above the low 6: a character or a value out of range
  uint16_t* out;
};

__attribute__((noinline)) const uint8_t* decode3(const uint8_t* q, const uint8_t* end, Totals& t) {
  uint32_t sum = t.sum, bad = t.bad;
  uint16_t* out = t.out;
  for (size_t n = static_cast<size_t>(end - q) / 3; n != 0; --n) {
    const uint32_t c0 = q[0], c1 = q[1], c2 = q[2];
    q += 3;
    const uint32_t d0 = c0 - kCharOffset, d1 = c1 - kCharOffset, d2 = c2 - kCharOffset;
    sum += c0 + c1 + c2;
    bad |= (d0 << 2) | d1 | d2;  // d0 ≥ 16: the value needs more than 16 bits
    *out++ = static_cast<uint16_t>((d0 << 12) + (d1 << 6) + d2);
  }
  t = Totals{sum, bad, out};
  return q;
}

__attribute__((noinline)) const uint8_t* decode2(const uint8_t* q, const uint8_t* end, Totals& t) {
  uint32_t sum = t.sum, bad = t.bad;
  uint16_t* out = t.out;
  for (size_t n = static_cast<size_t>(end - q) / 2; n != 0; --n) {
    const uint32_t c0 = q[0], c1 = q[1];
    q += 2;
    const uint32_t d0 = c0 - kCharOffset, d1 = c1 - kCharOffset;
    sum += c0 + c1;
    bad |= d0 | d1;
    *out++ = static_cast<uint16_t>((d0 << 6) + d1);
  }
  t = Totals{sum, bad, out};
  return q;
}

}  // namespace

void ScipParserCore::line_event(uint8_t byte) {
  if (byte == '\n') {
    end_of_line();
  } else if (dropping_) {
    ++dropped_;
  } else if (len_ == 0) {
    // The first byte of a line: its tick dates a reply that starts here.
    line_tick_ = current_release().tick;
    set_capacity();
    line_[len_++] = byte;
  } else {
    overlong();
  }
}

void ScipParserCore::restart_line() {
  line_offset_ += len_ + dropped_;
  len_ = 0;
  dropped_ = 0;
  dropping_ = false;
  cap_ = 0;
}

bool ScipParserCore::unfinished() const {
  switch (state()) {
    case State::Idle: return len_ > 0 || dropping_;
    case State::Resync: return false;  // already reported
    default: return true;
  }
}

uint64_t ScipParserCore::unfinished_offset() const {
  return state() == State::Idle ? line_offset_ : reply_offset_;
}

void ScipParserCore::set_capacity() {
  if (state() == State::Data) {
    cap_ = static_cast<uint8_t>(kMaxBlockChars + (sums_ ? 1 : 0));
  } else {
    cap_ = kLineCapacity;
  }
}

void ScipParserCore::overlong() {
  const uint64_t line_offset = line_offset_;
  dropping_ = true;
  dropped_ = len_ + 1u;
  len_ = 0;
  switch (state()) {
    case State::Idle:
      begin_reply(Echo{}, line_offset);  // garbage belongs to no reply
      report(ErrorKind::Framing, Framing::Overlong, line_offset);
      go(E::garbage);
      break;
    case State::Resync: break;
    case State::Status:
      report(ErrorKind::Framing, Framing::Overlong, line_offset);
      go(E::status_bad);
      break;
    case State::Trailer:
      report(ErrorKind::Framing, Framing::Overlong, line_offset);
      go(E::trailer_bad);
      break;
    case State::Timestamp:
      report(ErrorKind::Framing, Framing::Overlong, line_offset);
      go(E::timestamp_bad);
      break;
    case State::Data:
      report(ErrorKind::Framing, Framing::Overlong, line_offset);
      go(E::data_bad);
      break;
    case State::Info:
      report(ErrorKind::Framing, Framing::Overlong, line_offset);
      go(E::info_bad);
      break;
  }
  cap_ = 0;  // the rest of the line goes to line_event()
}

void ScipParserCore::end_of_line() {
  const uint64_t line_offset = line_offset_;
  line_offset_ += len_ + dropped_ + 1u;
  cap_ = 0;  // the next byte begins a line
  if (dropping_) {
    // The end of an overlong line, already reported.
    dropping_ = false;
    dropped_ = 0;
    len_ = 0;
    return;
  }
  const uint8_t n = len_;
  len_ = 0;  // line_ keeps the bytes until the next one arrives
  switch (state()) {
    case State::Idle: idle_line(n, line_offset); break;
    case State::Resync: resync_line(n, line_offset); break;
    case State::Status: status_line(n, line_offset); break;
    case State::Trailer: trailer_line(n, line_offset); break;
    case State::Timestamp: timestamp_line(n, line_offset); break;
    case State::Data: data_line(n, line_offset); break;
    case State::Info: info_line(n, line_offset); break;
  }
}

bool ScipParserCore::line_is_echo(uint8_t n, bool allow_suffix, Echo& echo, uint8_t& start) const {
  start = 0;
  if (parse_echo(line_, n, echo)) return true;
  if (!allow_suffix) return false;
  // Garbage glued to the front of an echo (noise on the line while the sensor
  // starts a reply): look for the fixed-length echoes at the end of the line.
  // Only those of 7 characters or more, which digits make distinctive.
  static constexpr uint8_t kLengths[] = {15, 12, 9, 7};
  for (uint8_t length : kLengths) {
    if (n > length && parse_echo(line_ + (n - length), length, echo)) {
      start = static_cast<uint8_t>(n - length);
      return true;
    }
  }
  return false;
}

void ScipParserCore::begin_reply(const Echo& echo, uint64_t offset) {
  echo_ = echo;
  protocol_ = Protocol::Scip20;
  status_ = Status{};
  failed_ = false;
  info_lines_ = 0;
  reply_offset_ = offset;
  reply_tick_ = line_tick_;
}

void ScipParserCore::report(ErrorKind kind, Framing framing, uint64_t offset) {
  switch (kind) {
    case ErrorKind::Sum: ++counters_.sum_errors; break;
    case ErrorKind::Status: ++counters_.status_errors; break;
    case ErrorKind::Framing: ++counters_.framing_errors; break;
  }
  if (listener_.error == nullptr) return;
  Error e;
  e.kind = kind;
  e.framing = kind == ErrorKind::Framing ? framing : Framing::None;
  e.command = echo_.command;
  e.protocol = protocol_;
  e.status = status_;
  e.offset = offset;
  listener_.error(listener_.context, e);
}

void ScipParserCore::emit_reply() {
  ++counters_.replies;
  if (listener_.reply == nullptr) return;
  Reply r;
  r.echo = echo_;
  r.protocol = protocol_;
  r.status = status_;
  r.info_lines = info_lines_;
  r.reply_tick = reply_tick_;
  r.reply_offset = reply_offset_;
  listener_.reply(listener_.context, r);
}

void ScipParserCore::cut_by_echo(const Echo& echo, uint64_t offset, E edge) {
  report(ErrorKind::Framing, Framing::CutOff, offset);
  begin_reply(echo, offset);
  go(edge);
}

bool ScipParserCore::try_cut(uint8_t n, uint64_t offset, E edge) {
  Echo echo;
  uint8_t start = 0;
  if (n == 0 || !line_is_echo(n, false, echo, start)) return false;
  cut_by_echo(echo, offset, edge);
  return true;
}

void ScipParserCore::idle_line(uint8_t n, uint64_t offset) {
  if (n == 0) return;  // a stray LF between replies carries nothing
  Echo echo;
  uint8_t start = 0;
  const bool is_echo = line_is_echo(n, true, echo, start);
  if (!is_echo || start > 0) {
    // Garbage belongs to no reply.
    begin_reply(Echo{}, offset);
    report(ErrorKind::Framing, Framing::Garbage, offset);
  }
  if (is_echo) {
    begin_reply(echo, offset + start);
    go(E::echo);
  } else {
    go(E::garbage);
  }
}

void ScipParserCore::resync_line(uint8_t n, uint64_t offset) {
  if (n == 0) {
    go(E::resync_end);
    return;
  }
  Echo echo;
  uint8_t start = 0;
  if (line_is_echo(n, true, echo, start)) {
    begin_reply(echo, offset + start);
    go(E::resync_echo);
  }
  // Anything else is the rest of the broken reply: dropped, reported already.
}

void ScipParserCore::status_line(uint8_t n, uint64_t offset) {
  if (n == 3) {
    if (sum_char(line_, 2) != line_[2]) {
      report(ErrorKind::Sum, Framing::None, offset);
      go(E::status_bad);
      return;
    }
    protocol_ = Protocol::Scip20;
    status_.code[0] = static_cast<char>(line_[0]);
    status_.code[1] = static_cast<char>(line_[1]);
  } else if (n == 1) {
    protocol_ = Protocol::Scip11;
    status_.code[0] = static_cast<char>(line_[0]);
  } else {
    if (try_cut(n, offset, E::status_cut)) return;
    report(ErrorKind::Framing, Framing::Status, offset);
    go(E::status_bad);
    return;
  }
  const Command c = echo_.command;
  const bool v11 = protocol_ == Protocol::Scip11;
  if (c == Command::G && !v11) {
    // "G" is a SCIP 1.1 command; a summed status cannot belong to its reply.
    report(ErrorKind::Framing, Framing::Status, offset);
    go(E::status_bad);
    return;
  }
  if (!v11 && (((c == Command::MD || c == Command::MS) && status_.is("99")) ||
               ((c == Command::GD || c == Command::GS) && status_.is("00")))) {
    if (begin_data(true, offset)) go(E::status_timestamp);
    return;
  }
  if (v11 && (c == Command::G || c == Command::MS) && status_.is("0")) {
    if (begin_data(false, offset)) go(E::status_data);
    return;
  }
  if (!v11 && (c == Command::VV || c == Command::PP || c == Command::II) && status_.is("00")) {
    go(E::status_info);
    return;
  }
  if (!status_ok(c, protocol_, status_, false)) {
    failed_ = true;
    report(ErrorKind::Status, Framing::None, offset);
  }
  go(E::status_only);
}

bool ScipParserCore::begin_data(bool has_timestamp, uint64_t offset) {
  expected_ = returns_for(echo_.first_step, echo_.last_step, echo_.cluster);
  if (expected_ == 0) {
    report(ErrorKind::Framing, Framing::Echo, offset);
    go(E::status_bad);
    return false;
  }
  if (reuse_hook_ != nullptr) reuse_hook_(reuse_context_);
  ++scans_begun_;
  width_ = range_width(echo_.command);
  sums_ = protocol_ == Protocol::Scip20;
  short_block_ = false;
  pending_chars_ = 0;
  pending_value_ = 0;
  scan_.echo = echo_;
  scan_.protocol = protocol_;
  scan_.status = status_;
  scan_.has_timestamp = has_timestamp;
  scan_.timestamp_ms = 0;
  scan_.count = 0;
  return true;
}

void ScipParserCore::timestamp_line(uint8_t n, uint64_t offset) {
  if (n == 5) {
    uint32_t value = 0;
    if (sum_char(line_, 4) != line_[4]) {
      report(ErrorKind::Sum, Framing::None, offset);
      go(E::timestamp_bad);
    } else if (!decode(line_, 4, value)) {
      report(ErrorKind::Framing, Framing::Timestamp, offset);
      go(E::timestamp_bad);
    } else {
      scan_.timestamp_ms = value;
      go(E::timestamp_ok);
    }
    return;
  }
  if (try_cut(n, offset, E::timestamp_cut)) return;
  report(ErrorKind::Framing, n == 0 ? Framing::Truncated : Framing::Timestamp, offset);
  go(E::timestamp_bad);
}

void ScipParserCore::data_line(uint8_t n, uint64_t offset) {
  if (n == 0) {
    if (scan_.count == expected_ && pending_chars_ == 0) {
      scan_.reply_tick = reply_tick_;
      scan_.reply_offset = reply_offset_;
      ++counters_.scans;
      go(E::scan);
      if (listener_.scan != nullptr) listener_.scan(listener_.context, scan_);
    } else {
      report(ErrorKind::Framing, Framing::Truncated, offset);
      go(E::truncated);
    }
    return;
  }
  if (!sums_ && (n & 1u) != 0) {
    // SCIP 1.1 blocks hold whole 2-character values; an odd line is no data
    // (the 1.1 echoes "G…" and "MS…" have odd lengths).
    if (try_cut(n, offset, E::cut_off)) return;
    report(ErrorKind::Framing, Framing::Block, offset);
    go(E::data_bad);
    return;
  }
  if (sums_ && n < 2) {
    report(ErrorKind::Framing, Framing::Block, offset);
    go(E::data_bad);
    return;
  }
  const uint8_t chars = sums_ ? static_cast<uint8_t>(n - 1) : n;
  const uint8_t* const p = line_;
  const uint8_t* const end = p + chars;
  const uint8_t width = width_;
  // Values are written before the block's sum is known (one pass does it all):
  // a block that fails drops the whole scan, so none of them is passed on.
  // Only a block with too many values is not decoded, to stay inside the scan.
  const uint32_t complete = (pending_chars_ + chars) / width;  // values this block finishes
  const bool too_many = scan_.count + complete > expected_;
  uint32_t sum = 0;
  // Any bit above the low 6 marks a problem: c − 0x30 sets one for a character
  // outside 0x30..0x6F; the first of three characters shifted by 2 sets one for
  // a value that does not fit 16 bits. Which of them is sorted out on failure.
  uint32_t bad = 0;
  uint16_t* out = ranges_ + scan_.count;
  uint32_t value = pending_value_;
  uint32_t k = pending_chars_;
  const uint8_t* q = p;
  if (too_many) {
    for (; q < end; ++q) sum += *q;
  } else {
    // A value begun in the previous block.
    for (; k != 0 && k < width && q < end; ++k, ++q) {
      const uint32_t d = static_cast<uint32_t>(*q) - kCharOffset;
      sum += *q;
      bad |= d;
      value = (value << 6) | (d & kCharMask);
    }
    if (k == width) {
      bad |= (value >> 16) << 6;
      *out++ = static_cast<uint16_t>(value);
      value = 0;
      k = 0;
    }
    Totals t{sum, bad, out};
    q = width == 3 ? decode3(q, end, t) : decode2(q, end, t);
    sum = t.sum;
    bad = t.bad;
    out = t.out;
    // The start of a value that continues in the next block.
    for (; q < end; ++q, ++k) {
      const uint32_t d = static_cast<uint32_t>(*q) - kCharOffset;
      sum += *q;
      bad |= d;
      value = (value << 6) | (d & kCharMask);
    }
  }

  if (sums_ && static_cast<uint8_t>((sum & kCharMask) + kCharOffset) != *end) {
    if (try_cut(n, offset, E::cut_off)) return;
    report(ErrorKind::Sum, Framing::None, offset);
    go(E::bad_sum);
    return;
  }
  Framing problem = Framing::None;
  if (short_block_) {
    problem = Framing::Block;  // only the last block may be shorter than 64
  } else if (too_many) {
    problem = Framing::Count;
  } else if ((bad & ~static_cast<uint32_t>(kCharMask)) != 0) {
    problem = Framing::Value;
    for (const uint8_t* c = p; c < end; ++c) {
      if (static_cast<uint32_t>(*c) - kCharOffset > kCharMask) problem = Framing::Character;
    }
  }
  if (problem != Framing::None) {
    report(ErrorKind::Framing, problem, offset);
    go(E::data_bad);
    return;
  }
  scan_.count = static_cast<uint16_t>(out - ranges_);
  pending_value_ = value;
  pending_chars_ = static_cast<uint8_t>(k);
  if (chars < kMaxBlockChars) short_block_ = true;
}

void ScipParserCore::info_line(uint8_t n, uint64_t offset) {
  if (n == 0) {
    emit_reply();
    go(E::info_end);
    return;
  }
  if (n >= 2 && line_[n - 2] == ';') {
    if (sum_char(line_, n - 2u) == line_[n - 1]) {
      ++info_lines_;
      if (listener_.info_line != nullptr) {
        listener_.info_line(listener_.context, line_, static_cast<uint8_t>(n - 2));
      }
      return;
    }
    report(ErrorKind::Sum, Framing::None, offset);
    go(E::info_bad);
    return;
  }
  if (try_cut(n, offset, E::info_cut)) return;
  report(ErrorKind::Framing, Framing::Info, offset);
  go(E::info_bad);
}

void ScipParserCore::trailer_line(uint8_t n, uint64_t offset) {
  if (n == 0) {
    if (!failed_) emit_reply();
    go(E::reply_end);
    return;
  }
  if (try_cut(n, offset, E::trailer_cut)) return;
  report(ErrorKind::Framing, Framing::Trailer, offset);
  go(E::trailer_bad);
}

}  // namespace ugv::scip

UGV_REGISTER_MACHINE(ugv::scip::ScipParserCore);
