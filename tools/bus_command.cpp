// ugv bus agree LOG...: do the candump logs the nodes of one bus recorded agree
// frame for frame (tools/bench/bus_agreement.hpp)?
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "tools/bench/bus_agreement.hpp"
#include "tools/command.hpp"

namespace {

constexpr const char* kUsage =
    "usage: ugv bus agree LOG LOG...\n"
    "\n"
    "Checks that the candump logs recorded by the nodes of one bus (ugv node ... --log,\n"
    "ugv plant --log; their first line names the node) agree frame for frame: for\n"
    "each sender and each other log, the frames the sender sent that the other node\n"
    "accepts (its receive filters from the message map; the plant takes every frame)\n"
    "appear there, the same bytes in the same order, none missing while both were\n"
    "recording. Prints one line per pair; exit status 0 if all agree, 1 if any\n"
    "pair does not, 2 for a missing or malformed log.\n";

int run(const std::vector<std::string>& args) {
  if (args.empty() || args[0] != "agree") {
    return ugv::tools::usage_error("bus", args.empty() ? "missing subcommand 'agree'"
                                                       : "unknown subcommand '" + args[0] + "'");
  }
  if (args.size() < 3) return ugv::tools::usage_error("bus", "agree needs two logs or more");
  std::vector<ugv::tools::bench::Recording> logs;
  try {
    for (size_t i = 1; i < args.size(); ++i) logs.push_back(ugv::tools::bench::read_recording(args[i]));
  } catch (const std::exception& e) {
    std::cerr << "ugv bus: " << e.what() << '\n';
    return 2;
  }
  size_t total = 0;
  for (const auto& l : logs) total += l.frames.size();
  const auto pairs = ugv::tools::bench::check_agreement(logs);
  bool all = true;
  for (const auto& p : pairs) {
    std::printf("%-8s -> %-8s %7zu sent, %7zu received, %7zu while both recorded: %s%s\n", p.sender.c_str(),
                p.receiver.c_str(), p.sent, p.received, p.overlap, p.agree ? "agree" : "DIFFER: ",
                p.agree ? "" : p.problem.c_str());
    all = all && p.agree;
  }
  std::printf("%zu logs, %zu frames: %s\n", logs.size(), total,
              pairs.empty() ? "no frame of one node in another's log" : (all ? "all agree" : "they differ"));
  return all && !pairs.empty() ? 0 : 1;
}

}  // namespace

UGV_COMMAND(bus, "bus", "check that the nodes' candump logs agree (ugv bus agree LOG...)", kUsage, &run);
