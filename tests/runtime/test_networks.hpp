// Hand-written Networks standing in for generated code in the runtime tests.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "runtime/learner.hpp"
#include "runtime/network.hpp"
#include "runtime/plant/plant_model.hpp"

namespace dyson::runtime::testing {

// What the test networks without parameters or a plant share.
class PlantlessNetwork : public Network {
 public:
  void bind_parameters(ParameterSource&) override {}
  const PlantDescription* plant() const override { return nullptr; }
  void initial_plant_state(double*, double*) const override {}
};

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
class ClockWithFlag final : public PlantlessNetwork {
 public:
  explicit ClockWithFlag(double threshold = 0.5, double pole = -1.0)
      : threshold_(threshold), pole_(pole) {}
  const char* name() const override { return "clock"; }
  std::size_t num_states() const override { return 1; }
  void initial_state(double* x) const override { x[0] = 0.0; }
  std::span<const char* const> state_names() const override { return state_names_; }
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
class NanAfterQuarterSecond final : public PlantlessNetwork {
 public:
  // The time from which the rate is NaN: a quarter of a second unless given.
  explicit NanAfterQuarterSecond(double nan_after = 0.25) : nan_after_(nan_after) {}
  const char* name() const override { return "nan"; }
  std::size_t num_states() const override { return 1; }
  void initial_state(double* x) const override { x[0] = 0.0; }
  std::span<const char* const> state_names() const override { return state_names_; }
  void evaluate(double t, const double*, PlantIO&) override {
    rate_ = t < nan_after_ ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  }
  void derivatives(double* dxdt) const override { dxdt[0] = rate_; }
  std::span<const SignalInfo> signals() const override { return {}; }

 private:
  double nan_after_;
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
class SpringPlant final : public plant::PlantModel {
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

// A ball dropped from h0 under gravity g: h' = v, v' = -g, with the zero crossing g0 = h (the
// event "h < 0"). update() at an event reflects a falling ball, v -> -e v, and records when; so
// the impacts are at t1 = sqrt(2 h0 / g), then every 2 v_k / g later with v_k = e^k g t1.
class BouncingBall final : public PlantlessNetwork {
 public:
  static constexpr double h0 = 1.0, g = 9.81, e = 0.8;
  const char* name() const override { return "ball"; }
  std::size_t num_states() const override { return 2; }
  void initial_state(double* x) const override {
    x[0] = h0;
    x[1] = 0.0;
  }
  std::span<const char* const> state_names() const override { return state_names_; }
  void evaluate(double, const double* x, PlantIO&) override {
    height_ = x[0];
    velocity_ = x[1];
  }
  void derivatives(double* dxdt) const override {
    dxdt[0] = velocity_;
    dxdt[1] = -g;
  }
  void reset() override { impacts = 0; }
  bool update(double t, double* x, bool /*periodic*/) override {
    ++updates;
    if (!(height_ <= 0.0 && velocity_ < 0.0)) return false;
    if (impacts < impact_times.size()) {
      impact_times[impacts] = t;
      impact_heights[impacts] = x[0];
    }
    ++impacts;
    x[1] = -e * x[1];
    return true;
  }
  std::size_t num_zero_crossings() const override { return 1; }
  void zero_crossings(double* g0) const override { g0[0] = height_; }
  std::span<const SignalInfo> signals() const override { return signals_; }

  // The analytic time of impact k (0-based).
  static double impact_time(std::size_t k) {
    double t = std::sqrt(2.0 * h0 / g), v = g * t;
    for (std::size_t i = 0; i < k; ++i) {
      v *= e;
      t += 2.0 * v / g;
    }
    return t;
  }

  std::size_t impacts = 0;
  std::int64_t updates = 0;
  std::array<double, 8> impact_times{}, impact_heights{};

