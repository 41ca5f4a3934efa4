#include "runtime/fox_unit.hpp"

#include "runtime/run_error.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace dyson::runtime {
namespace {

// Rebase the lazy accumulators before c^(k-B) falls below this: their differences then lose at
// most 4 of double's 16 digits.
constexpr double rebase_decay = 1e-4;
constexpr std::int64_t max_rebase_period = 4096;

void check(bool ok, const std::string& unit, const std::string& message) {
  if (!ok) throw std::invalid_argument("FOX unit '" + unit + "': " + message);
}

CmacAddressing make_addressing(const std::string& name, const FoxConfig& config) {
  try {
    return CmacAddressing(config.inputs, config.num_association_units, config.num_weights,
                          config.seed, config.displacements);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("FOX unit '" + name + "': " + error.what());
  }
}

FoxConfig checked(const std::string& name, FoxConfig config) {
  check(std::isfinite(config.dt) && config.dt > 0.0, name, "dt must be positive");
  check(std::isfinite(config.time_constant) && config.time_constant > 0.0, name,
        "the eligibility time constant (t_max) must be positive");
  check(std::isfinite(config.alpha2) && config.alpha2 >= 0.0, name, "alpha2 must be >= 0");
  check(std::isfinite(config.beta) && config.beta >= 0.0, name, "beta must be >= 0");
  check(!config.alpha1 || (std::isfinite(*config.alpha1) && *config.alpha1 >= 0.0), name,
        "alpha1 must be >= 0");
  check(!std::isnan(config.output_min) && !std::isnan(config.output_max) &&
            config.output_min <= config.output_max,
        name, "output_min must not exceed output_max");
  return config;
}

}  // namespace

FoxUnit::FoxUnit(std::string name, FoxConfig config)
    : name_(std::move(name)),
      config_(checked(name_, std::move(config))),
      addressing_(make_addressing(name_, config_)),
      filter_(config_.profile, config_.time_constant, config_.dt),
      alpha1_(config_.alpha1.value_or(0.01 * config_.alpha2)),
      weights_(config_.num_weights, 0.0),
      traces_(config_.num_weights),
      quantised_(config_.inputs.size(), 0),
      cells_(config_.inputs.size() * config_.num_association_units, 0),
      dirty_(config_.num_association_units, 0),
      addressed_(config_.num_association_units),
      active_(config_.num_association_units),
      multiplicity_(config_.num_association_units) {
  traced_.reserve(config_.num_weights);
  std::size_t num_buckets = 2;
  bucket_shift_ = 63;
  while (num_buckets < 2 * addressed_.size()) num_buckets *= 2, --bucket_shift_;
  buckets_.assign(num_buckets, -1);
  rebase_period_ = std::clamp<std::int64_t>(
      static_cast<std::int64_t>(std::log(1.0 / rebase_decay) / filter_.h()), 1, max_rebase_period);
  c_pow_.resize(rebase_period_ + 1);
  c_pow_inv_.resize(rebase_period_ + 1);
  for (std::int64_t n = 0; n <= rebase_period_; ++n) {
    c_pow_[n] = std::exp(-static_cast<double>(n) * filter_.h());
    c_pow_inv_[n] = 1.0 / c_pow_[n];
  }
}

