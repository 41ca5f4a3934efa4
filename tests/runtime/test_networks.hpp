// Hand-written Networks standing in for generated code in the runtime tests.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <span>

#include "runtime/network.hpp"
#include "runtime/plant_model.hpp"

namespace dyson::runtime::testing {

// x'' = -omega^2 x as two integrators; x(0) = x0, x'(0) = 0, so x(t) = x0 cos(omega t).
class HarmonicOscillator final : public Network {
 public:
  const char* name() const override { return "oscillator"; }
  void bind_parameters(ParameterSource& source) override {
    x0_ = source.real("x0", 1.0);
    omega_ = source.real("spring.omega", 1.0);
  }
  std::size_t num_states() const override { return 2; }
  void initial_state(double* x) const override {
    x[0] = x0_;
    x[1] = 0.0;
  }
  std::span<const char* const> state_names() const override { return state_names_; }
  const PlantDescription* plant() const override { return nullptr; }
  void initial_plant_state(double*, double*) const override {}
  void evaluate(double /*t*/, const double* x, PlantIO& /*io*/) override {
    position_ = x[0];
    velocity_ = x[1];
    acceleration_ = -omega_ * omega_ * position_;
  }
  void derivatives(double* dxdt) const override {
    dxdt[0] = velocity_;
    dxdt[1] = acceleration_;
  }
  std::span<const SignalInfo> signals() const override { return signals_; }

 private:
  double x0_ = 1.0, omega_ = 1.0;
  double position_ = 0.0, velocity_ = 0.0, acceleration_ = 0.0;
  std::array<const char*, 2> state_names_{"x", "v"};
  std::array<SignalInfo, 3> signals_{{
      {"x", SignalType::real, &position_, "oscillator.dnd:3"},
      {"v", SignalType::real, &velocity_, "oscillator.dnd:4"},
      {"spring.a", SignalType::real, &acceleration_, "oscillator.dnd:7"},
  }};
};

// A clock t' = 1 with a boolean signal "late" = t > threshold, and a real signal
// "inverse" = 1 / (t - pole), infinite at t = pole.
class ClockWithFlag final : public Network {
 public:
  explicit ClockWithFlag(double threshold = 0.5, double pole = -1.0)
      : threshold_(threshold), pole_(pole) {}
  const char* name() const override { return "clock"; }
  void bind_parameters(ParameterSource&) override {}
  std::size_t num_states() const override { return 1; }
  void initial_state(double* x) const override { x[0] = 0.0; }
  std::span<const char* const> state_names() const override { return state_names_; }
  const PlantDescription* plant() const override { return nullptr; }
  void initial_plant_state(double*, double*) const override {}
  void evaluate(double t, const double* x, PlantIO&) override {
    clock_ = x[0];
    late_ = t > threshold_;
    inverse_ = 1.0 / (t - pole_);
  }
  void derivatives(double* dxdt) const override { dxdt[0] = 1.0; }
  std::span<const SignalInfo> signals() const override { return signals_; }

 private:
  double threshold_, pole_;
  double clock_ = 0.0, inverse_ = 0.0;
  bool late_ = false;
  std::array<const char*, 1> state_names_{"clock"};
  std::array<SignalInfo, 3> signals_{{
      {"clock", SignalType::real, &clock_, "clock.dnd:2"},
      {"late", SignalType::boolean, &late_, "clock.dnd:3"},
      {"inverse", SignalType::real, &inverse_, "clock.dnd:4"},
  }};
};

// y' = 1 until t = 0.25, then y' = NaN: a derivative that blows up mid-run.
class NanAfterQuarterSecond final : public Network {
 public:
  const char* name() const override { return "nan"; }
  void bind_parameters(ParameterSource&) override {}
  std::size_t num_states() const override { return 1; }
  void initial_state(double* x) const override { x[0] = 0.0; }
  std::span<const char* const> state_names() const override { return state_names_; }
  const PlantDescription* plant() const override { return nullptr; }
  void initial_plant_state(double*, double*) const override {}
  void evaluate(double t, const double*, PlantIO&) override {
    rate_ = t < 0.25 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  }
  void derivatives(double* dxdt) const override { dxdt[0] = rate_; }
  std::span<const SignalInfo> signals() const override { return {}; }

 private:
  double rate_ = 0.0;
  std::array<const char*, 1> state_names_{"integrator.y"};
};

// A network around a plant that applies no torque and logs the joint angle and velocity. The
// plant's description is given; the test chooses the initial state.
class PassivePlantNetwork final : public Network {
 public:
  PassivePlantNetwork(PlantDescription plant, double q0, double v0)
      : plant_(plant), q0_(q0), v0_(v0) {}
  const char* name() const override { return "passive"; }
  void bind_parameters(ParameterSource&) override {}
  std::size_t num_states() const override { return 0; }
  void initial_state(double*) const override {}
  std::span<const char* const> state_names() const override { return {}; }
  const PlantDescription* plant() const override { return &plant_; }
  void initial_plant_state(double* q, double* v) const override {
    q[0] = q0_;
    v[0] = v0_;
  }
  void evaluate(double, const double*, PlantIO& io) override {
    q_ = io.q[0];
    v_ = io.v[0];
  }
  void derivatives(double*) const override {}
  std::span<const SignalInfo> signals() const override { return signals_; }

 private:
  PlantDescription plant_;
  double q0_, v0_;
  double q_ = 0.0, v_ = 0.0;
  std::array<SignalInfo, 2> signals_{{
      {"q", SignalType::real, &q_, "passive.dnd:2"},
      {"v", SignalType::real, &v_, "passive.dnd:3"},
  }};
};

// A one-joint plant q'' = tau - q - damping * v (a unit mass on a unit spring) standing in for a
// rigid-body model.
class SpringPlant final : public PlantModel {
 public:
  explicit SpringPlant(double damping = 0.0) : damping_(damping) {}
  std::size_t num_positions() const override { return 1; }
  std::size_t num_velocities() const override { return 1; }
  std::span<const std::string> joint_names() const override { return names_; }
  void position_derivative(const double*, const double* v, double* dqdt) override {
    dqdt[0] = v[0];
  }
  void forward_dynamics(const double* q, const double* v, double* tau, double* qdd) override {
    tau[0] -= damping_ * v[0];
    qdd[0] = tau[0] - q[0];
  }

 private:
  double damping_;
  std::array<std::string, 1> names_{"slider"};
};

}  // namespace dyson::runtime::testing
