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
#include <vector>

#include "runtime/integrator.hpp"
#include "runtime/network.hpp"
#include "runtime/plant_model.hpp"

namespace dyson::runtime {

class TraceWriter;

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

// The signals to log: all of the network's, or those named (in that order). Throws RunError for
// an unknown name, listing the nearest ones.
std::vector<SignalInfo> select_signals(const Network& network, std::span<const std::string> names);

struct RunResult {
  double final_time = 0.0;
  std::int64_t steps = 0;
};

class Simulator final : private OdeSystem {
 public:
  // Loads the network's plant (if it has one) with the dynamics library. Call after
  // `network.bind_parameters()`: the initial state may depend on parameters.
  explicit Simulator(Network& network);
  // With a given plant model (tests, or a plant loaded elsewhere); null iff the network has none.
  Simulator(Network& network, std::unique_ptr<PlantModel> plant);
  ~Simulator() override;
  // The integrator holds a reference to this object (its state equation).
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Sets t = 0 and x to the initial state, and evaluates the network there.
  void reset();
  // One integration step from the current time to t1, then an evaluation at (t1, x): afterwards
  // the network's signals are those at t1. Throws RunError naming the first non-finite state.
  // Allocates nothing.
  void step_to(double t1);

  // reset(), then steps over the grid. Logs `logged` at t = 0 and after every step (to `trace`
  // if not null) and stops with a RunError if one of them is not finite.
  RunResult run(const StepGrid& grid, std::span<const SignalInfo> logged, TraceWriter* trace);

  double time() const { return t_; }
  std::span<const double> state() const { return x_; }
  // One name per entry of x: the network's state names, then "plant.<joint>.q" and ".v".
  std::span<const std::string> state_names() const { return state_names_; }

 private:
  std::size_t size() const override { return x_.size(); }
  void rhs(double t, const double* x, double* dxdt) override;
  void check_state() const;

  Network& network_;
  std::unique_ptr<PlantModel> plant_;
  std::size_t num_network_states_ = 0;
  std::size_t nq_ = 0;
  std::size_t nv_ = 0;
  std::vector<double> x_;
  std::vector<double> dxdt_;  // f(t, x) at the current time: RK4's first stage of the next step
  std::vector<double> tau_;
  std::vector<std::string> state_names_;
  std::unique_ptr<Integrator> integrator_;
  double t_ = 0.0;
};

}  // namespace dyson::runtime
