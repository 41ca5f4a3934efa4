// `dyson sweep`: one training run per cell of the grids' product, on this machine's cores and,
// under mpirun or srun, on every rank; results in DIR/sweep.csv (results_file.hpp), a success
// table on stdout and in DIR/table.csv and DIR/table.png (success_table.hpp). DIR/sweep.json
// says what the sweep is (the network's fingerprint, the grids, the run options), so that
// --resume continues only the same sweep, running only the cells sweep.csv lacks.
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "cli/sweep/cell_runner.hpp"
#include "cli/sweep/dispatch.hpp"
#include "cli/sweep/grid.hpp"

namespace dyson::cli::sweep {

struct SweepPlan {
  std::vector<std::string> program;  // runs the compiled network (CellCommand::program)
  std::string network_fingerprint;   // of its generated code
  std::string source;                // the DND file, for sweep.json and messages
  std::vector<Grid> grids;
  std::vector<std::string> run_arguments;  // forwarded to every cell
  std::vector<std::string> summary_signals;
  bool success_needs_succeeded = false;  // --succeed-when was given
  std::vector<std::string> replicates;   // grids the table aggregates over
  std::filesystem::path out;
  std::size_t jobs = 1;  // workers in this process
  bool resume = false;
  bool keep = false;
};

// How each cell of `plan` is run (cell_runner.hpp).
CellCommand cell_command(const SweepPlan& plan);

// Exit statuses: 0 when every cell has a result (some may be `error` or `crashed`: the table
// counts them); 1 for a user's error (DIR holds another sweep, ...); 3 when cells were
// interrupted or the results could not be written (the message says; --resume runs the rest).
inline constexpr int kSweepIncomplete = 3;

// Runs the sweep on this process (mpi == nullptr) or as one rank of an MPI job; prints the table
// (rank 0) on `out`, progress and errors on `errors`.
int run_sweep(const SweepPlan& plan, const MpiSession* mpi, std::ostream& out,
              std::ostream& errors);

}  // namespace dyson::cli::sweep
