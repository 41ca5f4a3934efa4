// Runs one cell of a sweep: the compiled network (`dyson run FILE`, or the simulator built ahead
// of time) as a child process, with the sweep's run
// options, `--set NAME=VALUE` for each grid and its own iteration summary, in DIR/cells/N/
// (removed afterwards unless --keep). A child process, not a thread: a cell that crashes, hangs
// in an allocation or aborts takes nothing else with it, and it dies with the sweep (Linux's
// parent-death signal), so that a killed sweep leaves no orphan running.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/sweep/results_file.hpp"

namespace dyson::cli::sweep {

struct CellCommand {
  // The command that runs the network (argv words before the run options): `dyson run FILE
  // ...`, which compiles it with the JIT (found in its cache), or the simulator's path (--aot).
  std::vector<std::string> program;
  std::vector<std::string> run_arguments;  // the run options as argv words
  std::vector<std::string> grids;          // the grids' parameter names
  std::filesystem::path cells_directory;   // DIR/cells
  bool keep = false;  // keep DIR/cells/N/ (summary, checkpoint --save'd there, output)
  // An iteration learned when it succeeded (--succeed-when given), else when it did not fail.
  bool success_needs_succeeded = false;
  std::vector<std::string> summary_signals;
};

// Runs cell `cell` with `values` (one per grid) and returns its result; nullopt when the run was
// interrupted from outside (SIGKILL, SIGTERM, SIGINT, SIGHUP): that is no result, and the cell
// stays to be run. A cell that cannot be started is a result (status crashed, with the reason).
std::optional<CellResult> run_cell(const CellCommand& command, std::size_t cell,
                                   const std::vector<std::string>& values);

// The parts of a cell's result that its iteration summary CSV gives (iterations, first success,
// falls, simulated seconds, the summary signals' last values). Throws ResultsError for a
// summary that is not one.
void read_iteration_summary(const std::filesystem::path& summary, const CellCommand& command,
                            CellResult& result);

}  // namespace dyson::cli::sweep
