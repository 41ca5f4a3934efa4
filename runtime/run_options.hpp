// The options of a simulation run, defined once for both the generated simulator's command line
// and the `dyson run` subcommand, which forwards them to a built simulator as argv words.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;  // CLI11 is a heavy header; only run_options.cpp and the callers that parse include it
}

namespace dyson::runtime {

struct RunOptions {
  double until = 10.0;               // simulated seconds
  double dt = 1e-3;                  // step and logging interval, seconds
  std::vector<std::string> set;      // "NAME=VALUE" parameter overrides
  std::string trace;                 // CSV output path; empty: no trace, print final values
  std::vector<std::string> signals;  // signals to log; empty: all
  bool list_signals = false;
  bool list_parameters = false;
  bool quiet = false;

  bool operator==(const RunOptions&) const = default;
};

// Adds --until, --dt, --set (repeatable), --trace, --signals (comma-separated, repeatable),
// --list-signals, --list-parameters and --quiet to `app`, bound to `options`.
void add_run_options(CLI::App& app, RunOptions& options);

// Throws RunError unless dt > 0, until >= 0, both finite.
void validate(const RunOptions& options);

// The argv words that make `add_run_options` reproduce `options` exactly (doubles in their
// shortest round-trip form).
std::vector<std::string> to_arguments(const RunOptions& options);

}  // namespace dyson::runtime
