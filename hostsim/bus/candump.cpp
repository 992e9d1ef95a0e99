#include "hostsim/bus/candump.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <istream>
#include <ostream>

#include "hostsim/bus/can_bus.hpp"

namespace ugv::hostsim::bus {

namespace {

constexpr int64_t kNsPerUs = 1000;
constexpr int64_t kUsPerS = 1'000'000;
// The largest whole second whose nanosecond count, plus 999999 us, fits an int64.
constexpr uint64_t kMaxSeconds = 9'223'372'035ull;

bool is_blank(char c) { return c == ' ' || c == '\t'; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool all_hex(std::string_view s) {
  for (char c : s) {
    if (hex_value(c) < 0) return false;
  }
  return true;
}

std::string quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string open_error(const std::string& what, const std::string& path) {
  return "cannot open candump file '" + path + "' for " + what + ": " + std::strerror(errno);
}

// Splits off the next run of non-blank characters.
std::string_view next_field(std::string_view& rest) {
  size_t i = 0;
  while (i < rest.size() && is_blank(rest[i])) ++i;
  size_t j = i;
  while (j < rest.size() && !is_blank(rest[j])) ++j;
  const std::string_view field = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return field;
}

int64_t parse_timestamp(std::string_view& rest, size_t line_no) {
  const auto fail = [&](const std::string& what) { throw CandumpError(line_no, "bad timestamp: " + what); };
  if (rest.empty() || rest[0] != '(') fail("expected '(' at the start of the line");
  size_t i = 1;
  uint64_t seconds = 0;
  size_t digits = 0;
  while (i < rest.size() && rest[i] >= '0' && rest[i] <= '9') {
    // Past 19 digits the value could overflow; it is out of range long before that.
    if (digits < 19) seconds = seconds * 10 + static_cast<uint64_t>(rest[i] - '0');
    ++digits;
    ++i;
  }
  if (digits == 0) fail("expected the seconds as decimal digits after '('");
  if (i >= rest.size() || rest[i] != '.') fail("expected '.' after the seconds");
  ++i;
  int64_t micros = 0;
  size_t decimals = 0;
  while (i < rest.size() && rest[i] >= '0' && rest[i] <= '9') {
    if (decimals < 6) micros = micros * 10 + (rest[i] - '0');
    ++decimals;
    ++i;
  }
  if (decimals != 6) fail("expected exactly 6 decimals (microseconds), found " + std::to_string(decimals));
  if (i >= rest.size() || rest[i] != ')') fail("expected ')' after the microseconds");
  if (digits > 19 || seconds > kMaxSeconds) fail("seconds out of range");
  rest.remove_prefix(i + 1);
  return (static_cast<int64_t>(seconds) * kUsPerS + micros) * kNsPerUs;
}

can::CanFrame parse_frame(std::string_view text, size_t line_no) {
  const auto fail = [&](const std::string& what) { throw CandumpError(line_no, what); };
  const size_t hash = text.find('#');
  if (hash == std::string_view::npos) fail("missing '#' between id and data in " + quoted(text));
  const std::string_view id_text = text.substr(0, hash);
  std::string_view data_text = text.substr(hash + 1);

  if (id_text.empty()) fail("missing id before '#'");
  if (!all_hex(id_text)) fail("id " + quoted(id_text) + " is not hexadecimal");
  if (id_text.size() == 8) {
    fail("extended (29-bit) id " + std::string(id_text) + " refused: the vehicle uses 11-bit ids only");
  }
  if (id_text.size() != 3) fail("id " + quoted(id_text) + " must be 3 hex digits (an 11-bit id)");
  uint32_t id = 0;
  for (char c : id_text) id = id * 16 + static_cast<uint32_t>(hex_value(c));
  if (id > can::kMaxStandardId) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%03X", static_cast<unsigned>(id));
    fail(std::string("id ") + hex + " out of range (11-bit ids end at 0x7FF)");
  }

  if (!data_text.empty() && data_text[0] == '#') {
    fail("CAN FD frame (\"##\") refused: the vehicle uses classic CAN only");
  }
  if (!data_text.empty() && (data_text[0] == 'R' || data_text[0] == 'r')) {
    fail("remote frame (\"#R\") refused: the vehicle sends data frames only");
  }
  if (!all_hex(data_text)) fail("data " + quoted(data_text) + " is not hexadecimal");
  if (data_text.size() % 2 != 0) {
    fail("odd number of hex digits (" + std::to_string(data_text.size()) + ") in data " + quoted(data_text));
  }
  if (data_text.size() > 2u * can::kMaxDlc) {
    fail("more than 8 data bytes (" + std::to_string(data_text.size() / 2) + ")");
  }

  can::CanFrame f;
  f.id = static_cast<uint16_t>(id);
  f.dlc = static_cast<uint8_t>(data_text.size() / 2);
  for (uint8_t k = 0; k < f.dlc; ++k) {
    f.data[k] = static_cast<uint8_t>(hex_value(data_text[2 * k]) * 16 + hex_value(data_text[2 * k + 1]));
  }
  return f;
}

bool skipped(std::string_view line) {
  size_t i = 0;
  while (i < line.size() && (is_blank(line[i]) || line[i] == '\r')) ++i;
  return i == line.size() || line[i] == '#';
}

}  // namespace

CandumpError::CandumpError(size_t line_no, const std::string& problem)
    : std::runtime_error("candump line " + std::to_string(line_no) + ": " + problem), line_no_(line_no) {}

namespace {

void check_channel(std::string_view channel) {
  if (channel.empty()) throw std::invalid_argument("candump: empty interface name");
  for (char c : channel) {
    if (is_blank(c) || c == '\n' || c == '\r') {
      throw std::invalid_argument("candump: interface name " + quoted(channel) + " holds white space");
    }
  }
}

// The longest line: "(" 10 digits "." 6 digits ") " channel " " 3 digits "#" 16 digits.
constexpr size_t kLineBytesBesidesChannel = 1 + 10 + 1 + 6 + 2 + 1 + 3 + 1 + 16;

constexpr std::array<char, 200> make_decimal_pairs() {
  std::array<char, 200> t{};
  for (int i = 0; i < 100; ++i) {
    t[static_cast<size_t>(2 * i)] = static_cast<char>('0' + i / 10);
    t[static_cast<size_t>(2 * i + 1)] = static_cast<char>('0' + i % 10);
  }
  return t;
}

constexpr std::array<char, 512> make_hex_pairs() {
  constexpr char kHex[] = "0123456789ABCDEF";
  std::array<char, 512> t{};
  for (int i = 0; i < 256; ++i) {
    t[static_cast<size_t>(2 * i)] = kHex[i >> 4];
    t[static_cast<size_t>(2 * i + 1)] = kHex[i & 0xF];
  }
  return t;
}

constexpr auto kDecimalPairs = make_decimal_pairs();
constexpr auto kHexPairs = make_hex_pairs();

}  // namespace

// `seconds` keeps the digits of the last second written: lines come in time
// order, many to a second.
size_t format_candump_into(char* out, int64_t t_ns, std::string_view channel, const can::CanFrame& frame,
                           int64_t epoch_offset_ns, CandumpSeconds& seconds) {
  if (!can::valid(frame)) throw std::invalid_argument("candump: frame is not a valid CAN 2.0A data frame");
  int64_t stamp_ns = 0;
  if (__builtin_add_overflow(epoch_offset_ns, t_ns, &stamp_ns) || stamp_ns < 0) {
    throw std::invalid_argument("candump: timestamp out of range (t " + std::to_string(t_ns) + " ns, offset " +
                                std::to_string(epoch_offset_ns) + " ns)");
  }
  const auto stamp_us = static_cast<uint64_t>(stamp_ns / kNsPerUs);
  // Seconds zero-padded to 10 digits (an int64 of nanoseconds has no more).
  const uint64_t sec = stamp_us / kUsPerS;
  if (sec != seconds.value) {
    seconds.value = sec;
    uint64_t rest = sec;
    for (int i = 9; i >= 0; --i) {
      seconds.digits[i] = static_cast<char>('0' + rest % 10);
      rest /= 10;
    }
  }
  auto usec = static_cast<unsigned>(stamp_us % kUsPerS);
  char* p = out;
  *p++ = '(';
  std::memcpy(p, seconds.digits, 10);
  p += 10;
  *p++ = '.';
  for (int i = 2; i >= 0; --i) {
    std::memcpy(p + 2 * i, &kDecimalPairs[2 * (usec % 100)], 2);
    usec /= 100;
  }
  p += 6;
  *p++ = ')';
  *p++ = ' ';
  std::memcpy(p, channel.data(), channel.size());
  p += channel.size();
  *p++ = ' ';
  *p++ = kHexPairs[2 * ((frame.id >> 8) & 0xF) + 1];
  std::memcpy(p, &kHexPairs[2 * (frame.id & 0xFF)], 2);
  p += 2;
  *p++ = '#';
  for (uint8_t k = 0; k < frame.dlc; ++k) {
    std::memcpy(p, &kHexPairs[2 * frame.data[k]], 2);
    p += 2;
  }
  return static_cast<size_t>(p - out);
}

std::string format_candump_line(int64_t t_ns, std::string_view channel, const can::CanFrame& frame,
                                int64_t epoch_offset_ns) {
  if (!can::valid(frame)) throw std::invalid_argument("candump: frame is not a valid CAN 2.0A data frame");
  check_channel(channel);
  std::string line(kLineBytesBesidesChannel + channel.size(), '\0');
  CandumpSeconds seconds;
  line.resize(format_candump_into(line.data(), t_ns, channel, frame, epoch_offset_ns, seconds));
  return line;
}

CandumpRecord parse_candump_line(std::string_view line, size_t line_no, int64_t epoch_offset_ns) {
  while (!line.empty() && (line.back() == '\r' || is_blank(line.back()))) line.remove_suffix(1);
  if (line.empty()) throw CandumpError(line_no, "empty line");
  std::string_view rest = line;
  CandumpRecord r;
  if (__builtin_sub_overflow(parse_timestamp(rest, line_no), epoch_offset_ns, &r.t_ns)) {
    throw CandumpError(line_no, "bad timestamp: out of range for the epoch offset");
  }
  if (rest.empty()) throw CandumpError(line_no, "missing interface name after the timestamp");
  if (!is_blank(rest[0])) throw CandumpError(line_no, "expected a space after the timestamp");
  const std::string_view channel = next_field(rest);
  if (channel.empty()) throw CandumpError(line_no, "missing interface name after the timestamp");
  const std::string_view frame = next_field(rest);
  if (frame.empty()) throw CandumpError(line_no, "missing frame after the interface name");
  const std::string_view extra = next_field(rest);
  if (!extra.empty()) throw CandumpError(line_no, "unexpected text after the frame: " + quoted(extra));
  r.channel = std::string(channel);
  r.frame = parse_frame(frame, line_no);
  return r;
}

CandumpWriter::CandumpWriter(std::ostream& out, std::string channel, int64_t epoch_offset_ns)
    : out_(&out), where_("stream"), channel_(std::move(channel)), epoch_offset_ns_(epoch_offset_ns) {}

CandumpWriter::CandumpWriter(const std::string& path, std::string channel, int64_t epoch_offset_ns)
    : file_buffer_(new char[kFileBufferBytes]),
      out_(&file_),
      where_(path),
      channel_(std::move(channel)),
      epoch_offset_ns_(epoch_offset_ns) {
  // A run writes some 70 kB a simulated second: fewer, larger writes.
  file_.rdbuf()->pubsetbuf(file_buffer_.get(), kFileBufferBytes);
  file_.open(path, std::ios::out | std::ios::trunc);
  if (!file_.is_open()) throw std::runtime_error(open_error("writing", path));
}

void CandumpWriter::check_channel_once(const can::CanFrame& frame) {
  if (channel_checked_) return;
  if (!can::valid(frame)) throw std::invalid_argument("candump: frame is not a valid CAN 2.0A data frame");
  check_channel(channel_);
  channel_checked_ = true;
}

void CandumpWriter::write(int64_t t_ns, const can::CanFrame& frame) {
  check_channel_once(frame);
  if (line_.size() < kLineBytesBesidesChannel + channel_.size() + 1) {
    line_.resize(kLineBytesBesidesChannel + channel_.size() + 1);
  }
  const size_t n = format_candump_into(line_.data(), t_ns, channel_, frame, epoch_offset_ns_, seconds_);
  line_[n] = '\n';
  out_->write(line_.data(), static_cast<std::streamsize>(n + 1));
  if (!*out_) throw std::runtime_error("candump: writing to " + where_ + " failed");
  ++lines_;
}

void CandumpWriter::write(const CandumpFrame* frames, size_t count) {
  if (count == 0) return;
  check_channel_once(frames[0].frame);
  const size_t longest = kLineBytesBesidesChannel + channel_.size() + 1;
  constexpr size_t kLinesAWrite = 1024;
  line_.resize(std::max(line_.size(), longest * std::min(count, kLinesAWrite)));
  for (size_t done = 0; done < count;) {
    const size_t lines = std::min(count - done, kLinesAWrite);
    char* p = line_.data();
    for (size_t i = done; i < done + lines; ++i) {
      p += format_candump_into(p, frames[i].t_ns, channel_, frames[i].frame, epoch_offset_ns_, seconds_);
      *p++ = '\n';
    }
    out_->write(line_.data(), static_cast<std::streamsize>(p - line_.data()));
    if (!*out_) throw std::runtime_error("candump: writing to " + where_ + " failed");
    lines_ += lines;
    done += lines;
  }
}

void CandumpWriter::write(const Delivered& delivered) { write(delivered.end_ns, delivered.frame); }

void CandumpWriter::flush() {
  out_->flush();
  if (!*out_) throw std::runtime_error("candump: writing to " + where_ + " failed");
}

CandumpReader::CandumpReader(std::istream& in, int64_t epoch_offset_ns)
    : in_(&in), epoch_offset_ns_(epoch_offset_ns) {}

CandumpReader::CandumpReader(const std::string& path, int64_t epoch_offset_ns)
    : file_(path), in_(&file_), epoch_offset_ns_(epoch_offset_ns) {
  if (!file_.is_open()) throw std::runtime_error(open_error("reading", path));
}

std::optional<CandumpRecord> CandumpReader::next() {
  std::string line;
  while (std::getline(*in_, line)) {
    ++line_no_;
    if (skipped(line)) continue;
    return parse_candump_line(line, line_no_, epoch_offset_ns_);
  }
  return std::nullopt;
}

std::vector<CandumpRecord> read_candump(std::istream& in, int64_t epoch_offset_ns) {
  CandumpReader reader(in, epoch_offset_ns);
  std::vector<CandumpRecord> records;
  while (auto r = reader.next()) records.push_back(std::move(*r));
  return records;
}

std::vector<CandumpRecord> read_candump_file(const std::string& path, int64_t epoch_offset_ns) {
  CandumpReader reader(path, epoch_offset_ns);
  std::vector<CandumpRecord> records;
  while (auto r = reader.next()) records.push_back(std::move(*r));
  return records;
}

}  // namespace ugv::hostsim::bus
