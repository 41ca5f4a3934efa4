#include "cli/sweep/sweep.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <ostream>
#include <set>
#include <thread>

#include "cli/sweep/results_file.hpp"
#include "cli/sweep/success_table.hpp"

namespace dyson::cli::sweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What makes two sweeps the same sweep: what every cell's result depends on.
json definition(const SweepPlan& plan) {
  json grids = json::array();
  for (const Grid& grid : plan.grids)
    grids.push_back({{"name", grid.name}, {"values", grid.values}});
  return {{"format", "dyson sweep 1"},
          {"source", plan.source},
          {"network", plan.network_fingerprint},
          {"grids", grids},
          {"run_arguments", plan.run_arguments},
          {"summary_signals", plan.summary_signals},
          {"success", plan.success_needs_succeeded ? "succeeded" : "not failed"}};
}

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path partial = path.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw SweepError(fmt::format("cannot write '{}'", partial.string()));
  }
  fs::rename(partial, path);
}

// Checks that DIR holds this sweep (--resume) or none, and writes sweep.json for a new one.
void prepare_directory(const SweepPlan& plan) {
  const fs::path csv = plan.out / "sweep.csv";
  const fs::path json_path = plan.out / "sweep.json";
  fs::create_directories(plan.out);
  const json wanted = definition(plan);
  if (!plan.resume) {
    if (fs::exists(csv) || fs::exists(json_path)) {
      throw SweepError(fmt::format(
          "'{}' already holds a sweep (sweep.csv): --resume continues it, or choose another --out",
          plan.out.string()));
    }
    write_atomically(json_path, wanted.dump(2) + "\n");
    return;
  }
  std::ifstream in(json_path, std::ios::binary);
  if (!in || !fs::exists(csv)) {
    throw SweepError(
        fmt::format("--resume: '{}' holds no sweep to resume (no sweep.json and "
                    "sweep.csv); leave out --resume to start one",
                    plan.out.string()));
  }
  json found;
  try {
    found = json::parse(in);
  } catch (const json::exception& e) {
    throw SweepError(
        fmt::format("{}: error: not a sweep definition: {}", json_path.string(), e.what()));
  }
  for (const auto& [key, value] : wanted.items()) {
    if (!found.is_object() || !found.contains(key) || found[key] != value) {
      throw SweepError(fmt::format(
          "--resume: '{}' holds another sweep: its {} differs ({}: {}, now: {}); results of two "
          "sweeps would mix: choose another --out",
          plan.out.string(), key, json_path.string(),
          found.is_object() && found.contains(key) ? found[key].dump() : "none", value.dump()));
    }
  }
}

std::string describe(const CellResult& r, const std::vector<Grid>& grids) {
  std::string values;
  for (std::size_t g = 0; g < grids.size(); ++g) {
    values += fmt::format(" {}={}", grids[g].name, r.values[g]);
  }
  std::string outcome = r.first_success
                            ? fmt::format("learned at iteration {}", *r.first_success)
                            : fmt::format("did not learn in {} iterations", r.iterations);
  if (r.status != "ok") outcome = fmt::format("{} ({})", r.status, r.message);
  return fmt::format("cell {}{}: {}, {:.1f} s", r.cell, values, outcome, r.wall_seconds);
}

}  // namespace

CellCommand cell_command(const SweepPlan& plan) {
  CellCommand command;
  command.program = plan.program;
  command.run_arguments = plan.run_arguments;
  for (const Grid& grid : plan.grids) command.grids.push_back(grid.name);
  command.cells_directory = plan.out / "cells";
  command.keep = plan.keep;
  command.success_needs_succeeded = plan.success_needs_succeeded;
  command.summary_signals = plan.summary_signals;
  return command;
}

