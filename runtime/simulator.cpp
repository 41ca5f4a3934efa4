#include "runtime/simulator.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "runtime/name_suggestions.hpp"
#include "runtime/run_error.hpp"
#include "runtime/trace_writer.hpp"

namespace dyson::runtime {
namespace {

const char* describe(double value) {
  return std::isnan(value) ? "NaN" : "infinite";
}

// Guard the logged signals (STYLE.md, Runtime): name the signal, where it is defined, and when.
void check_signals(std::span<const SignalInfo> logged, double t) {
  for (const SignalInfo& signal : logged) {
    if (signal.type != SignalType::real) continue;
    const double value = *static_cast<const double*>(signal.value);
    if (!std::isfinite(value)) {
      throw RunError(fmt::format("signal '{}' ({}) is {} at t = {} s", signal.name, signal.location,
                                 describe(value), t));
    }
  }
}

}  // namespace

StepGrid make_step_grid(double until, double dt) {
  const double ratio = until / dt;
  // 2^53: beyond it k * dt no longer tells consecutive steps apart.
  if (!(ratio <= 9007199254740992.0)) {
    throw RunError(fmt::format("--until {} with --dt {} is too many steps", until, dt));
  }
  // until / dt is 10000.000000000002 for 10 / 1e-3: a whole number of steps up to rounding.
  const double nearest = std::round(ratio);
  const double steps =
      std::abs(ratio - nearest) <= 1e-9 * std::max(1.0, ratio) ? nearest : std::ceil(ratio);
  return {until, dt, static_cast<std::int64_t>(steps)};
}

std::vector<SignalInfo> select_signals(const Network& network, std::span<const std::string> names) {
  const std::span<const SignalInfo> all = network.signals();
  if (names.empty()) return {all.begin(), all.end()};
  std::vector<SignalInfo> selected;
  for (const std::string& name : names) {
    const auto found =
        std::find_if(all.begin(), all.end(), [&](const SignalInfo& s) { return name == s.name; });
    if (found == all.end()) {
      std::vector<std::string_view> known;
      for (const SignalInfo& s : all) known.push_back(s.name);
      throw RunError(fmt::format("--signals: unknown signal '{}'{} (--list-signals lists them)",
                                 name, did_you_mean(name, known)));
    }
    selected.push_back(*found);
  }
  return selected;
}

Simulator::Simulator(Network& network)
    : Simulator(network,
                network.plant() != nullptr ? load_plant_model(*network.plant()) : nullptr) {}

Simulator::Simulator(Network& network, std::unique_ptr<PlantModel> plant)
    : network_(network), plant_(std::move(plant)) {
  const PlantDescription* description = network_.plant();
  if ((description != nullptr) != (plant_ != nullptr)) {
    throw RunError(
        description != nullptr
            ? fmt::format("network '{}': plant '{}' has no model", network_.name(),
                          description->name)
            : fmt::format("network '{}' has no plant, but a model was given", network_.name()));
  }
  num_network_states_ = network_.num_states();
  const std::span<const char* const> names = network_.state_names();
  for (std::size_t i = 0; i < num_network_states_; ++i) {
    state_names_.push_back(i < names.size() ? names[i] : fmt::format("state {}", i));
  }
  if (plant_) {
    nq_ = plant_->num_positions();
    nv_ = plant_->num_velocities();
    if (nq_ != description->num_positions || nv_ != description->num_velocities) {
      throw RunError(fmt::format(
          "plant '{}': the model has nq = {}, nv = {}, but the network was compiled for "
          "nq = {}, nv = {}",
          description->name, nq_, nv_, description->num_positions, description->num_velocities));
    }
    const std::span<const std::string> joints = plant_->joint_names();
    for (const char* suffix : {"q", "v"}) {
      const std::size_t count = suffix[0] == 'q' ? nq_ : nv_;
      for (std::size_t i = 0; i < count; ++i) {
        const std::string joint = i < joints.size() ? joints[i] : fmt::format("{}", i);
        state_names_.push_back(fmt::format("{}.{}.{}", description->name, joint, suffix));
      }
    }
  }
  x_.resize(num_network_states_ + nq_ + nv_);
  dxdt_.resize(x_.size());
  tau_.resize(nv_);
  OdeSystem& state_equation = *this;
  integrator_ = std::make_unique<Rk4Integrator>(state_equation);
}

Simulator::~Simulator() = default;

void Simulator::rhs(double t, const double* x, double* dxdt) {
  const double* q = x + num_network_states_;
  const double* v = q + nq_;
  PlantIO io;
  if (plant_) {
    std::fill(tau_.begin(), tau_.end(), 0.0);
    io = {q, v, tau_.data()};
  }
  network_.evaluate(t, x, io);
  network_.derivatives(dxdt);
  if (plant_) {
    plant_->position_derivative(q, v, dxdt + num_network_states_);
    plant_->forward_dynamics(q, v, tau_.data(), dxdt + num_network_states_ + nq_);
  }
}

void Simulator::reset() {
  t_ = 0.0;
  network_.initial_state(x_.data());
  if (plant_) {
    double* q = x_.data() + num_network_states_;
    plant_->neutral_configuration(q);
    std::fill(q + nq_, q + nq_ + nv_, 0.0);
    network_.initial_plant_state(q, q + nq_);
  }
  network_.reset();
  check_state();
  if (plant_) {  // the plant's discrete state (contact anchors) starts afresh
    const double* q = x_.data() + num_network_states_;
    plant_->reset_discrete_state(q, q + nq_);
  }
  integrator_->reset(t_, x_.data());
  rhs(t_, x_.data(), dxdt_.data());
}

void Simulator::step_to(double t1) {
  // The signals at t_ have been seen (logged); now the discrete blocks step on them. If any
  // changed, the signals, and so k1, must be computed again with their new outputs.
  if (network_.update(t_, x_.data())) rhs(t_, x_.data(), dxdt_.data());
  // dxdt_ is f(t_, x_) from the evaluation whose signals were just logged: RK4's k1.
  integrator_->advance(t_, t1, x_.data(), dxdt_.data());
  t_ = t1;
  if (plant_) plant_->normalize_configuration(x_.data() + num_network_states_);
  check_state();
  if (plant_) {  // the step is accepted: the plant commits its discrete (contact) state
    const double* q = x_.data() + num_network_states_;
    plant_->end_step(q, q + nq_);
  }
  rhs(t_, x_.data(), dxdt_.data());
}

void Simulator::check_state() const {
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i])) {
      throw RunError(
          fmt::format("state '{}' is {} at t = {} s", state_names_[i], describe(x_[i]), t_));
    }
  }
}

RunResult Simulator::run(const StepGrid& grid, std::span<const SignalInfo> logged,
                         TraceWriter* trace) {
  network_.set_control_period(grid.dt);
  reset();
  check_signals(logged, t_);
  if (trace != nullptr) trace->write_row(t_);
  for (std::int64_t k = 1; k <= grid.steps; ++k) {
    step_to(grid.time(k));
    check_signals(logged, t_);
    if (trace != nullptr) trace->write_row(t_);
  }
  return {t_, grid.steps};
}

}  // namespace dyson::runtime
