#include "machines/scip/scip_protocol.hpp"

namespace ugv::scip {

const char* command_name(Command c) {
  switch (c) {
    case Command::None: return "";
    case Command::MD: return "MD";
    case Command::MS: return "MS";
    case Command::GD: return "GD";
    case Command::GS: return "GS";
    case Command::BM: return "BM";
    case Command::QT: return "QT";
    case Command::RS: return "RS";
    case Command::Scip20: return "SCIP2.0";
    case Command::VV: return "VV";
    case Command::PP: return "PP";
    case Command::II: return "II";
    case Command::G: return "G";
    case Command::SS: return "SS";
  }
  return "";
}

uint8_t range_width(Command c) {
  switch (c) {
    case Command::MD:
    case Command::GD: return 3;
    case Command::MS:
    case Command::GS:
    case Command::G: return 2;
    default: return 0;
  }
}

bool status_ok(Command command, Protocol protocol, const Status& status, bool data) {
  if (protocol == Protocol::Scip11) return status.is("0");
  switch (command) {
    case Command::MD:
    case Command::MS: return status.is(data ? "99" : "00");
    // "02": the laser was already on, which is what was asked for.
    case Command::BM: return status.is("00") || status.is("02");
    // "03": the line already runs at that rate, which is what was asked for.
    case Command::SS: return status.is("00") || status.is("03");
    default: return status.is("00");
  }
}

namespace {
// Writes `value` as exactly `digits` decimal digits.
void put_decimal(uint32_t value, uint8_t digits, uint8_t* out) {
  for (uint8_t i = digits; i > 0; --i) {
    out[i - 1] = static_cast<uint8_t>('0' + value % 10);
    value /= 10;
  }
}
}  // namespace

size_t format_request(const ScanRequest& r, uint8_t* out, size_t cap) {
  const bool continuous = r.command == Command::MD || r.command == Command::MS;
  if (!continuous && r.command != Command::GD && r.command != Command::GS) return 0;
  if (r.first_step > r.last_step || r.last_step > kMaxStep || r.cluster > 99) return 0;
  if (r.scan_interval > 9 || r.scans > 99) return 0;
  const size_t n = continuous ? 16 : 13;
  if (cap < n) return 0;
  const char* name = command_name(r.command);
  out[0] = static_cast<uint8_t>(name[0]);
  out[1] = static_cast<uint8_t>(name[1]);
  put_decimal(r.first_step, 4, out + 2);
  put_decimal(r.last_step, 4, out + 6);
  put_decimal(r.cluster, 2, out + 10);
  if (continuous) {
    put_decimal(r.scan_interval, 1, out + 12);
    put_decimal(r.scans, 2, out + 13);
  }
  out[n - 1] = '\n';
  return n;
}

size_t format_command(Command command, uint8_t* out, size_t cap) {
  switch (command) {
    case Command::BM:
    case Command::QT:
    case Command::RS:
    case Command::Scip20:
    case Command::VV:
    case Command::PP:
    case Command::II: break;
    default: return 0;
  }
  const char* name = command_name(command);
  size_t n = 0;
  while (name[n] != '\0') ++n;
  if (cap < n + 1) return 0;
  for (size_t i = 0; i < n; ++i) out[i] = static_cast<uint8_t>(name[i]);
  out[n] = '\n';
  return n + 1;
}

size_t format_bitrate(uint32_t bitrate, uint8_t* out, size_t cap) {
  constexpr size_t n = 9;  // "SS" + 6 digits + LF
  if (!is_bitrate(bitrate) || cap < n) return 0;
  out[0] = 'S';
  out[1] = 'S';
  put_decimal(bitrate, 6, out + 2);
  out[n - 1] = '\n';
  return n;
}

}  // namespace ugv::scip
