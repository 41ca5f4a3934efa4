// What `dyson sweep` costs and gains (issue 13), on the hopper of examples/hopper compiled once:
//  * BM_HopperSweep/1 and /2: 16 trainings (FOX seeds 1-16, examples/hopper/train.sh's options:
//    up to 20 iterations, stopping at the first that does the course) with one worker and with
//    two. The figure is the throughput ratio, time(1) / time(2) (goal: at least 1.8 on 2 cores).
//  * BM_DirectRuns and BM_SweepCells: 32 runs of the hopper's simulator for one millisecond of
//    simulated time, started directly (posix_spawn and wait, as a shell would) and as the 32 cells
//    of a sweep with one worker. The figure is the cost per cell beyond its run,
//    (time(sweep) - time(direct)) / 32 (goal: under 50 ms): the cell's folder, its summary read
//    back, its row appended and synced, the check of the grids' values before the first cell.
//  * BM_ResultsAppend: what rank 0 does alone per cell (a row parsed, appended, synced).
// All in wall-clock time, each once per run (a sweep is seconds long).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "cli/sweep/results_file.hpp"
#include "cli/sweep/sweep.hpp"
#include "compiler/driver/compilation.hpp"
#include "compiler/driver/process.hpp"
#include "compiler/driver/simulator_build.hpp"

namespace {

namespace fs = std::filesystem;
namespace sweep = dyson::cli::sweep;

const fs::path& hopper_simulator() {
  static const fs::path simulator = [] {
    dyson::compiler::CompileOptions options;
    options.library_path = dyson::compiler::default_library_path();
    dyson::compiler::Compilation compilation(options);
    const fs::path file = fs::path(DYSON_SOURCE_DIR) / "examples/hopper/hopper.dnd";
    if (!compilation.load(file) || !compilation.check()) throw std::runtime_error("hopper.dnd");
    const auto network = compilation.network();
    if (!network) throw std::runtime_error("hopper.dnd: no network");
    return dyson::compiler::build_simulator(compilation.emit(*network), "hopper").executable;
  }();
  return simulator;
}

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("dyson_sweep_bench_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

const std::vector<std::string> kTraining{"--dt",
                                         "0.001",
                                         "--iterations",
                                         "20",
                                         "--iteration-time",
                                         "300",
                                         "--stop-after-successes",
                                         "1",
                                         "--fail-when",
                                         "fell",
                                         "--succeed-when",
                                         "done"};
const std::vector<std::string> kShortRun{"--dt", "0.001", "--until", "0.001"};

sweep::SweepPlan plan(const std::string& name, const std::string& grid,
                      const std::vector<std::string>& run, std::size_t jobs) {
  sweep::SweepPlan p;
  p.program = {hopper_simulator().string()};
  p.network_fingerprint = "bench";
  p.source = "examples/hopper/hopper.dnd";
  p.grids = {sweep::parse_grid(grid)};
  p.run_arguments = run;
  p.success_needs_succeeded = true;
  p.replicates = {"learn.seed"};
  p.out = scratch(name);
  p.jobs = jobs;
  return p;
}

void run(const sweep::SweepPlan& p, benchmark::State& state) {
  std::ostringstream out, errors;
  if (sweep::run_sweep(p, nullptr, out, errors) != 0) state.SkipWithError(errors.str().c_str());
}

void BM_HopperSweep(benchmark::State& state) {
  const auto jobs = static_cast<std::size_t>(state.range(0));
  hopper_simulator();
  for (auto _ : state) {
    state.PauseTiming();
    const auto p = plan("hopper" + std::to_string(jobs), "learn.seed=1:16:1", kTraining, jobs);
    state.ResumeTiming();
    run(p, state);
  }
  state.counters["cells"] = 16;
}
BENCHMARK(BM_HopperSweep)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_DirectRuns(benchmark::State& state) {
  hopper_simulator();
  for (auto _ : state) {
    for (int seed = 1; seed <= 32; ++seed) {
      std::vector<std::string> argv{hopper_simulator().string()};
      argv.insert(argv.end(), kShortRun.begin(), kShortRun.end());
      argv.insert(argv.end(), {"--set", "learn.seed=" + std::to_string(seed), "--quiet"});
      if (dyson::compiler::run_process(argv) != 0) state.SkipWithError("the simulator failed");
    }
  }
}
BENCHMARK(BM_DirectRuns)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SweepCells(benchmark::State& state) {
  hopper_simulator();
  for (auto _ : state) {
    state.PauseTiming();
    const auto p = plan("cells", "learn.seed=1:32:1", kShortRun, 1);
    state.ResumeTiming();
    run(p, state);
  }
}
BENCHMARK(BM_SweepCells)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// What rank 0 does per cell for every rank, and alone: parse the row a worker sent, append it to
// sweep.csv and sync it. Its inverse bounds the cells per second a sweep can finish, whatever the
// number of ranks (docs/sweeps.md: the scaling limit).
void BM_ResultsAppend(benchmark::State& state) {
  const fs::path dir = scratch("append");
  fs::create_directories(dir);
  const sweep::ResultsLayout layout{{"learn.seed"}, {"laps", "k1"}};
  sweep::ResultsFile file(dir / "sweep.csv", layout, false);
  sweep::CellResult result;
  result.values = {"1"};
  result.status = "ok";
  result.iterations = 7;
  result.first_success = 7;
  result.final_values = {"3", "0.17"};
  std::size_t cell = 0;
  for (auto _ : state) {
    result.cell = ++cell;
    const std::string row = layout.row(result);
    file.append(layout.parse_row(std::string_view(row).substr(0, row.size() - 1)));
  }
}
BENCHMARK(BM_ResultsAppend)->Unit(benchmark::kMicrosecond)->UseRealTime();

// Prints the two figures after the table.
class FigureReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) seconds_[run.run_name.str()] = run.real_accumulated_time;
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const double one = seconds_["BM_HopperSweep/1/iterations:1/real_time"];
    const double two = seconds_["BM_HopperSweep/2/iterations:1/real_time"];
    if (one > 0 && two > 0) {
      std::printf(
          "throughput of 2 workers / 1 on 16 hopper trainings: %.2fx (goal: at least 1.8)\n",
          one / two);
    }
    const double direct = seconds_["BM_DirectRuns/iterations:1/real_time"];
    const double cells = seconds_["BM_SweepCells/iterations:1/real_time"];
    if (direct > 0 && cells > 0) {
      std::printf("cost per cell beyond its run: %.1f ms (goal: under 50)\n",
                  (cells - direct) / 32 * 1e3);
    }
    fs::remove_all(fs::temp_directory_path() / ("dyson_sweep_bench_" + std::to_string(::getpid())));
  }

 private:
  std::map<std::string, double> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  FigureReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
