#include "cli/sweep_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <ostream>
#include <thread>

#include "cli/sweep/sweep.hpp"
#include "runtime/run_error.hpp"

namespace dyson::cli {
namespace {

namespace sweep = dyson::cli::sweep;

// Run options a cell cannot take: the sweep writes each cell's summary and checkpoint itself
// (--keep), and --resume is the sweep's own; traces and recordings are for `dyson run` of one cell.
constexpr const char* kCellOwnedOptions[] = {
    "--trace",          "--trace-every",  "--signals",      "--record",       "--record-rate",
    "--record-signals", "--record-model", "--record-joint", "--list-signals", "--list-parameters",
    "--quiet",          "--summary",      "--save",         "--resume"};

// More workers than this in one process is a typo, not a machine (a thread and a process each).
constexpr std::size_t kJobLimit = 4096;

bool is_seed(const std::string& name) {
  return name == "seed" || (name.size() > 5 && name.compare(name.size() - 5, 5, ".seed") == 0);
}

// Runs the simulator with --list-parameters on the first cell, and on a cell of each grid's first
// value that is not an integer (an int parameter refuses those), so that a misspelt grid or a
// value the network refuses is one error now, not one per cell. Grid values are finite numbers
// already (grid.cpp): nothing else about a value can be refused.
bool check_grid_values(const sweep::SweepPlan& plan, std::ostream& err) {
  sweep::CellCommand check = sweep::cell_command(plan);
  check.run_arguments.push_back("--list-parameters");
  check.keep = false;
  std::vector<std::string> first, fractional;
  for (const auto& grid : plan.grids) {
    first.push_back(grid.values.front());
    const auto it = std::find_if(grid.values.begin(), grid.values.end(), [](const std::string& v) {
      return v.find_first_of(".eE") != std::string::npos;
    });
    fractional.push_back(it == grid.values.end() ? grid.values.front() : *it);
  }
  std::vector<std::vector<std::string>> checks{first};
  if (fractional != first) checks.push_back(fractional);
  for (const auto& values : checks) {
    const auto result = sweep::run_cell(check, 0, values);
    if (!result) {
      err << "dyson sweep: error: the check of the cells' options was stopped from outside\n";
      return false;
    }
    if (result->status != "ok") {
      err << "dyson sweep: error: a cell's options are refused: " << result->message << "\n";
      return false;
    }
  }
  return true;
}

}  // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepCommandOptions& options) {
  auto* cmd = app.add_subcommand(
      "sweep", "run one training per cell of parameter grids, on every core or MPI rank");
  // The run options first, less those a cell cannot take, so that --resume can be the sweep's.
  runtime::simulation::add_run_options(*cmd, options.run);
  for (const char* name : kCellOwnedOptions) cmd->remove_option(cmd->get_option(name));
  cmd->add_option("--grid", options.grids,
                  "A parameter and its values: NAME=V1,V2,... or NAME=FROM:TO:STEP (repeatable; "
                  "the cells are the grids' product)")
      ->type_name("NAME=VALUES")
      ->required()
      ->take_all();
  cmd->add_option("--out", options.out, "The sweep's folder: sweep.csv, table.csv, table.png")
      ->type_name("DIR")
      ->required();
  cmd->add_option("--jobs", options.jobs,
                  "Cells run at once by this process (default: every core; under MPI, one per "
                  "rank)")
      ->type_name("N");
  cmd->add_flag("--resume", options.resume,
                "Continue the sweep in --out: run only the cells sweep.csv has no row for");
  cmd->add_flag("--keep", options.keep,
                "Keep each cell's folder, DIR/cells/N/: its summary, checkpoint and output");
  cmd->add_flag("--aot", options.aot,
                "Run each cell with a simulator built by the C++ compiler, instead of `dyson run` "
                "with the JIT (compiled once, then loaded from its cache)");
  cmd->add_option("--replicate", options.replicates,
                  "A grid the table takes the success rate over (default: grids named seed or "
                  "*.seed)")
      ->type_name("NAME")
      ->take_all();
  return cmd;
}

int run_sweep_command(const SweepCommandOptions& options,
                      const std::function<std::optional<CompiledNetwork>(bool report)>& compile,
                      std::ostream& out, std::ostream& err) {
  sweep::SweepPlan plan;
  try {
    for (const std::string& text : options.grids) plan.grids.push_back(sweep::parse_grid(text));
    const sweep::Cells cells(plan.grids);
    for (const auto& grid : plan.grids) {
      for (const std::string& set : options.run.set) {
        if (set.substr(0, set.find('=')) == grid.name) {
          throw sweep::GridError(
              fmt::format("--grid {} and --set {}: one parameter, two values", grid.name, set));
        }
      }
    }
    for (const std::string& name : options.replicates) {
      const bool known = std::any_of(plan.grids.begin(), plan.grids.end(),
                                     [&](const sweep::Grid& g) { return g.name == name; });
      if (!known)
        throw sweep::GridError(fmt::format("--replicate {}: no --grid of that name", name));
    }
    if (options.jobs > kJobLimit) {
      throw sweep::GridError(
          fmt::format("--jobs {}: at most {} cells at once per process", options.jobs, kJobLimit));
    }
    // --summary-signals needs a --summary: every cell gets its own.
    auto checked = options.run;
    checked.summary = "summary.csv";
    runtime::simulation::validate(checked);
  } catch (const sweep::GridError& e) {
    err << "dyson sweep: error: " << e.what() << "\n";
    return 1;
  } catch (const runtime::RunError& e) {
    err << "dyson sweep: error: " << e.what() << "\n";
    return 1;
  }

  std::unique_ptr<sweep::MpiSession> mpi;
  if (sweep::MpiSession::launched_by_mpi()) {
    mpi = std::make_unique<sweep::MpiSession>(nullptr, nullptr, options.jobs > 1);
  }
  const bool rank0 = mpi == nullptr || mpi->rank() == 0;
  // Rank 0 compiles first and says whether it could; the others then find the build in the
  // cache (a shared one) or build it themselves.
  std::optional<CompiledNetwork> network;
  if (rank0) network = compile(true);
  if (mpi != nullptr && mpi->broadcast(network ? 0 : 1) != 0) return 1;
  if (!rank0) network = compile(false);
  if (!network) return 1;

  plan.program = network->program;
  plan.network_fingerprint = network->fingerprint;
  plan.source = network->source;
  plan.run_arguments = runtime::simulation::to_arguments(options.run);
  plan.summary_signals = options.run.summary_signals;
  plan.success_needs_succeeded = !options.run.succeed_when.empty();
  plan.replicates = options.replicates;
  if (plan.replicates.empty()) {
    for (const auto& grid : plan.grids) {
      if (is_seed(grid.name)) plan.replicates.push_back(grid.name);
    }
  }
  plan.out = options.out;
  plan.jobs = options.jobs > 0 ? options.jobs
              : mpi != nullptr ? 1
                               : std::max(1u, std::thread::hardware_concurrency());
  plan.resume = options.resume;
  plan.keep = options.keep;

  if (rank0) {
    const bool ok = check_grid_values(plan, err);
    if (mpi != nullptr && mpi->broadcast(ok ? 0 : 1) != 0) return 1;
    if (!ok) return 1;
  } else if (mpi->broadcast(0) != 0) {
    return 1;
  }
  return sweep::run_sweep(plan, mpi.get(), out, err);
}

}  // namespace dyson::cli
