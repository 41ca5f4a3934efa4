// Generated code against a hand-written C++ twin of the same controller (issue 4): the step of
// bench/step_controller.dnd (six LLJC channels with comparators and lags) as `dyson emit` writes
// it, and the same arithmetic written by hand, measured in the same run.
//
// The goal's figure is BM_GeneratedNetwork / BM_HandWrittenNetwork. The runtime drives every
// network through the `runtime::Network` seam: per stage one virtual `evaluate()` and one virtual
// `derivatives()`, with the state vector the runtime owns (its size known only at run time). A fair
// twin is therefore a hand-written `Network` driven by the same loop, so that both sides pay the
// same seam and the same integration and the ratio measures the generated code alone. The twin
// does what one would write by hand: locals, compile-time constants, dx/dt computed in
// `evaluate()` and copied out by `derivatives()`, only `total` exposed as a signal.
// BM_HandWrittenTwin is the same arithmetic with no seam at all (one inlined, fused loop over a
// fixed-size array): BM_GeneratedNetwork / BM_HandWrittenTwin shows what the seam itself costs.
#include "compiler/driver/compilation.hpp"
#include "compiler/jit/jit_network.hpp"
#include "runtime/network.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

constexpr double kDt = 1e-3;

class Defaults final : public dyson::runtime::ParameterSource {
 public:
  double real(std::string_view, double default_value) override { return default_value; }
};

// The controller as one would write it by hand: per channel q, v and the lagged torque.
// One channel's arithmetic, shared by both hand-written twins: dx/dt of (q, v, lagged).
inline void channel_derivatives(double t, int c, const double* x, double* dx) {
  const double q = x[3 * c], v = x[3 * c + 1], lagged = x[3 * c + 2];
  const double ref = 0.3 * std::sin(2 * std::numbers::pi * 0.75 * t + 0.5 * c);
  const bool far = std::fabs(ref - q) > 0.05;
  const double force = 1000 * (ref - q) - 100 * v;
  const double torque = far ? force : 0.8 * force;
  dx[3 * c] = v;
  dx[3 * c + 1] = lagged;
  dx[3 * c + 2] = (torque - lagged) / 0.01;
}

class Twin {
 public:
  void step(double t) {
    for (int c = 0; c < 6; ++c) channel_derivatives(t, c, x_, dx_);
    for (int i = 0; i < 18; ++i) x_[i] += kDt * dx_[i];
  }
  double total() const {
    double sum = 0;
    for (int c = 0; c < 6; ++c) sum += x_[3 * c];
    return sum;
  }

 private:
  double x_[18] = {};
  double dx_[18] = {};
};

// The hand-written twin behind the runtime's seam: the Twin's arithmetic, split into evaluate() and
// derivatives() as the runtime calls them.
class TwinNetwork final : public dyson::runtime::Network {
 public:
  const char* name() const override { return "TwinNetwork"; }
  void bind_parameters(dyson::runtime::ParameterSource&) override {}
  std::size_t num_states() const override { return 18; }
  void initial_state(double* x) const override {
    for (int i = 0; i < 18; ++i) x[i] = 0;
  }
  std::span<const char* const> state_names() const override { return {}; }
  const dyson::runtime::PlantDescription* plant() const override { return nullptr; }
  void initial_plant_state(double*, double*) const override {}
  void evaluate(double t, const double* x, dyson::runtime::PlantIO&) override {
    double sum = 0;
    for (int c = 0; c < 6; ++c) {
      channel_derivatives(t, c, x, dx_);
      sum += x[3 * c];
    }
    total_ = sum;
  }
  void derivatives(double* dxdt) const override {
    for (int i = 0; i < 18; ++i) dxdt[i] = dx_[i];
  }
  std::span<const dyson::runtime::SignalInfo> signals() const override { return signals_; }

 private:
  double dx_[18] = {};
  double total_ = 0;
  dyson::runtime::SignalInfo signals_[1] = {
      {"total", dyson::runtime::SignalType::real, &total_, "generated_step_bench.cpp"}};
};

