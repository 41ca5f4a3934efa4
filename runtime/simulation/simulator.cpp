#include "runtime/simulation/simulator.hpp"

#include <optional>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "runtime/output/trace_writer.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/name_suggestions.hpp"
#include "runtime/simulation/stop_request.hpp"

namespace dyson::runtime::simulation {
namespace {

const char* describe(double value) {
  return std::isnan(value) ? "NaN" : "infinite";
}

// `signal` is `vector[k]` for a whole number k (not `p[0].der`, a signal of its own).
bool is_element_of(std::string_view signal, std::string_view vector) {
  if (signal.size() < vector.size() + 3 || !signal.starts_with(vector)) return false;
  const std::string_view index = signal.substr(vector.size());
  if (index.front() != '[' || index.back() != ']') return false;
  const std::string_view digits = index.substr(1, index.size() - 2);
  return std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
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

std::vector<SignalInfo> select_signals(const Network& network, std::span<const std::string> names,
                                       std::string_view option) {
  const std::span<const SignalInfo> all = network.signals();
  if (names.empty()) return {all.begin(), all.end()};
  std::vector<SignalInfo> selected;
  for (const std::string& name : names) {
    const auto found =
        std::find_if(all.begin(), all.end(), [&](const SignalInfo& s) { return name == s.name; });
    // A vector's name (DND `p: real[3]`) stands for its elements p[0], p[1], ... in order.
    const std::size_t before = selected.size();
    if (found == all.end()) {
      for (const SignalInfo& s : all) {
        if (is_element_of(s.name, name)) selected.push_back(s);
      }
    }
    if (found == all.end() && selected.size() == before) {
      std::vector<std::string_view> known;
      for (const SignalInfo& s : all) known.push_back(s.name);
      throw RunError(fmt::format("{}: unknown signal '{}'{} (--list-signals lists them)", option,
                                 name, did_you_mean(name, known)));
    }
    if (found != all.end()) selected.push_back(*found);
  }
  return selected;
}

std::int64_t control_period_steps(double control_dt, double dt) {
  if (control_dt == 0.0) return 1;
  if (!std::isfinite(control_dt) || control_dt < 0.0) {
    throw RunError(
        fmt::format("--control-dt {}: the control period must be a positive number of "
                    "seconds (0: every step)",
                    control_dt));
  }
  const double ratio = control_dt / dt;
  const double nearest = std::round(ratio);
  if (nearest < 1.0 || std::abs(ratio - nearest) > 1e-9 * nearest || nearest > 9007199254740992.0) {
    throw RunError(fmt::format(
        "--control-dt {} is not a whole multiple of --dt {}: the discrete blocks are updated at "
        "step boundaries",
        control_dt, dt));
  }
  return static_cast<std::int64_t>(nearest);
}

Simulator::Simulator(Network& network, const SimulatorSettings& settings)
    : Simulator(network,
                network.plant() != nullptr ? plant::load_plant_model(*network.plant()) : nullptr,
                settings) {}

Simulator::Simulator(Network& network, std::unique_ptr<plant::PlantModel> plant,
                     const SimulatorSettings& settings)
    : network_(network), plant_(std::move(plant)), settings_(settings) {
  if (settings_.control_period < 1) throw RunError("the control period must be at least one step");
  const PlantDescription* description = network_.plant();
  if ((description != nullptr) != (plant_ != nullptr)) {
    throw RunError(
        description != nullptr
            ? fmt::format("network '{}': plant '{}' has no model", network_.name(),
                          description->name)
            : fmt::format("network '{}' has no plant, but a model was given", network_.name()));
  }
  num_network_states_ = network_.num_states();
  num_zero_crossings_ = network_.num_zero_crossings();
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
  if (plant_) {
    if (plant_->num_measurements() != description->num_measurements) {
      throw RunError(fmt::format(
          "plant '{}': the model measures {} sensors, but the network "
          "reads {}",
          description->name, plant_->num_measurements(), description->num_measurements));
    }
    measurements_.resize(plant_->num_measurements());
  }
  const bool fixed_step = settings_.solver.kind == solver::SolverKind::rk4 ||
                          settings_.solver.kind == solver::SolverKind::euler;
  if (fixed_step && network_.num_time_events() > 0) {
    time_events_ = TimeEvents(num_zero_crossings_);
    crossings_.resize(num_zero_crossings_);
  }
  solver::OdeSystem& state_equation = *this;
  integrator_ = solver::make_integrator(state_equation, settings_.solver);
}

Simulator::~Simulator() = default;

void Simulator::evaluate(double t, const double* x) {
  const double* q = x + num_network_states_;
  const double* v = q + nq_;
  PlantIO io;
  if (plant_) {
    std::fill(tau_.begin(), tau_.end(), 0.0);
    if (!measurements_.empty()) plant_->measure(q, v, measurements_.data());
    io = {q, v, tau_.data(), measurements_.data()};
  }
  network_.evaluate(t, x, io);
}

void Simulator::rhs(double t, const double* x, double* dxdt) {
  evaluate(t, x);
  network_.derivatives(dxdt);
  if (plant_) {
    const double* q = x + num_network_states_;
    const double* v = q + nq_;
    plant_->position_derivative(q, v, dxdt + num_network_states_);
    plant_->forward_dynamics(q, v, tau_.data(), dxdt + num_network_states_ + nq_);
  }
}

void Simulator::roots(double t, const double* x, double* g) {
  evaluate(t, x);
  network_.zero_crossings(g);
}

void Simulator::position_derivative(const double* q, const double* v, double* dqdt) {
  plant_->position_derivative(q, v, dqdt);
}

void Simulator::reset() {
  t_ = 0.0;
  failure_hint_.clear();
  last_state_magnitude_ = 0.0;
  if (event_pending_) network_.set_crossing_directions(nullptr);
  event_pending_ = false;
  steps_ = 0;
  last_update_time_ = -1.0;
  network_.initial_state(x_.data());
  if (plant_) {
    double* q = x_.data() + num_network_states_;
    plant_->neutral_configuration(q);
    std::fill(q + nq_, q + nq_ + nv_, 0.0);
    network_.initial_plant_state(q, q + nq_);
  }
  network_.reset();
  // A new iteration: eligibilities and held outputs start again, the weights stay.
  for (Learner* learner : network_.learners()) learner->begin_iteration();
  check_state();
  if (plant_) {  // the plant's discrete state (contact anchors) starts afresh
    const double* q = x_.data() + num_network_states_;
    plant_->reset_discrete_state(q, q + nq_);
  }
  integrator_->reset(t_, x_.data());
  rhs(t_, x_.data(), dxdt_.data());
}

bool Simulator::update_discrete_state(bool periodic) {
  // One update() per instant: a second would advance pre() and the timers twice.
  const bool again = t_ == last_update_time_;
  last_update_time_ = t_;
  bool changed = !again && network_.update(t_, x_.data(), periodic);
  if (event_pending_) {
    // The event's instant is past: its comparisons read as computed again.
    network_.set_crossing_directions(nullptr);
    event_pending_ = false;
    changed = true;
  }
  if (!changed) return false;
  // The discrete outputs (and so f) or the states jumped: evaluate again, restart the integrator.
  rhs(t_, x_.data(), dxdt_.data());
  integrator_->reset(t_, x_.data());
  return true;
}

void Simulator::end_plant_step() {
  if (!plant_) return;
  // The step is accepted: the plant commits its discrete (contact) state.
  const double* q = x_.data() + num_network_states_;
  plant_->end_step(q, q + nq_);
}

bool Simulator::stop_signalled() const {
  return (stop_.fail != nullptr && *stop_.fail) || (stop_.succeed != nullptr && *stop_.succeed);
}

bool Simulator::log_event() {
  check_signals();
  // A stop here ends the run at this instant, and run() logs its row.
  if (stop_signalled()) return true;
  if (trace_ != nullptr && settings_.event_rows) trace_->write_event_row(t_);
  if (recorder_ != nullptr) recorder_->record(t_, x_);
  return false;
}

void Simulator::step_to(double t1) {
  // The signals at t_ have been seen (logged); now the discrete blocks step on them, if this
  // step starts a control period or an event was located at its start.
  const bool control_instant = steps_ % settings_.control_period == 0;
  if (control_instant || event_pending_) update_discrete_state(control_instant);
  ++steps_;
  while (true) {
    // A fixed-step solver ends the step at the next timer inside it (from the crossings of the
    // last evaluation, at t_ and with the discrete state that holds until then).
    double until = t1;
    const int* timed = nullptr;
    bool due_at_end = false;
    if (!time_events_.empty()) {
      network_.zero_crossings(crossings_.data());
      network_.crossing_time_rates(time_events_.rates());
      if (time_events_.next(t_, t1, crossings_.data())) {
        until = time_events_.instant();
        timed = time_events_.directions();
      }
      due_at_end = time_events_.due_at_end();
    }
    // dxdt_ is f(t_, x_) from the last evaluation: RK4's k1.
    solver::StepEnd end = integrator_->advance(t_, until, x_.data(), dxdt_.data());
    if (timed != nullptr) end = {until, true, timed};
    t_ = end.time;
    if (plant_) plant_->normalize_configuration(x_.data() + num_network_states_);
    check_state();
    end_plant_step();
    if (end.event) {
      // A zero crossing located inside the step (or at its end): the signals there read each
      // comparison that crossed as just past its crossing, and the discrete blocks step on them.
      ++events_;
      event_pending_ = true;
      network_.set_crossing_directions(end.roots);
    }
    rhs(t_, x_.data(), dxdt_.data());
    if (due_at_end) time_events_at_step_end();
    if (!end.event || t_ >= t1) break;
    if (log_event()) return;
    if (!update_discrete_state(false)) integrator_->reset(t_, x_.data());
  }
}

void Simulator::time_events_at_step_end() {
  network_.zero_crossings(crossings_.data());
  const bool force = time_events_.force_at_end(crossings_.data());
  // A timer that has run out by t1 is stepped there anyway, unless t1 starts no control period.
  if (!force && steps_ % settings_.control_period == 0) return;
  ++events_;
  event_pending_ = true;
  if (!force) return;
  network_.set_crossing_directions(time_events_.directions());
  rhs(t_, x_.data(), dxdt_.data());
}

// A divergence is the mark of a network too stiff for the solver: an explicit method is unstable
// once dt exceeds about 2.8 / |lambda| (RK4) or 2 / |lambda| (Euler), and the states then grow
// by a factor each step until they overflow. So the hint needs the states to have been past
// kDivergedMagnitude at the last step that was still finite, and the blow-up to come soon after
// the start (within the first tenth of the run, or its first 500 steps): a NaN from a formula
// (0 / 0, the log of 0), or at t = 0, has another cause and gets no hint.
void Simulator::set_failure_hint() {
  constexpr double kDivergedMagnitude = 1e100;
  constexpr std::int64_t kEarlySteps = 500;
  const bool early =
      t_ > 0.0 && run_until_ > 0.0 && (t_ <= 0.1 * run_until_ || steps_ <= kEarlySteps);
  const solver::SolverKind kind = settings_.solver.kind;
  if (!early || !(last_state_magnitude_ > kDivergedMagnitude) ||
      kind == solver::SolverKind::cvode_bdf) {
    return;
  }
  const std::string what = fmt::format("the states grew to {:.1e} in {} steps (t = {} s)",
                                       last_state_magnitude_, steps_, t_);
  failure_hint_ = kind == solver::SolverKind::cvode_adams
                      ? fmt::format(
                            "{}: a stiff network (a large gain) makes cvode-adams diverge; try "
                            "--solver cvode-bdf, which is made for stiff networks",
                            what)
                      : fmt::format(
                            "{}: a stiff network (a large gain) makes {} diverge; try a smaller "
                            "--dt (now {} s) or --solver cvode-bdf",
                            what, solver::solver_name(kind), run_dt_);
}

void Simulator::check_state() {
  double magnitude = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i])) {
      set_failure_hint();
      throw RunError(
          fmt::format("state '{}' is {} at t = {} s", state_names_[i], describe(x_[i]), t_));
    }
    magnitude = std::max(magnitude, std::abs(x_[i]));
  }
  last_state_magnitude_ = magnitude;
}

