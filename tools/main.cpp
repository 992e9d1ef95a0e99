#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "tools/command.hpp"

namespace ugv::tools {
namespace {
std::vector<Command>& registry() {
  static std::vector<Command> list;
  return list;
}
}  // namespace

CommandRegistration::CommandRegistration(const Command& command) {
  registry().push_back(command);
  std::sort(registry().begin(), registry().end(),
            [](const Command& a, const Command& b) { return std::strcmp(a.name, b.name) < 0; });
}

const std::vector<Command>& commands() { return registry(); }

int usage_error(const char* command, const std::string& reason) {
  std::cerr << "ugv " << command << ": " << reason << " (see: ugv " << command << " --help)\n";
  return 2;
}

bool parse_seed(const std::string& v, uint64_t& seed) {
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || v[0] == '-') return false;
  seed = n;
  return true;
}

bool parse_seconds(const std::string& v, double& seconds) {
  char* end = nullptr;
  const double t = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(t > 0)) return false;
  seconds = t;
  return true;
}

bool wants_help(const std::vector<std::string>& args) {
  return std::any_of(args.begin(), args.end(),
                     [](const std::string& a) { return a == "-h" || a == "--help"; });
}

}  // namespace ugv::tools

namespace {
void print_help() {
  std::cout << "ugv — navigation software of a tracked ground vehicle\n\n"
               "usage: ugv <command> [options]     (ugv <command> --help for details)\n\n"
               "commands:\n";
  for (const auto& c : ugv::tools::commands()) {
    std::cout << "  " << c.name << std::string(c.name[0] != '\0' && std::strlen(c.name) < 10 ? 10 - std::strlen(c.name) : 1, ' ')
              << c.summary << '\n';
  }
  std::cout << "  test      build every preset and run the whole test suite (./ugv test)\n";
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "--help") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    print_help();
    return argc < 2 ? 2 : 0;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : ugv::tools::commands()) {
    if (std::strcmp(c.name, argv[1]) != 0) continue;
    if (ugv::tools::wants_help(args)) {
      std::cout << c.usage;
      return 0;
    }
    return c.run(args);
  }
  std::cerr << "ugv: unknown command '" << argv[1] << "' (see: ugv --help)\n";
  return 2;
}
