// Generated code against a hand-written C++ twin of the same controller (issue 4): the step of
// bench/step_controller.dnd (six LLJC channels with comparators and lags) as `dyson emit` writes
// it, called through runtime::Network, and the same arithmetic written by hand. The baseline is
// the twin in the same run; the figure is the ratio generated / hand-written.
#include "runtime/network.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace {

constexpr double kDt = 1e-3;

class Defaults final : public dyson::runtime::ParameterSource {
 public:
  double real(std::string_view, double default_value) override { return default_value; }
};

// The controller as one would write it by hand: per channel q, v and the lagged torque.
class Twin {
 public:
  void step(double t) {
    for (int c = 0; c < 6; ++c) {
      const double q = x_[3 * c], v = x_[3 * c + 1], lagged = x_[3 * c + 2];
      const double ref = 0.3 * std::sin(2 * std::numbers::pi * 0.75 * t + 0.5 * c);
      const bool far = std::fabs(ref - q) > 0.05;
      const double force = 1000 * (ref - q) - 100 * v;
      const double torque = far ? force : 0.8 * force;
      dx_[3 * c] = v;
      dx_[3 * c + 1] = lagged;
      dx_[3 * c + 2] = (torque - lagged) / 0.01;
    }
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

// The generated network, stepped the same way (explicit Euler, so both do the same work).
class Generated {
 public:
  Generated() : network_(dyson_make_network()) {
    Defaults defaults;
    network_->bind_parameters(defaults);
    network_->reset();
    x_.resize(network_->num_states());
    dx_.resize(x_.size());
    network_->initial_state(x_.data());
    for (const auto& s : network_->signals()) {
      if (std::string_view(s.name) == "total") total_ = static_cast<const double*>(s.value);
    }
    if (!total_) throw std::logic_error("the generated network has no signal 'total'");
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

void BM_GeneratedNetwork(benchmark::State& state) {
  Generated generated;
  double t = 0;
  for (auto _ : state) {
    generated.step(t);
    t += kDt;
    benchmark::DoNotOptimize(generated);
  }
}
BENCHMARK(BM_GeneratedNetwork);

// Both compute the same: the sum of the joint positions after 2,000 steps agrees.
void BM_SameResult(benchmark::State& state) {
  for (auto _ : state) {
    Twin twin;
    Generated generated;
    double before_last = 0;
    for (int k = 0; k < 2000; ++k) {
      before_last = twin.total();
      twin.step(k * kDt);
      generated.step(k * kDt);
    }
    const double difference = std::fabs(generated.total_before_last_step() - before_last);
    if (difference > 1e-9 * (1 + std::fabs(before_last))) {
      state.SkipWithError("the generated network and its twin disagree");
    }
    state.counters["difference"] = difference;
  }
}
BENCHMARK(BM_SameResult)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