// A network stepped as the runtime steps it: evaluate(), derivatives(), then explicit Euler over
// the state vector (Euler, so the integration costs little next to the network).
class Stepped {
 public:
  explicit Stepped(std::unique_ptr<dyson::runtime::Network> network)
      : network_(std::move(network)) {
    Defaults defaults;
    network_->bind_parameters(defaults);
    network_->reset();
    x_.resize(network_->num_states());
    dx_.resize(x_.size());
    network_->initial_state(x_.data());
    for (const auto& s : network_->signals()) {
      if (std::string_view(s.name) == "total") total_ = static_cast<const double*>(s.value);
    }
    if (!total_) throw std::logic_error("the network has no signal 'total'");
  }
  void step(double t) {
    network_->evaluate(t, x_.data(), io_);
    network_->derivatives(dx_.data());
    for (std::size_t i = 0; i < x_.size(); ++i) x_[i] += kDt * dx_[i];
  }
  // `total` of the last evaluation: sum of q before the last step.
  double total_before_last_step() const { return *total_; }

 private:
  std::unique_ptr<dyson::runtime::Network> network_;
  dyson::runtime::PlantIO io_;
  std::vector<double> x_, dx_;
  const double* total_ = nullptr;
};

void BM_Stepped(benchmark::State& state, std::unique_ptr<dyson::runtime::Network> (*make)()) {
  Stepped stepped(make());
  double t = 0;
  for (auto _ : state) {
    stepped.step(t);
    t += kDt;
    benchmark::DoNotOptimize(stepped);
  }
}

std::unique_ptr<dyson::runtime::Network> make_twin_network() {
  return std::make_unique<TwinNetwork>();
}

void BM_HandWrittenTwin(benchmark::State& state) {
  Twin twin;
  double t = 0;
  for (auto _ : state) {
    twin.step(t);
    t += kDt;
    benchmark::DoNotOptimize(twin);
  }
}
BENCHMARK(BM_HandWrittenTwin);

BENCHMARK_CAPTURE(BM_Stepped, HandWrittenNetwork, make_twin_network)->Name("BM_HandWrittenNetwork");
BENCHMARK_CAPTURE(BM_Stepped, GeneratedNetwork, dyson_make_network)->Name("BM_GeneratedNetwork");

// The same DND file compiled in process by the JIT (issue 17): BM_JitNetwork / BM_GeneratedNetwork
// is the goal's figure (at most 1.1).
std::unique_ptr<dyson::runtime::Network> make_jit_network() {
  dyson::compiler::CompileOptions options;
  options.library_path = dyson::compiler::default_library_path();
  dyson::compiler::Compilation c(options);
  const std::string file = std::string(DYSON_SOURCE_DIR) + "/bench/step_controller.dnd";
  std::optional<dyson::compiler::ir::Network> network;
  if (c.load(file) && c.check()) network = c.network();
  if (!network) throw std::runtime_error("bench/step_controller.dnd does not compile");
  return dyson::compiler::jit::make_jit_network(*network);
}
BENCHMARK_CAPTURE(BM_Stepped, JitNetwork, make_jit_network)->Name("BM_JitNetwork");

// All three compute the same: the sum of the joint positions after 2,000 steps agrees.
void BM_SameResult(benchmark::State& state) {
  for (auto _ : state) {
    Twin twin;
    Stepped twin_network(make_twin_network());
    Stepped generated(dyson_make_network());
    Stepped jit(make_jit_network());
    double before_last = 0;
    for (int k = 0; k < 2000; ++k) {
      before_last = twin.total();
      twin.step(k * kDt);
      twin_network.step(k * kDt);
      generated.step(k * kDt);
      jit.step(k * kDt);
    }
    const double difference = std::fabs(generated.total_before_last_step() - before_last);
    // The JIT computes the generated C++'s very bits.
    if (jit.total_before_last_step() != generated.total_before_last_step()) {
      state.SkipWithError("the JIT and the generated C++ disagree");
    }
    const double twin_difference = std::fabs(twin_network.total_before_last_step() - before_last);
    if (difference > 1e-9 * (1 + std::fabs(before_last)) ||
        twin_difference > 1e-9 * (1 + std::fabs(before_last))) {
      state.SkipWithError("the generated network and its twins disagree");
    }
    state.counters["difference"] = difference;
    state.counters["twin_difference"] = twin_difference;
  }
}
BENCHMARK(BM_SameResult)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
