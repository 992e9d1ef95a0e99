#include "hostsim/sensors/nmea_format.hpp"

#include <cmath>
#include <stdexcept>

namespace ugv::hostsim::sensors::nmea {

namespace {

// Days since 1970-01-01 of a civil date, and back (H. Hinnant's algorithms).
int64_t days_from_civil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}

void civil_from_days(int64_t z, int64_t& y, unsigned& m, unsigned& d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  y = static_cast<int64_t>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y += m <= 2;
}

int64_t floor_div(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

int64_t pow10i(int n) {
  int64_t p = 1;
  while (n-- > 0) p *= 10;
  return p;
}

// v in decimal, zero-padded to at least `digits` digits (printf's %0*llu).
void append_digits(std::string& out, uint64_t v, int digits) {
  char buf[24];
  int n = 0;
  do {
    buf[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n < digits && n < static_cast<int>(sizeof buf)) buf[n++] = '0';
  while (n > 0) out += buf[--n];
}

std::string degrees_minutes(double deg_abs, int degree_digits, int minute_decimals) {
  if (minute_decimals < 0 || minute_decimals > 10) throw std::invalid_argument("nmea: minute decimals must be 0..10");
  const int64_t scale = pow10i(minute_decimals);
  const auto units = static_cast<int64_t>(std::llround(deg_abs * 60.0 * static_cast<double>(scale)));
  const int64_t per_degree = 60 * scale;
  const int64_t whole_deg = units / per_degree;
  const int64_t minute_units = units % per_degree;
  std::string out;
  append_digits(out, static_cast<uint64_t>(whole_deg), degree_digits);
  if (minute_decimals == 0) {
    append_digits(out, static_cast<uint64_t>(minute_units), 2);
  } else {
    append_digits(out, static_cast<uint64_t>(minute_units / scale), 2);
    out += '.';
    append_digits(out, static_cast<uint64_t>(minute_units % scale), minute_decimals);
  }
  return out;
}

}  // namespace

uint8_t checksum(std::string_view body) {
  uint8_t x = 0;
  for (const char c : body) x ^= static_cast<uint8_t>(c);
  return x;
}

std::string sentence(std::string_view body) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const uint8_t cs = checksum(body);
  std::string out;
  out.reserve(body.size() + 6);
  out += '$';
  out += body;
  out += '*';
  out += kHex[cs >> 4];
  out += kHex[cs & 0xF];
  out += "\r\n";
  return out;
}

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) throw std::invalid_argument("nmea: cannot format a non-finite number");
  if (decimals < 0 || decimals > 10) throw std::invalid_argument("nmea: decimals must be 0..10");
  // Integer rounding (half away from zero), so no libc's printf rounding or
  // locale enters the stream.
  const int64_t scale = pow10i(decimals);
  const auto units = static_cast<int64_t>(std::llround(value * static_cast<double>(scale)));
  const bool negative = units < 0;
  const int64_t a = negative ? -units : units;
  std::string out;
  if (negative) out += '-';
  if (decimals == 0) {
    append_digits(out, static_cast<uint64_t>(a), 1);
  } else {
    append_digits(out, static_cast<uint64_t>(a / scale), 1);
    out += '.';
    append_digits(out, static_cast<uint64_t>(a % scale), decimals);
  }
  return out;
}

std::string latitude_field(double lat_deg, int minute_decimals) {
  return degrees_minutes(std::abs(lat_deg), 2, minute_decimals);
}
char latitude_hemisphere(double lat_deg) { return lat_deg < 0.0 ? 'S' : 'N'; }
std::string longitude_field(double lon_deg, int minute_decimals) {
  return degrees_minutes(std::abs(lon_deg), 3, minute_decimals);
}
char longitude_hemisphere(double lon_deg) { return lon_deg < 0.0 ? 'W' : 'E'; }

int64_t parse_utc_ms(std::string_view s) {
  const auto bad = [&](const char* what) {
    return std::invalid_argument("UTC time '" + std::string(s) + "': " + what +
                                 " (expected YYYY-MM-DDThh:mm:ss[.fff]Z)");
  };
  const auto digits = [&](size_t pos, size_t n) {
    if (pos + n > s.size()) throw bad("too short");
    int64_t v = 0;
    for (size_t i = pos; i < pos + n; ++i) {
      if (s[i] < '0' || s[i] > '9') throw bad("a digit is expected");
      v = v * 10 + (s[i] - '0');
    }
    return v;
  };
  const auto expect = [&](size_t pos, char c) {
    if (pos >= s.size() || s[pos] != c) throw bad("punctuation is wrong");
  };
  const int64_t y = digits(0, 4);
  expect(4, '-');
  const int64_t mo = digits(5, 2);
  expect(7, '-');
  const int64_t d = digits(8, 2);
  expect(10, 'T');
  const int64_t h = digits(11, 2);
  expect(13, ':');
  const int64_t mi = digits(14, 2);
  expect(16, ':');
  const int64_t sec = digits(17, 2);
  size_t pos = 19;
  int64_t ms = 0;
  if (pos < s.size() && s[pos] == '.') {
    ms = digits(pos + 1, 3);
    pos += 4;
  }
  expect(pos, 'Z');
  if (pos + 1 != s.size()) throw bad("text after 'Z'");
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || sec > 59) throw bad("a field is out of range");
  const int64_t days = days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  int64_t cy;
  unsigned cm, cd;
  civil_from_days(days, cy, cm, cd);
  if (cy != y || cm != mo || cd != d) throw bad("no such date");
  return ((days * 24 + h) * 60 + mi) * 60000 + sec * 1000 + ms;
}

std::string utc_time_field(int64_t unix_ms, int time_decimals) {
  if (time_decimals < 0 || time_decimals > 3) throw std::invalid_argument("nmea: time decimals must be 0..3");
  const int64_t ms_of_day = unix_ms - floor_div(unix_ms, 86'400'000) * 86'400'000;
  // Truncated, as receivers print the epoch's time (a 10 Hz epoch is exact anyway).
  const int64_t h = ms_of_day / 3'600'000, mi = ms_of_day / 60'000 % 60, sec = ms_of_day / 1000 % 60;
  const int64_t frac = ms_of_day % 1000 / pow10i(3 - time_decimals);
  std::string out;
  append_digits(out, static_cast<uint64_t>(h), 2);
  append_digits(out, static_cast<uint64_t>(mi), 2);
  append_digits(out, static_cast<uint64_t>(sec), 2);
  if (time_decimals != 0) {
    out += '.';
    append_digits(out, static_cast<uint64_t>(frac), time_decimals);
  }
  return out;
}

std::string utc_date_field(int64_t unix_ms) {
  int64_t y;
  unsigned m, d;
  civil_from_days(floor_div(unix_ms, 86'400'000), y, m, d);
  std::string out;
  append_digits(out, d, 2);
  append_digits(out, m, 2);
  append_digits(out, static_cast<uint64_t>(((y % 100) + 100) % 100), 2);
  return out;
}

}  // namespace ugv::hostsim::sensors::nmea
