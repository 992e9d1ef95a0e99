// docs/ugv.dbc must say what machines/can/message_map.hpp says. A small DBC parser
// (the subset the file uses: BU_, BO_, SG_, CM_, BA_DEF_, BA_DEF_DEF_, BA_, VAL_)
// reads the file; every message and signal is compared field by field with the
// table. docs/can.md, the human-readable table, must equal what the table renders to.
// On a mismatch, fresh copies of both are written to the build tree (ugv.dbc,
// can.md) to diff against.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "machines/can/bit_length.hpp"
#include "machines/can/message_map.hpp"

using namespace ugv::can;

namespace {

// ── writing ──────────────────────────────────────────────────────────────────────

// The shortest plain decimal text that reads back as the same double (exponent form
// only for what plain decimals cannot carry in 12 places).
std::string number(double v) {
  char buf[64];
  for (int decimals = 0; decimals <= 12; ++decimals) {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string receivers(uint8_t mask) {
  std::string out;
  for (uint8_t n = 0; n < kNodeCount; ++n) {
    if ((mask & (1u << n)) == 0) continue;
    if (!out.empty()) out += ",";
    out += kNodeNames[n];
  }
  return out.empty() ? "Vector__XXX" : out;
}

const char* node_comment(uint8_t n) {
  static const char* comments[kNodeCount] = {
      "master node: dead reckoning, mapping, guidance, tank control, telemetry",
      "compass node: NMEA HDT/HDG from the compass",
      "gps_lrf node: NMEA GGA/RMC from the GPS, SCIP 2.0 from the Hokuyo URG-04LX",
      "plant: the tracks' H-bridges and encoders on the bus (a bench I/O board, or ugv plant)"};
  return comments[n];
}

std::string render_dbc() {
  std::ostringstream o;
  o << "VERSION \"\"\n\n";
  o << "NS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\n";
  o << "BS_:\n\n";
  o << "BU_:";
  for (uint8_t n = 0; n < kNodeCount; ++n) o << ' ' << kNodeNames[n];
  o << "\n\n";
  for (const Message& m : kMessages) {
    o << "BO_ " << m.id << ' ' << m.name << ": " << int{m.dlc} << ' '
      << kNodeNames[static_cast<uint8_t>(m.sender)] << '\n';
    for (uint8_t i = 0; i < m.signal_count; ++i) {
      const Signal& s = m.signals[i];
      o << " SG_ " << s.name << " : " << int{s.start_bit} << '|' << int{s.length} << '@'
        << (s.order == ByteOrder::intel ? '1' : '0') << (s.is_signed ? '-' : '+') << " ("
        << number(s.scale) << ',' << number(s.offset) << ") [" << number(s.min) << '|'
        << number(s.max) << "] \"" << s.unit << "\" " << receivers(m.receivers) << '\n';
    }
    o << '\n';
  }
  o << "CM_ \"ugvnav vehicle bus: classic CAN 2.0A, 11-bit ids, 500 kbit/s. The same content as "
       "machines/can/message_map.hpp; tests/can/dbc_test.cpp compares them.\";\n";
  for (uint8_t n = 0; n < kNodeCount; ++n) {
    o << "CM_ BU_ " << kNodeNames[n] << " \"" << node_comment(n) << "\";\n";
  }
  for (const Message& m : kMessages) {
    o << "CM_ BO_ " << m.id << " \"" << m.comment << "\";\n";
    for (uint8_t i = 0; i < m.signal_count; ++i) {
      o << "CM_ SG_ " << m.id << ' ' << m.signals[i].name << " \"" << m.signals[i].comment << "\";\n";
    }
  }
  o << "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n";
  o << "BA_DEF_ BO_ \"GenMsgSendType\" ENUM \"Cyclic\",\"Event\";\n";
  o << "BA_DEF_ SG_ \"UgvLimit\" ENUM \"refuse\",\"saturate\",\"wrap\",\"cyclic\";\n";
  o << "BA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n";
  o << "BA_DEF_DEF_ \"GenMsgSendType\" \"Cyclic\";\n";
  o << "BA_DEF_DEF_ \"UgvLimit\" \"refuse\";\n";
  for (const Message& m : kMessages) {
    if (m.period_ms != 0) {
      o << "BA_ \"GenMsgCycleTime\" BO_ " << m.id << ' ' << m.period_ms << ";\n";
    } else {
      o << "BA_ \"GenMsgSendType\" BO_ " << m.id << " 1;\n";
    }
  }
  // What a sender does with a value beyond the signal's range (Limit).
  for (const Message& m : kMessages) {
    for (uint8_t i = 0; i < m.signal_count; ++i) {
      const Signal& s = m.signals[i];
      if (s.limit == Limit::refuse) continue;
      o << "BA_ \"UgvLimit\" SG_ " << m.id << ' ' << s.name << ' ' << int{static_cast<uint8_t>(s.limit)} << ";\n";
    }
  }
  for (const Message& m : kMessages) {
    for (uint8_t i = 0; i < m.signal_count; ++i) {
      const Signal& s = m.signals[i];
      if (s.value_count == 0) continue;
      o << "VAL_ " << m.id << ' ' << s.name;
      for (uint8_t v = 0; v < s.value_count; ++v) o << ' ' << s.values[v].raw << " \"" << s.values[v].name << '"';
      o << " ;\n";
    }
  }
  return o.str();
}

std::string hex_id(uint16_t id) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%03X", id);
  return buf;
}

const char* limit_name(Limit l) {
  switch (l) {
    case Limit::saturate:
      return "saturates";
    case Limit::wrap:
      return "wraps";
    case Limit::cyclic:
      return "modulo one turn";
    default:
      return "refused";
  }
}

std::string render_markdown() {
  std::ostringstream o;
  o << "# CAN message map\n\n";
  o << "The frames of the vehicle bus (classic CAN 2.0A, 11-bit ids, 500 kbit/s). "
       "The source is `machines/can/message_map.hpp`; `docs/ugv.dbc` has the same content "
       "for CAN tools, and `tests/can/dbc_test.cpp` checks both against the table "
       "(this page is rendered from it). Signals are little-endian (Intel); "
       "physical = raw × scale + offset. Lower id wins arbitration. A value beyond a "
       "signal's range is, as the signal says: refused (sent as 0, and the sender's encoder "
       "names the signal), saturated at the limit, wrapped (counters: the low bits) or taken "
       "modulo one turn (angles: 360.00° is sent as 0.00°); `machines/can/codec.hpp` "
       "encodes and decodes every message from the table.\n\n";
  o << "| id | message | sender | period | DLC | bits unstuffed | bits worst case |\n";
  o << "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Message& m : kMessages) {
    o << "| " << hex_id(m.id) << " | " << m.name << " | " << kNodeNames[static_cast<uint8_t>(m.sender)]
      << " | " << (m.period_ms == 0 ? std::string("event") : std::to_string(m.period_ms) + " ms") << " | "
      << int{m.dlc} << " | " << unstuffed_frame_bits(m.dlc) + kIntermissionBits << " | "
      << worst_case_bus_bits(m.dlc) << " |\n";
  }
  o << "\nBits per frame on the bus, the 3-bit intermission included: without stuff bits, "
       "and with the textbook stuffing bound (`machines/can/bit_length.hpp`; the true maximum "
       "for 8 bytes is 133). `tests/can/bus_load_test.cpp` prints the load of the whole bus "
       "counted frame by frame.\n\n";
  o << "Ids follow urgency, lowest first: heartbeats (0x010…, node liveness and clocks), drive "
       "frames (0x040…), compass (0x100), GPS (0x200…), laser scans (0x300…), node status "
       "(0x500…), telemetry (0x600…). The drive frames carry the tracks' control loop between "
       "the master and a plant node — an I/O board with the H-bridges and encoder counters, or "
       "`ugv plant`, the simulated vehicle — on a bench or a vehicle whose tracks are not wired "
       "to the master: they win over every sensor frame, so a stop (zero duties) never waits "
       "behind a laser scan, and the encoder counts that dead reckoning integrates every 10 ms "
       "arrive within one frame time. plant_pwm goes out on every control release (50 Hz), "
       "plant_encoders every 10 ms; each carries a sequence number, so a receiver tells a lost "
       "frame from a repeated one. The master holds the vehicle when no plant_encoders frame "
       "has come for 50 ms; the plant stops the motors when no plant_pwm has come for 100 ms.\n\n";
  o << "Times are the sender's free-running microsecond clock (wraps every 71.6 min); the "
       "receiver relates node clocks through the heartbeats. Counters that a receiver "
       "differences wrap; uptime saturates.\n\n";
  o << "One GPS fix is sent as gps_position, gps_time, gps_status, in that order; gps_time and "
       "gps_status carry the fix's fix_seq, and gps_position pairs with the gps_time that "
       "follows it (a skipped fix_seq means a frame of the fix was lost: discard).\n\n";
  o << "A laser scan is scan_begin, then scan_data frames carrying 12-bit range codes as one "
       "little-endian bit stream (code i in stream bits 12i…12i+11), 7 bytes per frame — the "
       "last frame only as long as needed — and scan_end with the count and the CRC-32 (IEEE "
       "802.3) of the stream. Code c < 2048 is c mm (values below 20 are the sensor's error "
       "codes); c ≥ 2048 is 2048 + 2(c − 2048) mm. A full 682-step scan is 1023 bytes: 147 data "
       "frames. Byte 0 of a data frame holds the low 4 bits of the scan id and of the frame's "
       "index; a receiver drops the whole scan on a gap, a foreign frame, a wrong count or a "
       "bad CRC (`machines/can/scan_codec.hpp`, `scan_receiver.hpp`).\n";
  for (const Message& m : kMessages) {
    o << "\n## " << hex_id(m.id) << " " << m.name << "\n\n" << m.comment << ". Sent by "
      << kNodeNames[static_cast<uint8_t>(m.sender)] << " to "
      << (m.receivers == kToNobody ? std::string("loggers and tools")
                                  : std::regex_replace(receivers(m.receivers), std::regex(","), ", ")) << ", "
      << (m.period_ms == 0 ? std::string("on events") : "every " + std::to_string(m.period_ms) + " ms")
      << ", " << int{m.dlc} << " bytes.\n\n";
    o << "| signal | bits | type | scale | range | beyond range | unit | meaning |\n";
    o << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (uint8_t i = 0; i < m.signal_count; ++i) {
      const Signal& s = m.signals[i];
      o << "| " << s.name << " | " << int{s.start_bit} << "…" << (s.start_bit + s.length - 1) << " | "
        << (s.is_signed ? "int" : "uint") << int{s.length} << " | " << number(s.scale) << " | "
        << (s.min == 0 && s.max == 0 ? std::string("raw") : number(s.min) + " … " + number(s.max)) << " | "
        << limit_name(s.limit) << " | " << s.unit << " | " << s.comment;
      if (s.value_count != 0) {
        o << " (";
        for (uint8_t v = 0; v < s.value_count; ++v) {
          o << (v == 0 ? "" : ", ") << s.values[v].raw << " " << s.values[v].name;
        }
        o << ")";
      }
      o << " |\n";
    }
  }
  return o.str();
}

// ── reading ──────────────────────────────────────────────────────────────────────

struct DbcSignal {
  std::string name;
  int start = -1, length = -1;
  char order = '?', sign = '?';
  double scale = 0, offset = 0, min = 0, max = 0;
  std::string unit, receivers, comment;
  std::vector<std::pair<long long, std::string>> values;
  int limit = 0;  // UgvLimit: 0 refuse (the default)
};
struct DbcMessage {
  long id = -1;
  std::string name, sender, comment;
  int dlc = -1;
  long cycle_ms = 0;
  int send_type = 0;  // 0 cyclic, 1 event
  std::vector<DbcSignal> signals;
  DbcSignal* find(const std::string& n) {
    for (auto& s : signals) {
      if (s.name == n) return &s;
    }
    return nullptr;
  }
};
struct Dbc {
  std::vector<std::string> nodes;
  std::map<long, DbcMessage> messages;
  std::vector<long> order;
  std::vector<std::string> errors;
};

double to_double(const std::string& s, Dbc& dbc) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') dbc.errors.push_back("not a number: " + s);
  return v;
}

