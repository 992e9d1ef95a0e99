#pragma once
// SCIP 2.0 framing (Hokuyo URG series), the pieces the simulated URG-04LX
// builds its replies from.
//
// Sum character of a line: the low 6 bits of the sum of the line's bytes, plus
// 0x30. Encoding: a value split into 6-bit groups, most significant first,
// each plus 0x30 (2 characters hold 0..4095, 3 hold 0..262143, 4 hold 24 bits).
//
// Worked example. The status line "00": 0x30 + 0x30 = 0x60, low 6 bits 0x20,
// + 0x30 = 0x50 'P', so the line is sent as "00P\n". A range of 2000 mm in
// 3-character encoding: 2000 = 0b000000'011111'010000 → 0x00, 0x1F, 0x10 → +0x30
// → "0O@"; as the only data of a block its line is "0O@" + sum + LF, the sum
// being (0x30 + 0x4F + 0x40 = 0xBF) & 0x3F = 0x3F, + 0x30 = 0x6F 'o': "0O@o\n".
#include <cstdint>
#include <string>
#include <string_view>

namespace ugv::hostsim::sensors::scip {

inline constexpr size_t kBlockChars = 64;  // data characters per line before its sum

char sum(std::string_view line);
// value must fit in 6 · chars bits (std::invalid_argument otherwise).
std::string encode(uint32_t value, int chars);
// The same, appended to out.
void append_encoded(std::string& out, uint32_t value, int chars);
// "<text><sum>\n"
std::string line(std::string_view text);
// Splits encoded data into lines of 64 characters (the last may be shorter),
// each followed by its sum and LF. Empty data gives no lines.
std::string data_block(std::string_view encoded);
void append_data_block(std::string& out, std::string_view encoded);
// "<echo>\n<status><sum>\n" — the head of every SCIP 2.0 reply. Replies that
// carry nothing more end with one more LF (the empty line).
std::string reply_head(std::string_view echo, std::string_view status);

}  // namespace ugv::hostsim::sensors::scip
