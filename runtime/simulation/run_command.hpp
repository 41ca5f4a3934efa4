// What a generated simulator does with its parsed options: bind the parameters, then list the
// signals or parameters, or run and print a summary. `simulator_main.cpp` wraps it in a command
// line; tests call it directly.
#pragma once

#include <iosfwd>

#include "runtime/network.hpp"
#include "runtime/simulation/run_options.hpp"

namespace dyson::runtime::simulation {

// Throws RunError for bad options, parameters or signals, an unwritable trace or a state that
// stops being finite; dyson::dynamics::ModelError for a bad plant model.
void run_command(Network& network, const RunOptions& options, std::ostream& out);

}  // namespace dyson::runtime::simulation