void FoxUnit::address(const double* inputs) {
  // Only the association units whose cell p_ij changed are re-hashed: with d_ij in 0..n_a-1,
  // p_ij = b_j + [r_j + d_ij >= n_a] for q_j = b_j n_a + r_j, so one quantum of input j moves
  // about one unit's cell (docs/fox.md, "Implementation").
  const std::size_t ny = quantised_.size();
  const int na = addressing_.num_association_units();
  const bool all = !quantised_valid_;
  bool changed = all;
  for (std::size_t j = 0; j < ny; ++j) {
    const int q = addressing_.quantise(j, inputs[j]);
    if (!all && q == quantised_[j]) continue;
    quantised_[j] = q;
    changed = true;
    const int b = q / na, r = q - b * na;
    for (int i = 0; i < na; ++i) {
      const int p = b + (r + addressing_.displacement(i, j) >= na ? 1 : 0);
      int& cell = cells_[static_cast<std::size_t>(i) * ny + j];
      dirty_[i] |= static_cast<std::uint8_t>(p != cell);
      cell = p;
    }
  }
  if (!changed) return;  // same cells: the addressed weights are those of the last step
  quantised_valid_ = true;
  bool moved = false;
  for (int i = 0; i < na; ++i) {
    if (!dirty_[i] && !all) continue;
    dirty_[i] = 0;
    moved = true;
    addressed_[i] = addressing_.weight_index(i, &cells_[static_cast<std::size_t>(i) * ny]);
  }
  if (!moved) return;  // q changed within every unit's cell
  // Two association units may hash to one weight: it is then active with multiplicity 2. The
  // active weights are kept in their units' order (the order of the output's sum).
  std::fill(buckets_.begin(), buckets_.end(), -1);
  const std::size_t mask = buckets_.size() - 1;
  num_active_ = 0;
  for (std::uint32_t w : addressed_) {
    std::size_t b = static_cast<std::size_t>((w * 0x9e3779b97f4a7c15ULL) >> bucket_shift_);
    while (buckets_[b] >= 0 && active_[buckets_[b]] != w) b = (b + 1) & mask;
    if (buckets_[b] < 0) {
      buckets_[b] = static_cast<std::int32_t>(num_active_);
      active_[num_active_] = w;
      multiplicity_[num_active_++] = 1;
    } else {
      ++multiplicity_[buckets_[b]];
    }
  }
}

double FoxUnit::output(const double* inputs, bool sample) {
  if (config_.sample_and_hold && sampled_ && !sample) return output_;
  address(inputs);
  double x = 0.0;
  for (std::size_t a = 0; a < num_active_; ++a) {
    catch_up(active_[a]);
    x += multiplicity_[a] * weights_[active_[a]];
  }
  raw_output_ = x;
  output_ = std::clamp(x, config_.output_min, config_.output_max);
  sampled_ = true;
  return output_;
}

void FoxUnit::learn(double error, bool gate) {
  if (!learning_) return;
  // The gate g(t): 1 while true, or a unit impulse (1/dt for one step) at a rising edge.
  double g = 0.0;
  if (config_.gate_trigger == FoxGateTrigger::level)
    g = gate ? 1.0 : 0.0;
  else
    g = gate && !previous_gate_ ? 1.0 / config_.dt : 0.0;
  previous_gate_ = gate;
  const bool gate_error = config_.gating == FoxGating::error;
  const double drive = gate_error ? 1.0 : g;
  // The training signal r = gamma (alpha2 e - beta x): learning plus output limiting.
  const double r = (gate_error ? g : 1.0) * (config_.alpha2 * error - config_.beta * output_);
  const double overshoot = raw_output_ - output_;  // nonzero only while the output is clamped
  const double dt = config_.dt;

  // The accumulators after this step: every traced weight not addressed now gets r's share
  // lazily from them (catch_up); the addressed ones are trained directly below.
  const std::int64_t offset = step_ - base_;
  const double next_p = p_ + r * c_pow_[offset];
  const double next_q = q_ + r * static_cast<double>(offset) * c_pow_[offset];

  for (std::size_t a = 0; a < num_active_; ++a) {
    const std::uint32_t w = active_[a];
    const double m = multiplicity_[a];
    weights_[w] -= alpha1_ * overshoot * m * dt;  // overshoot learning: immediate, no eligibility
    Trace& t = traces_[w];
    if (t.slot < 0) {
      if (drive == 0.0) continue;  // never driven: no eligibility to keep
      t = Trace{};
      t.slot = static_cast<std::int32_t>(traced_.size());
      traced_.push_back(w);  // within the capacity reserved at construction (n_w)
    } else {
      catch_up(w);
    }
    weights_[w] += dt * r * t.state.xi;  // dw = alpha2 e xi dt (+ output limiting), xi at t_k
    filter_.advance(t.state, m * drive);
    t.step = step_ + 1;
    t.p = next_p;
    t.q = next_q;
  }
  p_ = next_p;
  q_ = next_q;
  ++step_;
  if (step_ - base_ >= rebase_period_) rebase();
}

