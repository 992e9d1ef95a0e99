#include "tools/bench/node_log.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace ugv::tools::bench {
namespace {
constexpr const char* kPrefix = "# ugv node ";
constexpr const char* kReadNote = "# read at tick ";

// A path as one key=value item: blanks and '%' percent-encoded.
std::string encoded(const std::string& path) {
  std::string out;
  for (const char c : path) {
    if (c == ' ') {
      out += "%20";
    } else if (c == '%') {
      out += "%25";
    } else {
      out += c;
    }
  }
  return out;
}

bool decoded(const std::string& item, std::string& out) {
  out.clear();
  for (size_t i = 0; i < item.size(); ++i) {
    if (item[i] != '%') {
      out += item[i];
    } else if (item.compare(i, 3, "%20") == 0) {
      out += ' ';
      i += 2;
    } else if (item.compare(i, 3, "%25") == 0) {
      out += '%';
      i += 2;
    } else {
      return false;
    }
  }
  return true;
}

std::ofstream& opened(std::ofstream& f, const std::string& path) {
  f.open(path, std::ios::out | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write log " + path + ": " + std::strerror(errno));
  return f;
}
}  // namespace

std::string format_header(const NodeLogHeader& h) {
  char clock[160];
  std::snprintf(clock, sizeof clock, "first_tick=%u epoch_us=%lld time_scale=%.17g tick_us=%u", h.clock.first_tick,
                static_cast<long long>(h.clock.epoch_us), h.clock.time_scale, h.clock.tick_us);
  std::string line = std::string(kPrefix) + h.node + " on " + h.interface + ": " + clock;
  if (!h.vehicle.empty()) line += " vehicle=" + encoded(h.vehicle);
  if (!h.scenario.empty()) line += " scenario=" + h.scenario;
  return line;
}

std::optional<NodeLogHeader> read_header(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read log " + path + ": " + std::strerror(errno));
  std::string line;
  if (!std::getline(f, line) || line.rfind(kPrefix, 0) != 0) return std::nullopt;
  auto bad = [&](const std::string& what) -> std::runtime_error {
    return std::runtime_error(path + ": line 1: malformed node header (" + what + "): " + line);
  };
  NodeLogHeader h;
  std::istringstream in(line.substr(std::strlen(kPrefix)));
  std::string on;
  if (!(in >> h.node >> on >> h.interface) || on != "on" || h.interface.empty() || h.interface.back() != ':') {
    throw bad("expected 'NODE on INTERFACE:'");
  }
  h.interface.pop_back();
  bool have[4] = {false, false, false, false};
  std::string item;
  while (in >> item) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw bad("'" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    char* end = nullptr;
    errno = 0;
    if (key == "first_tick") {
      h.clock.first_tick = static_cast<uint32_t>(std::strtoul(value.c_str(), &end, 10));
      have[0] = true;
    } else if (key == "epoch_us") {
      h.clock.epoch_us = std::strtoll(value.c_str(), &end, 10);
      have[1] = true;
    } else if (key == "time_scale") {
      h.clock.time_scale = std::strtod(value.c_str(), &end);
      have[2] = true;
      if (!(h.clock.time_scale > 0)) throw bad("time_scale must be > 0");
    } else if (key == "tick_us") {
      h.clock.tick_us = static_cast<uint32_t>(std::strtoul(value.c_str(), &end, 10));
      have[3] = true;
      if (h.clock.tick_us == 0) throw bad("tick_us must be > 0");
    } else if (key == "vehicle") {
      if (value.empty() || !decoded(value, h.vehicle)) throw bad("bad value of vehicle");
      continue;
    } else if (key == "scenario") {
      // The rest of the line: a path may hold blanks.
      std::string rest;
      std::getline(in, rest);
      h.scenario = value + rest;
      break;
    } else {
      throw bad("unknown key " + key);
    }
    if (value.empty() || *end != '\0' || errno != 0) throw bad("bad value of " + key);
  }
  if (!(have[0] && have[1] && have[2] && have[3])) throw bad("first_tick, epoch_us, time_scale and tick_us are needed");
  return h;
}

NodeLog::NodeLog(const std::string& path, const NodeLogHeader& header)
    : path_(path), writer_((opened(file_, path) << format_header(header) << '\n', file_), header.interface) {}

void NodeLog::write(const can::CanFrame& frame, int64_t realtime_ns) { writer_.write(realtime_ns, frame); }

void NodeLog::note_read_tick(uint32_t tick) { file_ << kReadNote << tick << '\n'; }

std::vector<NodeLogRecord> read_node_log(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read log " + path + ": " + std::strerror(errno));
  std::vector<NodeLogRecord> out;
  std::optional<uint32_t> read_tick;
  std::string line;
  size_t line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.rfind(kReadNote, 0) == 0) {
      char* end = nullptr;
      const char* digits = line.c_str() + std::strlen(kReadNote);
      const unsigned long tick = std::strtoul(digits, &end, 10);
      if (end == digits || (*end != '\0' && *end != '\r')) {
        throw std::runtime_error(path + ": line " + std::to_string(line_no) + ": bad read note: " + line);
      }
      read_tick = static_cast<uint32_t>(tick);
      continue;
    }
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    hostsim::bus::CandumpRecord r = hostsim::bus::parse_candump_line(line, line_no);
    out.push_back({r.t_ns, r.frame, read_tick});
    read_tick.reset();
  }
  return out;
}

void NodeLog::flush() {
  writer_.flush();
  if (!file_) throw std::runtime_error("cannot write log " + path_);
}

}  // namespace ugv::tools::bench
