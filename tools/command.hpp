#pragma once
// Subcommands of the `ugv` program. Each lives in tools/<name>_command.cpp and
// registers itself; `ugv --help` lists them, `ugv <name> --help` explains one.
// Exit status: 0 success, 1 the work failed, 2 bad arguments (one-line reason).
#include <cstdint>
#include <string>
#include <vector>

namespace ugv::tools {

struct Command {
  const char* name;
  const char* summary;  // one line for `ugv --help`
  const char* usage;    // full help text for `ugv <name> --help`
  int (*run)(const std::vector<std::string>& args);  // args after the subcommand name
};

class CommandRegistration {
 public:
  explicit CommandRegistration(const Command& command);
};

const std::vector<Command>& commands();

// Prints "ugv <name>: <reason>" and a pointer to --help on stderr; returns 2.
int usage_error(const char* command, const std::string& reason);
// A --seed value: a non-negative decimal integer.
bool parse_seed(const std::string& v, uint64_t& seed);
// A --time-limit value: seconds, a positive number.
bool parse_seconds(const std::string& v, double& seconds);
// True if args ask for help (-h / --help anywhere).
bool wants_help(const std::vector<std::string>& args);

}  // namespace ugv::tools

#define UGV_COMMAND(id, ...) \
  static const ::ugv::tools::CommandRegistration ugv_command_##id{::ugv::tools::Command{__VA_ARGS__}}
