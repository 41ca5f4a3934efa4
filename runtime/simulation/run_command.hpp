// What a generated simulator does with its parsed options: bind the parameters, then list the
// signals or parameters, or run and print a summary. `simulator_main.cpp` wraps it in a command
// line; tests call it directly.
#pragma once

#include <iosfwd>

#include "runtime/network.hpp"
#include "runtime/simulation/run_options.hpp"

namespace dyson::runtime::simulation {

// Throws RunError for bad options, parameters or signals, an unwritable trace or a state that
// stops being finite, RunStopped for a run stopped by SIGINT or SIGTERM (stop_request.hpp);
// dyson::dynamics::ModelError for a bad plant model. A run that stops on an error or a signal
// keeps its trace (committed, up to the last good step) and its recording, and the message ends
// with where they are ("; trace up to t = 3.48 s kept in '/abs/trace.csv'"); the summary and
// the checkpoint stand as of the last completed iteration (training/training_run.hpp).
void run_command(Network& network, const RunOptions& options, std::ostream& out);

}  // namespace dyson::runtime::simulation
