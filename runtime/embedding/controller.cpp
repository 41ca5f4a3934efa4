#include "runtime/embedding/controller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "runtime/run_error.hpp"
#include "runtime/simulation/name_suggestions.hpp"
#include "runtime/simulation/parameter_overrides.hpp"
#include "runtime/solver/integrator.hpp"
#include "runtime/training/checkpoint.hpp"

namespace dyson::runtime::embedding {

// The network's own continuous states with the previous step's sensors held: what step()
// integrates from one step's time to the next.
class Controller::HeldSensors final : public solver::OdeSystem {
 public:
  explicit HeldSensors(Controller& controller) : c_(controller) {}
  std::size_t size() const override { return c_.x_.size(); }
  void rhs(double t, const double* x, double* dxdt) override {
    c_.evaluate_at(t, x, c_.q_held_.data(), c_.v_held_.data(), c_.measurements_held_.data());
    c_.network_->derivatives(dxdt);
  }

 private:
  Controller& c_;
};

Controller::Controller(std::unique_ptr<Network> network) : network_(std::move(network)) {
  if (!network_) throw RunError("Controller: no network (dyson_make_network() returned null)");
  if (const PlantDescription* plant = network_->plant()) {
    q_.resize(plant->num_positions);
    v_.resize(plant->num_velocities);
    tau_.resize(plant->num_velocities);
    measurements_.resize(plant->num_measurements);
  }
  q_held_ = q_;
  v_held_ = v_;
  measurements_held_ = measurements_;
  x_.resize(network_->num_states());
  held_ = std::make_unique<HeldSensors>(*this);
  rk4_ = std::make_unique<solver::Rk4Integrator>(*held_);
}

Controller::~Controller() = default;

void Controller::set_parameter(std::string_view name, double value) {
  // ParameterOverrides reads "NAME=VALUE" up to the first '=', which no DND name holds.
  if (name.empty() || name.find('=') != std::string_view::npos) {
    throw RunError(fmt::format("set_parameter: '{}' is not a parameter name", name));
  }
  // fmt's shortest round-trip form: the text parses back to the same double.
  std::string assignment = fmt::format("{}={}", name, value);
  const auto same = [&](const std::string& a) {
    return a.size() > name.size() && a.compare(0, name.size(), name) == 0 && a[name.size()] == '=';
  };
  const auto existing = std::find_if(assignments_.begin(), assignments_.end(), same);
  if (existing != assignments_.end()) {
    *existing = std::move(assignment);
  } else {
    assignments_.push_back(std::move(assignment));
  }
}

void Controller::start(double control_period) {
  if (!(control_period > 0.0) || !std::isfinite(control_period)) {
    throw RunError(fmt::format("start: the control period {} s is not positive", control_period));
  }
  simulation::ParameterOverrides overrides(assignments_);
  network_->bind_parameters(overrides);
  overrides.check_all_used();
  bound_.clear();
  for (const auto& p : overrides.parameters()) bound_.push_back({p.name, p.value});
  period_ = control_period;
  network_->set_control_period(period_);
  network_->initial_state(x_.data());
  // Joints without q0 / v0 start at zero.
  std::fill(q_.begin(), q_.end(), 0.0);
  std::fill(v_.begin(), v_.end(), 0.0);
  if (network_->plant() != nullptr) network_->initial_plant_state(q_.data(), v_.data());
  network_->reset();
  for (Learner* learner : network_->learners()) learner->begin_iteration();
  stepped_ = false;
}

double Controller::parameter(std::string_view name) const {
  for (const Bound& b : bound_) {
    if (b.name == name) return b.value;
  }
  std::vector<std::string_view> known;
  for (const Bound& b : bound_) known.push_back(b.name);
  throw RunError(
      fmt::format("unknown parameter '{}'{}", name, simulation::did_you_mean(name, known)));
}

std::span<const plant::MeasurementRequest> Controller::measurement_requests() const {
  const PlantDescription* plant = network_->plant();
  if (plant == nullptr || plant->measurements == nullptr) return {};
  return {plant->measurements, plant->num_measurements};
}

void Controller::evaluate_at(double t, const double* x, const double* q, const double* v,
                             const double* measurements) {
  PlantIO io;
  if (network_->plant() != nullptr) {
    std::fill(tau_.begin(), tau_.end(), 0.0);
    io = {q, v, tau_.data(), measurements};
  }
  network_->evaluate(t, x, io);
}

std::span<const double> Controller::evaluate(double t) {
  evaluate_at(t, x_.data(), q_.data(), v_.data(), measurements_.data());
  return tau_;
}

void Controller::derivatives(std::span<double> dxdt) const {
  if (dxdt.size() != x_.size()) {
    throw RunError(fmt::format("derivatives: {} values for {} states", dxdt.size(), x_.size()));
  }
  network_->derivatives(dxdt.data());
}

bool Controller::update(double t) {
  return network_->update(t, x_.data(), true);
}

std::span<const double> Controller::step(double t) {
  if (stepped_) {
    if (!(t > t_previous_)) {
      throw RunError(
          fmt::format("step: t = {} s does not follow the last step's {} s", t, t_previous_));
    }
    if (!x_.empty()) rk4_->advance(t_previous_, t, x_.data(), nullptr);
  }
  evaluate(t);
  if (update(t)) evaluate(t);
  std::copy(q_.begin(), q_.end(), q_held_.begin());
  std::copy(v_.begin(), v_.end(), v_held_.begin());
  std::copy(measurements_.begin(), measurements_.end(), measurements_held_.begin());
  t_previous_ = t;
  stepped_ = true;
  return tau_;
}

const SignalInfo& Controller::find_signal(std::string_view name, SignalType type) const {
  std::vector<std::string_view> known;
  for (const SignalInfo& s : network_->signals()) {
    if (s.name == name) {
      if (s.type != type) {
        throw RunError(fmt::format("signal '{}' is {}, not {}", name,
                                   s.type == SignalType::real ? "real" : "boolean",
                                   type == SignalType::real ? "real" : "boolean"));
      }
      return s;
    }
    known.push_back(s.name);
  }
  throw RunError(fmt::format("unknown signal '{}'{}", name, simulation::did_you_mean(name, known)));
}

const double* Controller::signal(std::string_view name) const {
  return static_cast<const double*>(find_signal(name, SignalType::real).value);
}

const bool* Controller::boolean_signal(std::string_view name) const {
  return static_cast<const bool*>(find_signal(name, SignalType::boolean).value);
}

void Controller::save_weights(const std::string& path) {
  training::save_checkpoint(path, *network_, {});
}

std::string Controller::load_weights(const std::string& path) {
  std::string warning;
  training::load_checkpoint(path, *network_, &warning, /*weights_only=*/true);
  return warning;
}

}  // namespace dyson::runtime::embedding
