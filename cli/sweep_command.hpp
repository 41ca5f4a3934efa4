// `dyson sweep FILE.dnd --grid NAME=V1,V2 --grid NAME=FROM:TO:STEP --out DIR [run options]`:
// one training run per cell of the grids' product (cli/sweep/sweep.hpp), on every core
// (--jobs) and, under mpirun or srun, on every rank (docs/sweeps.md).
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "compiler/driver/cache_directory.hpp"
#include "runtime/simulation/run_options.hpp"

namespace dyson::cli {

struct SweepCommandOptions {
  std::vector<std::string> grids;  // NAME=V1,V2,... or NAME=FROM:TO:STEP
  std::string out;
  std::size_t jobs = 0;  // 0: every core (one per rank under MPI)
  bool resume = false;
  bool keep = false;
  bool aot = false;  // cells run a simulator built ahead of time, not `dyson run` (the JIT)
  std::vector<std::string> replicates;  // default: the grids named seed or *.seed
  runtime::simulation::RunOptions run;  // forwarded to every cell
};

// The network, compiled: the command that runs it (sweep::CellCommand::program) and a
// fingerprint of its generated code.
struct CompiledNetwork {
  std::vector<std::string> program;
  std::string fingerprint;
  std::string source;
  // A program built ahead of time is held in the cache for the whole sweep (not evicted by
  // other processes' builds while cells still start it).
  compiler::EntryLease program_lease;
};

// Registers `sweep` on `app` with the file options of the other commands bound by the caller
// (`file`, `--system`, `-I`) and the run options that make sense for a cell.
CLI::App* add_sweep_command(CLI::App& app, SweepCommandOptions& options);

// `compile(report)` compiles the network (printing diagnostics when `report`), nullopt on
// errors. Under MPI, rank 0 compiles first and the others after it (from the cache when they
// share it). Returns the exit status.
int run_sweep_command(const SweepCommandOptions& options,
                      const std::function<std::optional<CompiledNetwork>(bool report)>& compile,
                      std::ostream& out, std::ostream& err);

}  // namespace dyson::cli
