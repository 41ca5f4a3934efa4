// Issue 17's goals, each a ratio against the g++ path measured in the same run:
//  - Edit to first simulated step, cold: `dyson run FILE --until DT` as a user runs it after an
//    edit, the whole process's wall time, by the JIT (the default) and with --aot into an empty
//    simulator cache (g++ and the link), for the hopper and for the 22,000-block chain of
//    compiler_bench; with the process's peak memory (max RSS). The figures are
//    BM_EditToFirstStep/jit/N / BM_EditToFirstStep/aot/N (goal: 0.1 for the hopper, and 1.5 s
//    and 200 MB for the chain).
//  - The hopper's simulation with its network compiled by the JIT against the same network as
//    `dyson emit` writes it, compiled by g++ (linked in here): 3 s from zero weights, learning
//    off, until it falls, as recording_bench runs it. The figure is BM_HopperJit / BM_HopperAot
//    (goal: at most 1.1). generated_step_bench's BM_JitNetwork / BM_GeneratedNetwork is the same
//    figure for the network alone.
#include "bench/chain_network.hpp"
#include "compiler/driver/compilation.hpp"
#include "compiler/jit/jit_network.hpp"
#include "runtime/network.hpp"
#include "runtime/simulation/simulator.hpp"

#include <benchmark/benchmark.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace dyson::runtime;

const std::string kHopper = std::string(DYSON_SOURCE_DIR) + "/examples/hopper/hopper.dnd";

// Runs `dyson run file --until 0.001 --quiet [extra]` with an empty simulator cache; returns the
// child's peak memory in MB, or -1 if it failed.
double run_dyson(const std::string& file, const std::vector<std::string>& extra) {
  const fs::path cache =
      fs::temp_directory_path() / ("dyson_jit_bench_cache_" + std::to_string(::getpid()));
  fs::remove_all(cache);
  std::vector<std::string> words{DYSON_EXECUTABLE, "run", file, "--until", "0.001", "--quiet"};
  words.insert(words.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::vector<std::string> environment{"DYSON_CACHE_DIR=" + cache.string()};
  for (char** e = environ; *e != nullptr; ++e) {
    if (!std::string_view(*e).starts_with("DYSON_CACHE_DIR=")) environment.emplace_back(*e);
  }
  std::vector<char*> envp;
  for (auto& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t child = 0;
  if (posix_spawn(&child, argv[0], nullptr, nullptr, argv.data(), envp.data()) != 0) return -1;
  int status = 0;
  rusage usage{};
  if (wait4(child, &status, 0, &usage) != child) return -1;
  fs::remove_all(cache);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Arg 0: the hopper; else a chain of that many blocks. Arg 1: 1 for --aot.
void BM_EditToFirstStep(benchmark::State& state) {
  const std::string file =
      state.range(0) == 0
          ? kHopper
          : dyson::bench::make_chain_network(static_cast<int>(state.range(0))).string();
  const bool aot = state.range(1) != 0;
  double peak = 0;
  for (auto _ : state) {
    const double mb =
        run_dyson(file, aot ? std::vector<std::string>{"--aot"} : std::vector<std::string>{});
    if (mb < 0) {
      state.SkipWithError("dyson run failed");
      break;
    }
    peak = std::max(peak, mb);
  }
  state.counters["max_rss_MB"] = peak;
}
BENCHMARK(BM_EditToFirstStep)
    ->ArgNames({"blocks", "aot"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);
BENCHMARK(BM_EditToFirstStep)
    ->ArgNames({"blocks", "aot"})
    ->Args({22000, 0})
    ->Args({22000, 1})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

class Defaults final : public ParameterSource {
 public:
  double real(std::string_view, double default_value) override { return default_value; }
};

std::unique_ptr<Network> jit_hopper() {
  dyson::compiler::CompileOptions options;
  options.library_path = dyson::compiler::default_library_path();
  dyson::compiler::Compilation c(options);
  std::optional<dyson::compiler::ir::Network> network;
  if (c.load(kHopper) && c.check()) network = c.network();
  if (!network) throw std::runtime_error("examples/hopper/hopper.dnd does not compile");
  return dyson::compiler::jit::make_jit_network(*network);
}

void run_hopper(benchmark::State& state, std::unique_ptr<Network> network) {
  Defaults defaults;
  network->bind_parameters(defaults);
  simulation::Simulator simulator(*network);
  const simulation::StepGrid grid = simulation::make_step_grid(3.0, 1e-3);
  simulator.prepare(grid.dt);
  for (Learner* learner : network->learners()) learner->set_learning(false);
  simulation::StopSignals stop;
  for (const SignalInfo& s : network->signals()) {
    if (std::string_view(s.name) == "fell") stop.fail = static_cast<const bool*>(s.value);
  }
  double simulated = 0.0;
  for (auto _ : state) {
    const auto result = simulator.run(grid, nullptr, stop, nullptr, nullptr);
    simulated += result.final_time;
    benchmark::DoNotOptimize(result.final_time);
  }
  state.counters["simulated_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_HopperAot(benchmark::State& state) {
  run_hopper(state, dyson_make_network());
}
void BM_HopperJit(benchmark::State& state) {
  run_hopper(state, jit_hopper());
}
// Interleaved repetitions, so that a change in the machine's load falls on both.
BENCHMARK(BM_HopperAot)->Unit(benchmark::kMillisecond)->MinTime(1.0)->Repetitions(5);
BENCHMARK(BM_HopperJit)->Unit(benchmark::kMillisecond)->MinTime(1.0)->Repetitions(5);

}  // namespace

BENCHMARK_MAIN();
