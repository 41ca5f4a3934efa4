// The simulation kernel: a network, its plant, one state vector, an integrator, a trace.
//
// The state vector is x = [network continuous states | plant q (nq) | plant v (nv)]. The network
// holds no state of its own between evaluations (its continuous states are in x), so a run is
// fully determined by the parameters, the initial state and the step grid: identical inputs give
// bit-identical traces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/network.hpp"
#include "runtime/plant/plant_model.hpp"
#include "runtime/simulation/time_events.hpp"
#include "runtime/solver/integrator.hpp"

namespace dyson::runtime::output {
class TraceWriter;
}  // namespace dyson::runtime::output

namespace dyson::runtime::simulation {

// The output times t_k = k dt for k < steps, and t_steps = until exactly. Times are computed as
// k * dt, never accumulated, so that step 10000 of 1e-3 lands on 10 and not 10 +- 1e-12. When
// until is not a multiple of dt (beyond rounding), the last step is shorter.
struct StepGrid {
  double until = 0.0;
  double dt = 0.0;
  std::int64_t steps = 0;

  double time(std::int64_t k) const { return k >= steps ? until : static_cast<double>(k) * dt; }
};
// Throws RunError if the grid would have more than 2^53 steps.
StepGrid make_step_grid(double until, double dt);

// The signals to log: all of the network's, or those named (in that order; a vector's name
// stands for its elements `p[0]`, `p[1]`, ...). Throws RunError for an unknown name, naming
// `option` and listing the nearest names.
std::vector<SignalInfo> select_signals(const Network& network, std::span<const std::string> names,
                                       std::string_view option = "--signals");

struct RunResult {
  double final_time = 0.0;
  std::int64_t steps = 0;
  bool failed = false;     // stopped early because the failure signal became true
  bool succeeded = false;  // stopped early because the success signal became true
};

// Boolean signals that end a run early (training_run's --fail-when and --succeed-when).
struct StopSignals {
  const bool* fail = nullptr;
  const bool* succeed = nullptr;
};

// Told the time after every step of a run; must not allocate.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void after_step(double t) = 0;
};

// Told the state at t = 0 and after every step of a run (the recording: runtime/recording); must
// not allocate.
class StateRecorder {
 public:
  virtual ~StateRecorder() = default;
  // x = [network states | plant q | plant v].
  virtual void record(double t, std::span<const double> x) = 0;
};

struct SimulatorSettings {
  solver::SolverSettings solver;
  // The discrete blocks' sample period in steps of the grid: update() runs at the start of every
  // control_period-th step (t = 0, T, 2T, ...), and at every located event. 1: every step.
  std::int64_t control_period = 1;
  // The trace gets a row at each event located between grid times (CVODE), showing the signals
  // there before the discrete blocks step.
  bool event_rows = true;
};

// The control period in steps: --control-dt over --dt, which must be a whole number (up to
// rounding); control_dt = 0 means every step. Throws RunError otherwise.
std::int64_t control_period_steps(double control_dt, double dt);

class Simulator final : private solver::OdeSystem {
 public:
  // Loads the network's plant (if it has one) with the dynamics library. Call after
  // `network.bind_parameters()`: the initial state may depend on parameters.
  explicit Simulator(Network& network, const SimulatorSettings& settings = {});
  // With a given plant model (tests, or a plant loaded elsewhere); null iff the network has none.
  Simulator(Network& network, std::unique_ptr<plant::PlantModel> plant,
            const SimulatorSettings& settings = {});
  ~Simulator() override;
  // The integrator holds a reference to this object (its state equation).
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Tells the network its control period (control_period steps of dt) and resets it once, so
  // that its learning blocks exist (generated code builds them at the first reset) before
  // checkpoints are loaded into them. run() does the same by itself.
  void prepare(double dt);
  // Starts an iteration: t = 0, x the initial state, the network's discrete state reset, every
  // learner told `begin_iteration()` (its weights stay), the plant's discrete state afresh, the
  // integrator re-initialised; then evaluates the network at t = 0.
  void reset();
  // One step of the grid from the current time to t1: update() first if a control instant is due,
  // then the integration, then an evaluation at (t1, x), so that afterwards the network's signals
  // are those at t1. With CVODE, every event located inside the step stops the integration
  // there: the plant ends its step, the network is evaluated at the event time with the
  // comparisons that crossed just past their crossing (Network::set_crossing_directions), the
  // trace gets a row there (run(), SimulatorSettings::event_rows), and update() steps the
  // discrete blocks before CVODE is re-initialised and goes on to t1. Should a stop signal of
  // run() hold at the event, the step ends there. An event at t1 itself is update()d at the start
  // of the next step, like a grid time. Under RK4 and Euler the same holds for time events
  // (time_events.hpp): the step ends at each timer's instant inside it, and goes on from there
  // after update(). Throws RunError naming the first non-finite state.
  // Allocates nothing.
  void step_to(double t1);

