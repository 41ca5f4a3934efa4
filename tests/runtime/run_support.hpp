// Test support: what `run_command` reports as the user's mistake.
#pragma once

#include <sstream>
#include <string>

#include "runtime/network.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/run_command.hpp"
#include "runtime/simulation/run_options.hpp"

namespace dyson::runtime::testing {

// The RunError message of a run, or "" if it ran without one.
inline std::string run_error_of(Network& network, const simulation::RunOptions& options) {
  std::ostringstream out;
  try {
    simulation::run_command(network, options, out);
  } catch (const RunError& e) {
    return e.what();
  }
  return "";
}

}  // namespace dyson::runtime::testing