// Statements end at a ';' outside quotes; BU_, BO_ and SG_ lines have none, so they
// are read line by line first.
Dbc parse_dbc(const std::string& text) {
  Dbc dbc;
  const std::regex bu(R"(^BU_\s*:(.*)$)");
  const std::regex bo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)");
  const std::regex sg(
      R"(^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,\s]+),([^)\s]+)\)\s*\[([^|\s]+)\|([^\]\s]+)\]\s*\"([^\"]*)\"\s*(\S+)\s*$)");
  std::istringstream lines(text);
  std::string line;
  DbcMessage* current = nullptr;
  std::string statements;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::smatch m;
    if (std::regex_match(line, m, bu)) {
      std::istringstream names(m[1].str());
      std::string n;
      while (names >> n) dbc.nodes.push_back(n);
      current = nullptr;
    } else if (std::regex_match(line, m, bo)) {
      const long id = std::stol(m[1]);
      if (dbc.messages.count(id) != 0) dbc.errors.push_back("duplicate BO_ " + m[1].str());
      DbcMessage& msg = dbc.messages[id];
      msg.id = id;
      msg.name = m[2];
      msg.dlc = std::stoi(m[3]);
      msg.sender = m[4];
      dbc.order.push_back(id);
      current = &msg;
    } else if (line.find("SG_") != std::string::npos && line.rfind("CM_", 0) != 0 && line.rfind("BA_", 0) != 0) {
      if (!std::regex_match(line, m, sg)) {
        dbc.errors.push_back("unreadable SG_ line: " + line);
        continue;
      }
      if (current == nullptr) {
        dbc.errors.push_back("SG_ outside a BO_: " + line);
        continue;
      }
      DbcSignal s;
      s.name = m[1];
      s.start = std::stoi(m[2]);
      s.length = std::stoi(m[3]);
      s.order = m[4].str()[0];
      s.sign = m[5].str()[0];
      s.scale = to_double(m[6], dbc);
      s.offset = to_double(m[7], dbc);
      s.min = to_double(m[8], dbc);
      s.max = to_double(m[9], dbc);
      s.unit = m[10];
      s.receivers = m[11];
      current->signals.push_back(s);
    } else {
      if (line.empty()) current = nullptr;
      statements += line + "\n";
    }
  }
  // Split the rest into ';'-terminated statements.
  std::vector<std::string> stmts;
  std::string cur;
  bool quoted = false;
  for (char c : statements) {
    if (c == '"') quoted = !quoted;
    if (c == ';' && !quoted) {
      stmts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  const std::regex cm_bo(R"(^\s*CM_\s+BO_\s+(\d+)\s+\"([^\"]*)\"\s*$)");
  const std::regex cm_sg(R"(^\s*CM_\s+SG_\s+(\d+)\s+(\w+)\s+\"([^\"]*)\"\s*$)");
  const std::regex ba_cycle(R"(^\s*BA_\s+\"GenMsgCycleTime\"\s+BO_\s+(\d+)\s+(\d+)\s*$)");
  const std::regex ba_send(R"(^\s*BA_\s+\"GenMsgSendType\"\s+BO_\s+(\d+)\s+(\d+)\s*$)");
  const std::regex ba_limit(R"(^\s*BA_\s+\"UgvLimit\"\s+SG_\s+(\d+)\s+(\w+)\s+(\d+)\s*$)");
  const std::regex val(R"(^\s*VAL_\s+(\d+)\s+(\w+)((?:\s+-?\d+\s+\"[^\"]*\")*)\s*$)");
  const std::regex val_item(R"((-?\d+)\s+\"([^\"]*)\")");
  for (const std::string& st : stmts) {
    std::smatch m;
    auto message_of = [&](const std::string& id) -> DbcMessage* {
      auto it = dbc.messages.find(std::stol(id));
      if (it == dbc.messages.end()) {
        dbc.errors.push_back("statement for unknown message " + id + ": " + st);
        return nullptr;
      }
      return &it->second;
    };
    if (std::regex_match(st, m, cm_bo)) {
      if (auto* msg = message_of(m[1])) msg->comment = m[2];
    } else if (std::regex_match(st, m, cm_sg)) {
      if (auto* msg = message_of(m[1])) {
        if (auto* s = msg->find(m[2])) {
          s->comment = m[3];
        } else {
          dbc.errors.push_back("comment for unknown signal: " + st);
        }
      }
    } else if (std::regex_match(st, m, ba_cycle)) {
      if (auto* msg = message_of(m[1])) msg->cycle_ms = std::stol(m[2]);
    } else if (std::regex_match(st, m, ba_send)) {
      if (auto* msg = message_of(m[1])) msg->send_type = std::stoi(m[2]);
    } else if (std::regex_match(st, m, ba_limit)) {
      if (auto* msg = message_of(m[1])) {
        if (auto* s = msg->find(m[2])) {
          s->limit = std::stoi(m[3]);
        } else {
          dbc.errors.push_back("limit of unknown signal: " + st);
        }
      }
    } else if (std::regex_match(st, m, val)) {
      if (auto* msg = message_of(m[1])) {
        if (auto* s = msg->find(m[2])) {
          const std::string items = m[3];
          for (std::sregex_iterator it(items.begin(), items.end(), val_item), e; it != e; ++it) {
            s->values.emplace_back(std::stoll((*it)[1]), (*it)[2]);
          }
        } else {
          dbc.errors.push_back("values for unknown signal: " + st);
        }
      }
    }
  }
  return dbc;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_fresh(const std::string& name, const std::string& text) {
  const std::string path = std::string(UGV_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  ADD_FAILURE() << "a fresh " << name << " rendered from the table is at " << path;
}

// Compares a parsed DBC with the table; one message per difference.
std::vector<std::string> differences(Dbc& dbc) {
  std::vector<std::string> d = dbc.errors;
  std::vector<std::string> nodes(kNodeNames, kNodeNames + kNodeCount);
  if (dbc.nodes != nodes) d.push_back("BU_ differs");
  if (dbc.messages.size() != kMessageCount) {
    d.push_back("message count " + std::to_string(dbc.messages.size()) + " != " + std::to_string(kMessageCount));
  }
  for (size_t i = 0; i < kMessageCount; ++i) {
    const Message& m = kMessages[i];
    const std::string where = std::string(m.name) + ": ";
    auto it = dbc.messages.find(m.id);
    if (it == dbc.messages.end()) {
      d.push_back(where + "missing");
      continue;
    }
    DbcMessage& b = it->second;
    if (i < dbc.order.size() && dbc.order[i] != m.id) d.push_back(where + "out of order");
    if (b.name != m.name) d.push_back(where + "name " + b.name);
    if (b.dlc != m.dlc) d.push_back(where + "dlc");
    if (b.sender != kNodeNames[static_cast<uint8_t>(m.sender)]) d.push_back(where + "sender");
    if (b.comment != m.comment) d.push_back(where + "comment");
    if (b.cycle_ms != m.period_ms) d.push_back(where + "cycle time");
    if (b.send_type != (m.period_ms == 0 ? 1 : 0)) d.push_back(where + "send type");
    if (b.signals.size() != m.signal_count) d.push_back(where + "signal count");
    for (uint8_t k = 0; k < m.signal_count && k < b.signals.size(); ++k) {
      const Signal& s = m.signals[k];
      const DbcSignal& t = b.signals[k];
      const std::string at = where + s.name + ": ";
      if (t.name != s.name) d.push_back(at + "name/order " + t.name);
      if (t.start != s.start_bit) d.push_back(at + "start bit");
      if (t.length != s.length) d.push_back(at + "length");
      if (t.order != (s.order == ByteOrder::intel ? '1' : '0')) d.push_back(at + "byte order");
      if (t.sign != (s.is_signed ? '-' : '+')) d.push_back(at + "signedness");
      if (t.scale != s.scale) d.push_back(at + "scale");
      if (t.offset != s.offset) d.push_back(at + "offset");
      if (t.min != s.min) d.push_back(at + "min");
      if (t.max != s.max) d.push_back(at + "max");
      if (t.unit != s.unit) d.push_back(at + "unit");
      if (t.receivers != receivers(m.receivers)) d.push_back(at + "receivers");
      if (t.comment != s.comment) d.push_back(at + "comment");
      if (t.limit != static_cast<int>(s.limit)) d.push_back(at + "limit");
      if (t.values.size() != s.value_count) {
        d.push_back(at + "value table size");
      } else {
        for (uint8_t v = 0; v < s.value_count; ++v) {
          if (t.values[v].first != s.values[v].raw || t.values[v].second != s.values[v].name) {
            d.push_back(at + "value " + std::to_string(s.values[v].raw));
          }
        }
      }
    }
  }
  return d;
}

}  // namespace

TEST(CanDbc, FileMatchesTheMessageMap) {
  const std::string path = std::string(UGV_SOURCE_DIR) + "/docs/ugv.dbc";
  const std::string text = read_file(path);
  if (text.empty()) {
    ADD_FAILURE() << "cannot read " << path;
    write_fresh("ugv.dbc", render_dbc());
    return;
  }
  Dbc dbc = parse_dbc(text);
  const std::vector<std::string> d = differences(dbc);
  for (const std::string& s : d) ADD_FAILURE() << "docs/ugv.dbc: " << s;
  if (!d.empty()) write_fresh("ugv.dbc", render_dbc());
}

// The parser must see differences, or the test above proves nothing.
TEST(CanDbc, ParserSeesEveryKindOfDifference) {
  const std::string good = render_dbc();
  {
    Dbc dbc = parse_dbc(good);
    EXPECT_TRUE(differences(dbc).empty());
    EXPECT_EQ(dbc.messages.at(id::gps_position).signals.at(0).scale, 1e-7);
  }
  struct Edit {
    const char* from;
    const char* to;
  };
  const Edit edits[] = {
      {" SG_ heading_deg : 0|16@1+ (0.01,0)", " SG_ heading_deg : 1|16@1+ (0.01,0)"},  // start bit
      {" SG_ latitude_deg : 0|31@1- (0.0000001,0)", " SG_ latitude_deg : 0|31@1+ (0.0000001,0)"},  // sign
      {" SG_ latitude_deg : 0|31@1- (0.0000001,0)", " SG_ latitude_deg : 0|31@1- (0.000001,0)"},  // scale
      {"[0|359.99] \"deg\" master", "[0|360] \"deg\" master"},                           // max
      {"BO_ 256 compass_heading: 7 compass", "BO_ 256 compass_heading: 8 compass"},       // dlc
      {"BA_ \"GenMsgCycleTime\" BO_ 256 20;", "BA_ \"GenMsgCycleTime\" BO_ 256 25;"},     // period
      {"4 \"rtk_fixed\"", "4 \"rtk_fix\""},                                               // value name
      {"\"m/s\" master", "\"km/h\" master"},                                              // unit
      {"BA_ \"UgvLimit\" SG_ 16 uptime_s 1;", "BA_ \"UgvLimit\" SG_ 16 uptime_s 2;"},     // limit
  };
  for (const Edit& e : edits) {
    std::string bad = good;
    const size_t at = bad.find(e.from);
    ASSERT_NE(at, std::string::npos) << e.from;
    bad.replace(at, std::string(e.from).size(), e.to);
    Dbc dbc = parse_dbc(bad);
    EXPECT_FALSE(differences(dbc).empty()) << "not seen: " << e.to;
  }
  // A signal removed.
  std::string bad = good;
  const size_t at = bad.find(" SG_ fix_seq : 59|5@1+");
  ASSERT_NE(at, std::string::npos);
  bad.erase(at, bad.find('\n', at) - at + 1);
  Dbc dbc = parse_dbc(bad);
  EXPECT_FALSE(differences(dbc).empty());
}

TEST(CanDbc, MarkdownMatchesTheMessageMap) {
  const std::string path = std::string(UGV_SOURCE_DIR) + "/docs/can.md";
  const std::string expected = render_markdown();
  if (read_file(path) != expected) {
    ADD_FAILURE() << path << " differs from the message map";
    write_fresh("can.md", expected);
  }
}
