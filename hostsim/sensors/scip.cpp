#include "hostsim/sensors/scip.hpp"

#include <stdexcept>

namespace ugv::hostsim::sensors::scip {

char sum(std::string_view text) {
  unsigned total = 0;
  for (const char c : text) total += static_cast<uint8_t>(c);
  return static_cast<char>((total & 0x3F) + 0x30);
}

namespace {
void check_fits(uint32_t value, int chars) {
  if (chars < 1 || chars > 5 || (chars < 5 && value >= (1u << (6 * chars)))) {
    throw std::invalid_argument("scip: " + std::to_string(value) + " does not fit " + std::to_string(chars) +
                                " characters");
  }
}
}  // namespace

std::string encode(uint32_t value, int chars) {
  std::string out;
  append_encoded(out, value, chars);
  return out;
}

void append_encoded(std::string& out, uint32_t value, int chars) {
  check_fits(value, chars);
  for (int i = chars - 1; i >= 0; --i) out += static_cast<char>(((value >> (6 * i)) & 0x3F) + 0x30);
}

std::string line(std::string_view text) {
  std::string out(text);
  out += sum(text);
  out += '\n';
  return out;
}

std::string data_block(std::string_view encoded) {
  std::string out;
  append_data_block(out, encoded);
  return out;
}

void append_data_block(std::string& out, std::string_view encoded) {
  out.reserve(out.size() + encoded.size() + 2 * (encoded.size() / kBlockChars + 1));
  for (size_t i = 0; i < encoded.size(); i += kBlockChars) {
    const std::string_view text = encoded.substr(i, kBlockChars);
    out += text;
    out += sum(text);
    out += '\n';
  }
}

std::string reply_head(std::string_view echo, std::string_view status) {
  std::string out(echo);
  out += '\n';
  out += line(status);
  return out;
}

}  // namespace ugv::hostsim::sensors::scip