 private:
  double height_ = 0.0, velocity_ = 0.0;
  std::array<const char*, 2> state_names_{"h", "v"};
  std::array<SignalInfo, 2> signals_{{
      {"h", SignalType::real, &height_, "ball.dnd:2"},
      {"v", SignalType::real, &velocity_, "ball.dnd:3"},
  }};
};

// A clock t' = 1 whose update() records when it is called (up to 1000 times).
class UpdateRecorder final : public PlantlessNetwork {
 public:
  const char* name() const override { return "recorder"; }
  std::size_t num_states() const override { return 1; }
  void initial_state(double* x) const override { x[0] = 0.0; }
  std::span<const char* const> state_names() const override { return state_names_; }
  void evaluate(double, const double* x, PlantIO&) override { clock_ = x[0]; }
  void derivatives(double* dxdt) const override { dxdt[0] = 1.0; }
  bool update(double t, double*, bool /*periodic*/) override {
    if (calls < times.size()) times[calls] = t;
    ++calls;
    return false;
  }
  std::span<const SignalInfo> signals() const override { return signals_; }

  std::size_t calls = 0;
  std::array<double, 1000> times{};

 private:
  double clock_ = 0.0;
  std::array<const char*, 1> state_names_{"clock"};
  std::array<SignalInfo, 1> signals_{{{"clock", SignalType::real, &clock_, "recorder.dnd:2"}}};
};

// A learner with a few weights that "learns" by adding 0.1 to weight 0 at each update() while
// learning is on; it counts its iterations.
class CountingLearner final : public Learner {
 public:
  CountingLearner(const char* name, std::size_t size) : name_(name), weights_(size, 0.0) {}
  const char* name() const override { return name_.c_str(); }
  std::vector<LearnerSetting> configuration() const override { return settings; }
  std::span<double> weights() override { return weights_; }
  void begin_iteration() override { ++iterations; }
  void set_learning(bool enabled) override { learning = enabled; }
  void learn() {
    if (learning) weights_[0] += 0.1;
  }

  int iterations = 0;
  bool learning = true;
  // What configuration() reports (checkpoints record and compare it).
  std::vector<LearnerSetting> settings{{"rate", "0.1"}, {"size", "fixed"}};

 private:
  std::string name_;
  std::vector<double> weights_;
};

// A toy training task: a clock x' = 1 "falls" (signal `fell`) once x > 0.1 + 0.001 w, where w
// is the learner's weight 0, which grows by 0.1 per update() (100 per second at dt = 1e-3), so
// each iteration lasts longer than the one before (about (0.1 + 0.001 w0) / 0.9 s), as long as
// learning is on and the weights are kept. Its discrete state
// counts the updates of the current iteration (`steps`), cleared by reset().
class TrainingToy final : public PlantlessNetwork {
 public:
  // lazy: like generated code, the learner exists only from the first reset() on.
  explicit TrainingToy(std::size_t weights = 3, const char* learner = "k1", bool lazy = false)
      : learner_(learner, weights) {
    if (lazy) learners_[0] = nullptr;
  }
  const char* name() const override { return "toy"; }
  std::size_t num_states() const override { return 1; }
  void initial_state(double* x) const override { x[0] = 0.0; }
  std::span<const char* const> state_names() const override { return state_names_; }
  void evaluate(double, const double* x, PlantIO&) override {
    clock_ = x[0];
    steps_signal_ = static_cast<double>(steps_);
    fell_ = clock_ > 0.1 + 0.001 * learner_.weights()[0];
    done_ = clock_ >= 0.25 - 1e-9;
  }
  void derivatives(double* dxdt) const override { dxdt[0] = 1.0; }
  void reset() override {
    steps_ = 0;
    learners_[0] = &learner_;
  }
  bool update(double, double*, bool /*periodic*/) override {
    ++steps_;
    learner_.learn();
    return true;
  }
  std::span<const SignalInfo> signals() const override { return signals_; }
  std::span<Learner* const> learners() override { return learners_; }

  CountingLearner& learner() { return learner_; }

 private:
  CountingLearner learner_;
  std::array<Learner*, 1> learners_{&learner_};
  double clock_ = 0.0, steps_signal_ = 0.0;
  std::int64_t steps_ = 0;
  bool fell_ = false;
  bool done_ = false;  // the task is done at t = 0.25 s
  std::array<const char*, 1> state_names_{"clock"};
  std::array<SignalInfo, 4> signals_{{
      {"clock", SignalType::real, &clock_, "toy.dnd:2"},
      {"steps", SignalType::real, &steps_signal_, "toy.dnd:3"},
      {"fell", SignalType::boolean, &fell_, "toy.dnd:4"},
      {"done", SignalType::boolean, &done_, "toy.dnd:5"},
  }};
};

}  // namespace dyson::runtime::testing
