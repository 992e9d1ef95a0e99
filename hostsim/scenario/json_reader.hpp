#pragma once
// The strict reader of the project's JSON files (scenarios, vehicles): every
// key read is remembered and the others are errors; a value of the wrong type
// or out of its range is an error; each error names the file and the key's
// JSON path, e.g.
//   scenario thesis-obstacle-1.json: /obstacles/0/radius_m: must be > 0, got -1
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "hostsim/scenario/scenario_error.hpp"

namespace ugv::hostsim::scenario::json_reader {

using nlohmann::json;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Shortest text that reads back as the same double ("-1", "0.127", "1e-09").
std::string number_text(double v);
// A value for an error message: numbers as number_text, the rest with their type.
std::string value_text(const json& j);

// A closed or open interval; ±inf for no bound.
struct Limits {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;

  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  std::string describe() const;
};
inline Limits closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Limits open_closed(double lo, double hi) { return {lo, hi, true, false}; }
inline Limits closed_open(double lo, double hi) { return {lo, hi, false, true}; }
inline Limits positive(double hi = kInf) { return {0.0, hi, true, false}; }
inline Limits non_negative(double hi = kInf) { return {0.0, hi, false, false}; }
inline Limits any() { return {}; }

// One JSON object being read. `label` leads every error ("scenario t.json").
class Reader {
 public:
  Reader(const json& j, std::string path, const std::string& label);

  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  [[noreturn]] void fail_here(const std::string& message) const;
  const std::string& path() const { return path_; }
  const std::string& label() const { return label_; }
  bool has(const char* key);

  double number(const char* key, double def, Limits lim);
  double required_number(const char* key, Limits lim);
  std::optional<double> optional_number(const char* key, Limits lim);
  int64_t integer(const char* key, int64_t def, int64_t lo, int64_t hi);
  int64_t required_integer(const char* key, int64_t lo, int64_t hi);
  uint64_t unsigned_integer(const char* key, uint64_t def);
  bool boolean(const char* key, bool def);
  std::string text(const char* key, const std::string& def);
  std::string choice(const char* key, const std::string& def, std::initializer_list<const char*> options);
  // A nested object (absent: an empty one, so its defaults apply).
  Reader object(const char* key);
  // A nested array, empty when absent.
  const json& array(const char* key);
  // A key that no longer belongs here: an error (the message says where it went).
  void moved(const char* key, const std::string& message);
  void done() const;

 private:
  double checked_number(const char* key, Limits lim);
  int64_t checked_integer(const char* key, int64_t lo, int64_t hi);

  const json& j_;
  std::string path_;
  const std::string& label_;
  std::set<std::string> known_;
};

Reader element(const json& array, size_t i, const Reader& parent, const char* key);

// The document in `text`; a ScenarioError "<prefix>: not valid JSON: ..." if it is not one.
json parse_document(std::string_view text, const std::string& prefix);

}  // namespace ugv::hostsim::scenario::json_reader