void FoxUnit::catch_up(std::uint32_t weight) {
  Trace& t = traces_[weight];
  if (t.slot < 0 || t.step == step_) return;
  // Steps t.step .. step_-1 passed without this weight being addressed: its eligibility decayed
  // freely, xi_m = c^(m-s) (xi_s + (m-s) h stage_s), and it was trained with sum r_m xi_m dt.
  const std::int64_t n = step_ - t.step;
  const std::int64_t offset = t.step - base_;
  const double dp = p_ - t.p;
  const double dq = q_ - t.q;
  const double s0 = dp * c_pow_inv_[offset];  // sum r_m c^(m-s)
  const double s1 = (dq - static_cast<double>(offset) * dp) * c_pow_inv_[offset];  // (m-s) c^..
  weights_[weight] += config_.dt * (t.state.xi * s0 + filter_.h() * t.state.stage * s1);
  filter_.decay(t.state, n, c_pow_[n]);
  t.step = step_;
  t.p = p_;
  t.q = q_;
}

void FoxUnit::catch_up_all() {
  for (std::uint32_t w : traced_) catch_up(w);
}

void FoxUnit::rebase() {
  // Bring every trace to this step, drop the negligible ones, and restart the accumulators.
  std::size_t i = 0;
  while (i < traced_.size()) {
    const std::uint32_t w = traced_[i];
    catch_up(w);
    Trace& t = traces_[w];
    if (std::abs(t.state.xi) < drop_threshold && std::abs(t.state.stage) < drop_threshold) {
      t = Trace{};
      const std::uint32_t last = traced_.back();
      traced_.pop_back();
      if (last != w) {
        traced_[i] = last;
        traces_[last].slot = static_cast<std::int32_t>(i);
      }
      continue;
    }
    t.p = 0.0;
    t.q = 0.0;
    ++i;
  }
  base_ = step_;
  p_ = 0.0;
  q_ = 0.0;
}

void FoxUnit::clear_traces() {
  for (std::uint32_t w : traced_) traces_[w] = Trace{};
  traced_.clear();
  step_ = 0;
  base_ = 0;
  p_ = 0.0;
  q_ = 0.0;
}

double FoxUnit::eligibility(std::uint32_t weight) const {
  const Trace& t = traces_.at(weight);
  if (t.slot < 0) return 0.0;
  EligibilityState state = t.state;
  filter_.decay(state, step_ - t.step, c_pow_[step_ - t.step]);
  return state.xi;
}

std::span<double> FoxUnit::weights() {
  catch_up_all();
  return weights_;
}

void FoxUnit::begin_iteration() {
  catch_up_all();  // errors already seen still train the weights they were eligible for
  clear_traces();
  sampled_ = false;
  previous_gate_ = false;
  quantised_valid_ = false;
  num_active_ = 0;
  output_ = 0.0;
  raw_output_ = 0.0;
}

void FoxUnit::set_learning(bool enabled) {
  catch_up_all();
  clear_traces();
  learning_ = enabled;
}

std::unique_ptr<FoxUnit> make_fox_unit(std::string name, FoxConfig config) {
  if (!(config.dt > 0.0)) {
    throw std::logic_error("FOX unit '" + name + "' built before the control period was set");
  }
  try {
    return std::make_unique<FoxUnit>(std::move(name), std::move(config));
  } catch (const std::invalid_argument& e) {
    throw RunError(e.what());
  }
}

}  // namespace dyson::runtime
