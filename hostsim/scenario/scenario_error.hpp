#pragma once
#include <stdexcept>

namespace ugv::hostsim::scenario {

// A scenario or vehicle file that cannot be read: the message names the file
// and the key's JSON path.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ugv::hostsim::scenario
