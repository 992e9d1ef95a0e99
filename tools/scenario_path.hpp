#pragma once
// Where scenario names are looked up: UGV_SCENARIOS, else ./scenarios, else
// the source tree's scenarios/ (the `ugv` binary knows where it was built from).
#include <cstdlib>
#include <filesystem>

namespace ugv::tools {

inline std::filesystem::path scenarios_dir() {
  if (const char* env = std::getenv("UGV_SCENARIOS")) return env;
  if (std::filesystem::is_directory("scenarios")) return "scenarios";
  return std::filesystem::path(UGV_SOURCE_DIR) / "scenarios";
}

}  // namespace ugv::tools