// Guard every real signal (STYLE.md, Runtime): name the signal, where it is defined, and when.
void Simulator::check_signals() {
  for (const SignalInfo& signal : network_.signals()) {
    if (signal.type != SignalType::real) continue;
    const double value = *static_cast<const double*>(signal.value);
    if (!std::isfinite(value)) {
      set_failure_hint();
      throw RunError(fmt::format("signal '{}' ({}) is {} at t = {} s", signal.name, signal.location,
                                 describe(value), t_));
    }
  }
}

void Simulator::prepare(double dt) {
  network_.set_control_period(static_cast<double>(settings_.control_period) * dt);
  network_.reset();
}

RunResult Simulator::run(const StepGrid& grid, output::TraceWriter* trace, StopSignals stop,
                         StepObserver* observer, StateRecorder* recorder) {
  const auto stopped = [&](std::int64_t k) -> std::optional<RunResult> {
    if (stop.fail != nullptr && *stop.fail) return RunResult{t_, k, true, false};
    if (stop.succeed != nullptr && *stop.succeed) return RunResult{t_, k, false, true};
    return std::nullopt;
  };
  network_.set_control_period(static_cast<double>(settings_.control_period) * grid.dt);
  // step_to() logs and stops at events through these, for this run only.
  struct Detach {
    Simulator& simulator;
    ~Detach() {
      simulator.trace_ = nullptr;
      simulator.recorder_ = nullptr;
      simulator.stop_ = {};
      simulator.run_until_ = 0.0;
    }
  } detach{*this};
  trace_ = trace;
  recorder_ = recorder;
  stop_ = stop;
  run_until_ = grid.until;
  run_dt_ = grid.dt;
  reset();
  check_signals();
  if (trace != nullptr) trace->write_row(t_);
  if (recorder != nullptr) recorder->record(t_, x_);
  if (const auto result = stopped(0)) return *result;
  for (std::int64_t k = 1; k <= grid.steps; ++k) {
    // A SIGINT or SIGTERM since the last step: the step just logged is the last good one.
    if (const int signal = stop_requested(); signal != 0) {
      throw RunStopped(signal, fmt::format("stopped by {} at t = {} s", signal_name(signal), t_));
    }
    step_to(grid.time(k));
    check_signals();
    if (trace != nullptr) trace->write_row(t_);
    if (recorder != nullptr) recorder->record(t_, x_);
    if (observer != nullptr) observer->after_step(t_);
    if (const auto result = stopped(k)) return *result;
  }
  return {t_, grid.steps, false, false};
}

}  // namespace dyson::runtime::simulation