int run_sweep(const SweepPlan& plan, const MpiSession* mpi, std::ostream& out,
              std::ostream& errors) {
  const Cells cells(plan.grids);
  ResultsLayout layout;
  for (const Grid& grid : plan.grids) layout.grids.push_back(grid.name);
  layout.summary_signals = plan.summary_signals;
  const CellCommand command = cell_command(plan);
  const CellWork work = [&](std::size_t cell) {
    return run_cell(command, cell, cells.values(cell));
  };

  const bool ranks = mpi != nullptr && mpi->size() > 1;
  if (ranks && mpi->rank() != 0) {
    if (mpi->broadcast(0) != 0) return 1;  // rank 0 could not start the sweep and says why
    work_for_rank0(*mpi, plan.jobs, work, layout);
    return 0;
  }

  std::vector<CellResult> done;
  std::unique_ptr<ResultsFile> file;
  try {
    prepare_directory(plan);
    if (plan.resume) done = read_results(plan.out / "sweep.csv", layout);
    file = std::make_unique<ResultsFile>(plan.out / "sweep.csv", layout, plan.resume);
  } catch (const std::exception& e) {  // SweepError, ResultsError, filesystem_error
    errors << "dyson sweep: error: " << e.what() << "\n";
    if (ranks) mpi->broadcast(1);
    return 1;
  }
  if (ranks) mpi->broadcast(0);

  // A row names its cell and its values: check both against this sweep's cells.
  std::set<std::size_t> finished;
  std::vector<CellResult> kept;
  for (CellResult& r : done) {
    if (r.cell < 1 || r.cell > cells.count() || r.values != cells.values(r.cell)) {
      errors << fmt::format("dyson sweep: error: {}: cell {} is not a cell of this sweep\n",
                            (plan.out / "sweep.csv").string(), r.cell);
      return 1;
    }
    if (finished.insert(r.cell).second) kept.push_back(std::move(r));
  }
  std::vector<std::size_t> pending;
  for (std::size_t cell = 1; cell <= cells.count(); ++cell) {
    if (!finished.count(cell)) pending.push_back(cell);
  }
  const std::size_t total = pending.size();
  errors << fmt::format("dyson sweep: {} cells{}, {} to run, {} worker{}{}\n", cells.count(),
                        plan.resume ? fmt::format(" ({} done)", kept.size()) : "", total, plan.jobs,
                        plan.jobs == 1 ? "" : "s",
                        ranks ? fmt::format(" on rank 0 and {} on each other rank ({} ranks)",
                                            mpi->threaded() ? plan.jobs : 1, mpi->size())
                              : "");
  LocalQueue queue(pending, *file, [&](const CellResult& r, std::size_t count) {
    errors << fmt::format("[{}/{}] {}\n", count, total, describe(r, plan.grids)) << std::flush;
  });
  if (ranks) {
    std::thread local([&] { run_workers(plan.jobs, queue, work); });
    serve_ranks(*mpi, queue, layout);
    local.join();
  } else {
    run_workers(plan.jobs, queue, work);
  }

  std::error_code ignored;
  fs::remove(plan.out / "cells", ignored);  // when empty: no cell kept, none interrupted
  std::vector<CellResult> results = kept;
  results.insert(results.end(), queue.results().begin(), queue.results().end());
  const SuccessTable table = success_table(plan.grids, plan.replicates, results);
  const bool complete = queue.interrupted().empty() && queue.error().empty();
  if (complete) {
    try {
      file->rewrite_sorted(results);
    } catch (const ResultsError& e) {
      errors << "dyson sweep: error: " << e.what() << " (sweep.csv holds every row, unsorted)\n";
    }
  }
  print_table(table, out);
  write_table_csv(table, plan.out / "table.csv");
  if (complete && draw_table(table, plan.out, errors)) {
    out << fmt::format("results: {}\ntable: {}\npicture: {}\n",
                       fs::absolute(plan.out / "sweep.csv").string(),
                       fs::absolute(plan.out / "table.csv").string(),
                       fs::absolute(plan.out / "table.png").string());
  }
  if (!queue.error().empty()) {
    errors << "dyson sweep: error: " << queue.error() << "\n";
  }
  if (!complete) {
    errors << fmt::format(
        "dyson sweep: {} of {} cells have results; {} interrupted{}: `--resume` runs the rest\n",
        results.size(), cells.count(), queue.interrupted().size(),
        queue.error().empty() ? "" : " or not run");
    return kSweepIncomplete;
  }
  return 0;
}

}  // namespace dyson::cli::sweep
