// Driving a generated network from your own loop, without Dyson's simulator (docs/embedding.md).
//
// A DND system compiled by `dyson emit` (or dyson_add_network() in CMake) is a class behind
// runtime::Network, made by dyson_make_network(). Controller wraps one for a control loop:
//
//   dyson::runtime::embedding::Controller c(dyson_make_network());
//   c.set_parameter("gain", 80);
//   c.start(0.001);                          // binds parameters, resets; allocates
//   const double* theta = c.signal("theta"); // look names up once
//   while (running) {
//     read_sensors(c.q(), c.v(), c.measurements());
//     apply(c.step(t));                      // tau at t; nothing allocated
//     t += 0.001;
//   }
//
// step(t) is the hardware case: the plant is outside and its sensors are sampled once per
// control period. A simulation that integrates its plant at finer stages (as Dyson's simulator
// does) calls evaluate() at each stage and update() at each control instant instead.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/network.hpp"

namespace dyson::runtime::solver {
class Integrator;
}  // namespace dyson::runtime::solver

namespace dyson::runtime::embedding {

class Controller {
 public:
  // Takes a network made by dyson_make_network() (or any runtime::Network).
  explicit Controller(std::unique_ptr<Network> network);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // A parameter's value by its qualified DND name ("gain", "hold.damping"), taken at the next
  // start(); later calls for the same name replace it. Unset parameters keep their DND defaults.
  void set_parameter(std::string_view name, double value);
  // Binds the parameters, sets the control period (learning blocks are built for it), resets
  // the discrete blocks and the network's continuous states, and sets q and v to the plant's
  // initial state (`hinge.q0`). Learned weights are kept across calls. Throws RunError for a
  // parameter the network does not have (with the nearest names) or a period that is not
  // positive and finite. Allocates; call it before the loop.
  void start(double control_period);
  // The value a parameter was bound to by the last start(); throws RunError for an unknown name.
  double parameter(std::string_view name) const;

  // The sensors, written by the caller before step() or evaluate(): joint positions and
  // velocities in the model's order, and the measurements the network reads (PlantDescription::
  // measurements: what each is). All empty for a network without a plant.
  std::span<double> q() { return q_; }
  std::span<double> v() { return v_; }
  std::span<double> measurements() { return measurements_; }
  std::span<const plant::MeasurementRequest> measurement_requests() const;

  // One control period at time t (t increasing): first the network's own continuous states
  // (`integrate`) advance from the previous step's time to t by one RK4 step, with the previous
  // step's sensors held; then the network is evaluated at t with the sensors now in q(), v(),
  // measurements(), and its discrete blocks (pre, edges, timers, machines, FOX learning) step.
  // Returns the actuator efforts (nv, model joint order), which signal() values match. Allocates
  // nothing.
  std::span<const double> step(double t);

  // For a caller that integrates the network's states and its plant itself: the signals and
  // efforts at time t from the sensors and states() as they are; nothing advances.
  std::span<const double> evaluate(double t);
  // d states / dt from the last evaluate().
  void derivatives(std::span<double> dxdt) const;
  // At a control instant, after evaluate(t) there: the discrete blocks step. True when what the
  // continuous part reads changed, so evaluate(t) again before integrating.
  bool update(double t);

  // The network's continuous states (their DND names: state_names()).
  std::span<double> states() { return x_; }
  std::span<const char* const> state_names() const { return network_->state_names(); }
  // The efforts of the last step() or evaluate().
  std::span<const double> tau() const { return tau_; }

  // Where a signal's value is, by qualified name ("theta", "hold.force"): look it up once, read
  // it after each step(). Throws RunError for an unknown name (with the nearest names) or a
  // boolean signal (boolean_signal()).
  const double* signal(std::string_view name) const;
  const bool* boolean_signal(std::string_view name) const;

  // The learning blocks' weights (FOX units), in Dyson's checkpoint format (training/
  // checkpoint.hpp): what `dyson run --save` writes and `--load` reads. Call after start().
  // Both throw RunError naming the file and the problem; a refused load changes nothing. A
  // load returns what could not be checked or differs only in learning settings (a version 1
  // file; another learning rate), or "".
  void save_weights(const std::string& path);
  std::string load_weights(const std::string& path);

  Network& network() { return *network_; }

 private:
  class HeldSensors;
  const SignalInfo& find_signal(std::string_view name, SignalType type) const;
  void evaluate_at(double t, const double* x, const double* q, const double* v,
                   const double* measurements);

  std::unique_ptr<Network> network_;
  std::vector<std::string> assignments_;  // "NAME=VALUE", as `--set` takes them
  struct Bound {
    std::string name;
    double value;
  };
  std::vector<Bound> bound_;
  double period_ = 0.0;
  std::vector<double> q_, v_, measurements_, tau_, x_;
  // The previous step's time and sensors, held while the states advance to the next one.
  bool stepped_ = false;
  double t_previous_ = 0.0;
  std::vector<double> q_held_, v_held_, measurements_held_;
  // The network's states under those sensors, integrated by the simulator's RK4.
  std::unique_ptr<HeldSensors> held_;
  std::unique_ptr<solver::Integrator> rk4_;
};

}  // namespace dyson::runtime::embedding
