// What recording costs (issue 11: "recording adds at most 10% to the hopper's simulation time"):
// the hopper of examples/hopper (its controller as `dyson emit` writes it, its URDF plant and
// course) simulated from zero weights, learning off, for up to 3 s at dt = 1 ms or until it falls
// (`fell`, as train.sh's iterations end), without a recording and with one at the default 60 Hz
// (every frame written to the file with its own write(2), as a real run does), in the same run. The
// figure is BM_HopperRecorded / BM_Hopper.
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "runtime/network.hpp"
#include "runtime/recording/recorder.hpp"
#include "runtime/simulation/simulator.hpp"

namespace {

using namespace dyson::runtime;

class Defaults final : public ParameterSource {
 public:
  double real(std::string_view, double default_value) override { return default_value; }
};

constexpr double kSeconds = 3.0;

void run_hopper(benchmark::State& state, bool record) {
  std::unique_ptr<Network> network = dyson_make_network();
  Defaults defaults;
  network->bind_parameters(defaults);
  simulation::Simulator simulator(*network);
  const simulation::StepGrid grid = simulation::make_step_grid(kSeconds, 1e-3);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("dyson_recording_bench_" + std::to_string(::getpid()) + ".dysonrec"))
                               .string();
  std::unique_ptr<recording::Recorder> recorder;
  if (record) {
    std::string warnings;
    // The system's own signals, as `dyson run --record` takes them by default.
    const std::vector<SignalInfo> own = recording::system_signals(*network);
    recorder = std::make_unique<recording::Recorder>(
        recording::RecorderSettings{path, 60.0, true, own, {}, {}, false}, *network,
        simulator.plant(), warnings);
  }
  // Learning off, so that every iteration is the same trajectory (from zero weights, until the
  // fall) and the two benchmarks time the same work.
  simulator.prepare(grid.dt);
  for (Learner* learner : network->learners()) learner->set_learning(false);
  simulation::StopSignals stop;
  for (const SignalInfo& s : network->signals()) {
    if (std::string_view(s.name) == "fell") stop.fail = static_cast<const bool*>(s.value);
  }
  std::int64_t iteration = 0;
  double simulated = 0.0;
  for (auto _ : state) {
    if (recorder) recorder->begin_iteration(++iteration);
    const auto result = simulator.run(grid, nullptr, stop, nullptr, recorder.get());
    simulated += result.final_time;
    benchmark::DoNotOptimize(result.final_time);
  }
  state.counters["simulated_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  if (recorder) {
    state.counters["frames"] = static_cast<double>(recorder->frames());
    recorder->close();
  }
  std::filesystem::remove(path);
}

void BM_Hopper(benchmark::State& state) {
  run_hopper(state, false);
}
void BM_HopperRecorded(benchmark::State& state) {
  run_hopper(state, true);
}

// Interleaved repetitions, so that a change in the machine's load falls on both.
BENCHMARK(BM_Hopper)->Unit(benchmark::kMillisecond)->MinTime(1.0)->Repetitions(5);
BENCHMARK(BM_HopperRecorded)->Unit(benchmark::kMillisecond)->MinTime(1.0)->Repetitions(5);

}  // namespace

BENCHMARK_MAIN();
