// `dyson diff A.csv B.csv [--signals a,b] [--abs X] [--rel Y] [--time T]`: compares two traces
// of Dyson's CSV format, A the reference, with the tube of trace_compare/tube.hpp (csv-compare's):
// each signal of B must lie, at each of B's instants, inside the tube of half-width T in time
// and half-height X + Y * |value| around A. Prints one line per signal (the largest difference,
// or the first instant outside the tube and by how much) and a note for each column only one
// file has. Traces of training runs (an `iteration` column) are compared iteration by iteration.
// Exit status 0 when every signal is inside, 1 when any is outside (or NaN), 2 on an error: a
// file that cannot be read or is not a trace, no common signal, a --signals name missing in a
// file, a bad option, an instant of B outside A's time range.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace dyson::cli {

struct DiffCommandOptions {
  std::string reference;             // A
  std::string tested;                // B
  std::vector<std::string> signals;  // empty: every signal both files have
  double abs = 0.0;
  double rel = 0.0;
  double time = 0.0;
};

// Registers the `diff` subcommand on `app`, writing its arguments into `options`; returns it so
// that main() can test ->parsed() and call run_diff_command().
CLI::App* add_diff_command(CLI::App& app, DiffCommandOptions& options);

// Runs the command: the report on `out`, errors on `err`. Returns the exit status (0, 1 or 2).
int run_diff_command(const DiffCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dyson::cli
