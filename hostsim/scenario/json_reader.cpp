#include "hostsim/scenario/json_reader.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ugv::hostsim::scenario::json_reader {

std::string number_text(double v) {
  char buf[40];
  if (v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string value_text(const json& j) {
  if (j.is_number()) return number_text(j.get<double>());
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return std::string(j.type_name()) + " " + s;
}

std::string Limits::describe() const {
  if (hi == kInf) return std::string("must be ") + (lo_open ? "> " : ">= ") + number_text(lo);
  if (lo == -kInf) return std::string("must be ") + (hi_open ? "< " : "<= ") + number_text(hi);
  return std::string("must be in ") + (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) +
         (hi_open ? ")" : "]");
}

Reader::Reader(const json& j, std::string path, const std::string& label)
    : j_(j), path_(std::move(path)), label_(label) {
  if (!j.is_object()) fail_here("must be an object, got " + value_text(j));
}

void Reader::fail(std::string_view key, const std::string& message) const {
  throw ScenarioError(label_ + ": " + path_ + "/" + std::string(key) + ": " + message);
}

void Reader::fail_here(const std::string& message) const {
  throw ScenarioError(label_ + ": " + (path_.empty() ? "/" : path_) + ": " + message);
}

bool Reader::has(const char* key) {
  known_.insert(key);
  return j_.contains(key);
}

double Reader::number(const char* key, double def, Limits lim) {
  if (!has(key)) return def;
  return checked_number(key, lim);
}

double Reader::required_number(const char* key, Limits lim) {
  if (!has(key)) fail(key, "is required (a number)");
  return checked_number(key, lim);
}

std::optional<double> Reader::optional_number(const char* key, Limits lim) {
  if (!has(key)) return std::nullopt;
  return checked_number(key, lim);
}

int64_t Reader::integer(const char* key, int64_t def, int64_t lo, int64_t hi) {
  if (!has(key)) return def;
  return checked_integer(key, lo, hi);
}

int64_t Reader::required_integer(const char* key, int64_t lo, int64_t hi) {
  if (!has(key)) fail(key, "is required (a whole number)");
  return checked_integer(key, lo, hi);
}

uint64_t Reader::unsigned_integer(const char* key, uint64_t def) {
  if (!has(key)) return def;
  const json& v = j_.at(key);
  if (v.is_number_unsigned()) return v.get<uint64_t>();
  if (v.is_number_integer()) fail(key, "must be >= 0, got " + value_text(v));
  fail(key, "must be a whole number from 0 to 18446744073709551615, got " + value_text(v));
}

bool Reader::boolean(const char* key, bool def) {
  if (!has(key)) return def;
  const json& v = j_.at(key);
  if (!v.is_boolean()) fail(key, "must be true or false, got " + value_text(v));
  return v.get<bool>();
}

std::string Reader::text(const char* key, const std::string& def) {
  if (!has(key)) return def;
  const json& v = j_.at(key);
  if (!v.is_string()) fail(key, "must be a string, got " + value_text(v));
  return v.get<std::string>();
}

std::string Reader::choice(const char* key, const std::string& def, std::initializer_list<const char*> options) {
  const std::string v = text(key, def);
  for (const char* o : options) {
    if (v == o) return v;
  }
  std::string list;
  for (const char* o : options) list += std::string(list.empty() ? "" : ", ") + "\"" + o + "\"";
  fail(key, "must be one of " + list + ", got \"" + v + "\"");
}

Reader Reader::object(const char* key) {
  static const json kEmpty = json::object();
  return Reader(has(key) ? j_.at(key) : kEmpty, path_ + "/" + key, label_);
}

const json& Reader::array(const char* key) {
  static const json kEmpty = json::array();
  if (!has(key)) return kEmpty;
  const json& v = j_.at(key);
  if (!v.is_array()) fail(key, "must be an array, got " + value_text(v));
  return v;
}

void Reader::moved(const char* key, const std::string& message) {
  if (j_.contains(key)) fail(key, message);
}

void Reader::done() const {
  for (const auto& item : j_.items()) {
    if (known_.count(item.key()) == 0) {
      std::string list;
      for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
      fail(item.key(), "unknown key (known here: " + list + ")");
    }
  }
}

double Reader::checked_number(const char* key, Limits lim) {
  const json& v = j_.at(key);
  if (!v.is_number()) fail(key, "must be a number, got " + value_text(v));
  const double d = v.get<double>();
  if (!lim.contains(d)) fail(key, lim.describe() + ", got " + value_text(v));
  return d;
}

int64_t Reader::checked_integer(const char* key, int64_t lo, int64_t hi) {
  const json& v = j_.at(key);
  if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>())) {
    fail(key, "must be a whole number, got " + value_text(v));
  }
  const double d = v.get<double>();
  if (d < static_cast<double>(lo) || d > static_cast<double>(hi)) {
    fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + value_text(v));
  }
  return v.is_number_integer() ? v.get<int64_t>() : static_cast<int64_t>(d);
}

Reader element(const json& array, size_t i, const Reader& parent, const char* key) {
  return Reader(array.at(i), parent.path() + "/" + key + "/" + std::to_string(i), parent.label());
}

json parse_document(std::string_view text, const std::string& prefix) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw ScenarioError(prefix + ": not valid JSON: " + e.what());
  }
}

}  // namespace ugv::hostsim::scenario::json_reader