  // Tells the network its control period, reset(), then steps over the grid, logging at t = 0 and
  // after every step (to `trace` if not null; the trace's columns are read through their pointers).
  // Stops with a RunError if a state or any real signal of the network is not finite (the states
  // are checked after every step and every event, the signals at every grid time). The run stops
  // at the first grid time or located event where a stop signal is true (that row is still
  // logged; failure wins when both are). `observer`, if not null, is told the time after every step
  // (a progress display). `recorder`, if not null, is told the state where the trace logs a row
  // (before the trace's own --trace-every thinning), and at every located event, and decides
  // itself which instants it keeps. A stop request (stop_request.hpp: SIGINT, SIGTERM) is polled
  // before every step and ends the run with a RunStopped; the rows and records up to then are the
  // last good step's.
  RunResult run(const StepGrid& grid, output::TraceWriter* trace, StopSignals stop = {},
                StepObserver* observer = nullptr, StateRecorder* recorder = nullptr);

  double time() const { return t_; }
  // The plant (null for a network without one).
  plant::PlantModel* plant() const { return plant_.get(); }
  std::span<const double> state() const { return x_; }
  // One name per entry of x: the network's state names, then "plant.<joint>.q" and ".v".
  std::span<const std::string> state_names() const { return state_names_; }
  // Events located (and update()s called for them) since construction.
  std::int64_t events() const { return events_; }
  // After run() stopped because a state or signal stopped being finite soon after the start,
  // the states having grown past 1e100 before (a divergence), under a solver that a stiff
  // network (a large gain) makes diverge: what to try (a smaller --dt or --solver cvode-bdf).
  // Empty otherwise; reset() clears it.
  const std::string& failure_hint() const { return failure_hint_; }

 private:
  // OdeSystem: the network and the plant as one ODE, with the network's zero crossings.
  std::size_t size() const override { return x_.size(); }
  void rhs(double t, const double* x, double* dxdt) override;
  std::size_t num_roots() const override { return num_zero_crossings_; }
  void roots(double t, const double* x, double* g) override;
  Mechanics mechanics() const override { return {num_network_states_, nq_, nv_}; }
  void position_derivative(const double* q, const double* v, double* dqdt) override;
  std::string state_name(std::size_t i) const override { return state_names_[i]; }

  void evaluate(double t, const double* x);
  // update() at the current time, unless it already ran at this very time (an event at a grid
  // time); re-evaluates and re-initialises the integrator if anything changed.
  bool update_discrete_state(bool periodic);
  // At an event: the trace row there (when asked for), and whether a stop signal holds.
  bool log_event();
  bool stop_signalled() const;
  // At a step's end: the time events due there that rounding left a hair short are forced past
  // their crossing, and one due at a time that starts no control period still gets its update().
  void time_events_at_step_end();
  // Throw a RunError naming the first value that is not finite (after failure_hint_ is set).
  void check_state();
  void check_signals();
  void set_failure_hint();
  void end_plant_step();

  Network& network_;
  std::unique_ptr<plant::PlantModel> plant_;
  SimulatorSettings settings_;
  std::size_t num_network_states_ = 0;
  std::size_t nq_ = 0;
  std::size_t nv_ = 0;
  std::size_t num_zero_crossings_ = 0;
  TimeEvents time_events_;         // fixed-step solvers only; empty under CVODE
  std::vector<double> crossings_;  // the zero crossings at the current time, for time_events_
  std::vector<double> x_;
  std::vector<double> dxdt_;  // f(t, x) at the current time: RK4's first stage of the next step
  std::vector<double> tau_;
  std::vector<double> measurements_;  // the plant's measured sensors (PlantIO::measurements)
  std::vector<std::string> state_names_;
  std::unique_ptr<solver::Integrator> integrator_;
  double t_ = 0.0;
  std::int64_t steps_ = 0;          // steps since reset(): which of them are control instants
  double last_update_time_ = -1.0;  // the time of the last update(), < 0: none yet
  std::int64_t events_ = 0;
  bool event_pending_ = false;  // an event located, its comparisons forced, not yet update()d
  // What run() logs to, records to and stops on, for the events inside a step.
  output::TraceWriter* trace_ = nullptr;
  StateRecorder* recorder_ = nullptr;
  StopSignals stop_;
  double run_until_ = 0.0;  // the grid of the run in progress (0: step_to() alone)
  double run_dt_ = 0.0;
  std::string failure_hint_;           // written on the error path only
  double last_state_magnitude_ = 0.0;  // max |x_i| at the last check_state() that passed
};

}  // namespace dyson::runtime::simulation
