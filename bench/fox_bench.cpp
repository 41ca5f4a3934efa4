// FOX step time (output + learn): one unit at n_w = 10^4 and 10^6 in the same run (the cost must
// not grow with the table: their ratio is printed after the table), and table 7.5's biped, 18
// units of 100,000 weights with 3-4 inputs, n_a = 20, t_max 0.05..1 s, dt = 1 ms (target: under
// 2 us per step for all 18 together).
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "runtime/fox/unit.hpp"

namespace {

using namespace dyson::runtime::fox;

FoxConfig biped_like(std::size_t num_weights, std::size_t num_inputs, double t_max, int seed) {
  FoxConfig config;
  config.inputs = {{-1, 1, 120}, {-1, 1, 120}, {0, 1, 80}, {0, 1, 200}};
  config.inputs.resize(num_inputs);
  config.num_weights = num_weights;
  config.dt = 0.001;
  config.time_constant = t_max;
  config.alpha2 = 0.0005;
  config.beta = 5e-6;
  config.seed = static_cast<std::uint64_t>(seed);
  return config;
}

// The biped's inputs: (a_s, a_c) around the unit circle at 0.75 Hz, a slow state s_3, and a
// fourth input s_9; the error and the gate vary over the cycle.
struct Trajectory {
  double y[4];
  double error;
  bool gate;
  void at(double t, int unit) {
    const double phase = 2 * M_PI * 0.75 * t + 0.3 * unit;
    y[0] = std::sin(phase);
    y[1] = std::cos(phase);
    y[2] = 0.5 + 0.4 * std::sin(0.2 * t + unit);
    y[3] = 0.5 + 0.4 * std::cos(0.13 * t);
    error = 0.1 * std::sin(3 * phase);
    gate = std::sin(phase + unit) > -0.2;
  }
};

// 20 s of each unit's inputs, precomputed so that only output + learn are timed.
constexpr int trajectory_steps = 20000;
const std::vector<Trajectory>& trajectory(int unit) {
  static std::map<int, std::vector<Trajectory>> cache;
  auto& steps = cache[unit];
  if (steps.empty()) {
    steps.resize(trajectory_steps);
    for (int k = 0; k < trajectory_steps; ++k) steps[k].at(k * 0.001, unit);
  }
  return steps;
}

void BM_FoxStep(benchmark::State& state) {
  FoxUnit unit("f", biped_like(static_cast<std::size_t>(state.range(0)), 3, 0.4, 1));
  const auto& steps = trajectory(0);
  int k = 0;
  for (auto _ : state) {
    const Trajectory& traj = steps[k];
    k = k + 1 == trajectory_steps ? 0 : k + 1;
    benchmark::DoNotOptimize(unit.output(traj.y));
    unit.learn(traj.error, traj.gate);
  }
  state.counters["traced"] = static_cast<double>(unit.num_traced());
}
BENCHMARK(BM_FoxStep)->Arg(10000)->Arg(1000000);

void BM_Biped18Units(benchmark::State& state) {
  const double t_max[10] = {0.4, 0.2, 0.4, 0.5, 0.05, 0.2, 0.3, 0.5, 0.2, 1.0};  // table 7.5
  std::vector<std::unique_ptr<FoxUnit>> units;
  for (int u = 0; u < 18; ++u) {
    const int f = u < 16 ? u % 8 : 8 + (u - 16);  // f1..f8 per leg, fG1, fG2
    const std::size_t inputs = (f == 3 || f == 7) ? 4 : 3;
    units.push_back(std::make_unique<FoxUnit>("f" + std::to_string(u),
                                              biped_like(100000, inputs, t_max[f], u + 1)));
  }
  // The 18 units' inputs interleaved by step, as generated code has them at hand in one place,
  // rather than 18 separate streams of precomputed inputs competing for the caches.
  std::vector<Trajectory> steps(static_cast<std::size_t>(trajectory_steps) * 18);
  for (int u = 0; u < 18; ++u)
    for (int k = 0; k < trajectory_steps; ++k) steps[k * 18 + u] = trajectory(u)[k];
  const Trajectory* step = steps.data();
  for (auto _ : state) {
    for (int u = 0; u < 18; ++u, ++step) {
      benchmark::DoNotOptimize(units[u]->output(step->y));
      units[u]->learn(step->error, step->gate);
    }
    if (step == steps.data() + steps.size()) step = steps.data();
  }
  std::size_t traced = 0;
  for (const auto& unit : units) traced += unit->num_traced();
  state.counters["traced"] = static_cast<double>(traced);
}
BENCHMARK(BM_Biped18Units)->Unit(benchmark::kMicrosecond);

// Prints the step-time ratio n_w = 10^6 / 10^4 and the biped's step time after the table, in
// CPU time (the machine is shared), from the medians when --benchmark_repetitions is given.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type == Run::RT_Iteration && !medians_.contains(run.run_name.str()))
        times_[run.run_name.str()] = run.GetAdjustedCPUTime();
      if (median)
        medians_.insert(run.run_name.str()), times_[run.run_name.str()] = run.GetAdjustedCPUTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const double small = times_["BM_FoxStep/10000"], large = times_["BM_FoxStep/1000000"];
    const char* what = medians_.empty() ? "CPU time" : "median CPU time";
    if (small > 0 && large > 0)
      std::printf("FOX step time ratio n_w = 10^6 / 10^4 (%s): %.3f (must be within 1.2)\n", what,
                  large / small);
    if (times_["BM_Biped18Units"] > 0)
      std::printf("biped, 18 units of 100,000 weights (%s): %.2f us per step (goal: under 2)\n",
                  what, times_["BM_Biped18Units"]);
  }

 private:
  std::map<std::string, double> times_;
  std::set<std::string> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
