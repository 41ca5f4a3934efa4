#include "runtime/solver/integrator.hpp"

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "runtime/run_error.hpp"

#include "tests/runtime/allocation_counter.hpp"

namespace dyson::runtime::solver {
namespace {

// x'' = -x as the system [x, v]' = [v, -x]; counts its evaluations.
class Oscillator final : public OdeSystem {
 public:
  std::size_t size() const override { return 2; }
  void rhs(double /*t*/, const double* x, double* dxdt) override {
    ++evaluations;
    dxdt[0] = x[1];
    dxdt[1] = -x[0];
  }
  int evaluations = 0;
};

// The Euclidean norm of the state error, |(x, v)(T) - (cos T, -sin T)|, after integrating from x =
// 1, v = 0 with `steps` steps of T / steps.
double global_error(double T, int steps) {
  Oscillator system;
  Rk4Integrator rk4(system);
  std::vector<double> x = {1.0, 0.0};
  rk4.reset(0.0, x.data());
  const double h = T / steps;
  for (int k = 0; k < steps; ++k) rk4.advance(k * h, (k + 1) * h, x.data(), nullptr);
  // The whole state's error, not x's alone: x's error alone passes through zero as the phase and
  // amplitude errors trade off, which would make the ratio meaningless.
  return std::hypot(x[0] - std::cos(T), x[1] + std::sin(T));
}

// Halving the step divides the global error by 2^4 = 16: RK4 is of order four.
TEST(Rk4Integrator, GlobalErrorHasOrderFour) {
  for (int steps : {100, 200, 400}) {
    const double ratio = global_error(10.0, steps) / global_error(10.0, 2 * steps);
    EXPECT_NEAR(ratio, 16.0, 1.0) << "steps = " << steps;
  }
}

// A caller-supplied first stage saves exactly one evaluation and gives bit-identical results.
TEST(Rk4Integrator, SuppliedFirstStageSavesOneEvaluation) {
  Oscillator plain_system, supplied_system;
  Rk4Integrator plain(plain_system), supplied(supplied_system);
  std::vector<double> x_plain = {1.0, 0.5}, x_supplied = {1.0, 0.5}, k1(2);
  for (int k = 0; k < 100; ++k) {
    const double t0 = k * 0.01, t1 = (k + 1) * 0.01;
    plain.advance(t0, t1, x_plain.data(), nullptr);
    supplied_system.rhs(t0, x_supplied.data(), k1.data());
    supplied.advance(t0, t1, x_supplied.data(), k1.data());
  }
  EXPECT_EQ(plain_system.evaluations, 400);
  EXPECT_EQ(supplied_system.evaluations, 400);  // 100 by the caller, 300 by the integrator
  EXPECT_EQ(std::memcmp(x_plain.data(), x_supplied.data(), 2 * sizeof(double)), 0);
}

// advance() allocates nothing: all scratch is sized at construction.
TEST(Rk4Integrator, AdvanceAllocatesNothing) {
  Oscillator system;
  Rk4Integrator rk4(system);
  std::vector<double> x = {1.0, 0.0};
  const std::size_t before = testing::allocation_count();
  for (int k = 0; k < 1000; ++k) rk4.advance(k * 1e-3, (k + 1) * 1e-3, x.data(), nullptr);
  EXPECT_EQ(testing::allocation_count(), before);
}

// x'' = -x as a mechanical system: q = x[0], v = x[1], dq/dt = v.
class MechanicalOscillator final : public OdeSystem {
 public:
  std::size_t size() const override { return 2; }
  void rhs(double /*t*/, const double* x, double* dxdt) override {
    dxdt[0] = x[1];
    dxdt[1] = -x[0];
  }
  Mechanics mechanics() const override { return {0, 1, 1}; }
  void position_derivative(const double* /*q*/, const double* v, double* dqdt) override {
    dqdt[0] = v[0];
  }
};

// One step of semi-implicit Euler is v1 = v0 - h q0, then q1 = q0 + h v1 (not h v0).
TEST(SemiImplicitEulerIntegrator, VelocityFirstThenPositionWithNewVelocity) {
  MechanicalOscillator system;
  SemiImplicitEulerIntegrator euler(system);
  std::vector<double> x = {1.0, 0.5};
  euler.advance(0.0, 0.1, x.data(), nullptr);
  const double v1 = 0.5 - 0.1 * 1.0;
  EXPECT_EQ(x[1], v1);
  EXPECT_EQ(x[0], 1.0 + 0.1 * v1);
}

// Halving the step halves the global error (first order), and the oscillator's energy stays
// within O(h) of its initial value over 100 periods (explicit Euler would grow it by e^(h T)).
TEST(SemiImplicitEulerIntegrator, FirstOrderWithBoundedEnergy) {
  const auto run = [](int steps, double T, double* max_energy_error) {
    MechanicalOscillator system;
    SemiImplicitEulerIntegrator euler(system);
    std::vector<double> x = {1.0, 0.0};
    const double h = T / steps;
    double worst = 0.0;
    for (int k = 0; k < steps; ++k) {
      euler.advance(k * h, (k + 1) * h, x.data(), nullptr);
      worst = std::max(worst, std::abs(0.5 * (x[0] * x[0] + x[1] * x[1]) - 0.5));
    }
    if (max_energy_error != nullptr) *max_energy_error = worst;
    return std::hypot(x[0] - std::cos(T), x[1] + std::sin(T));
  };
  for (int steps : {1000, 2000}) {
    EXPECT_NEAR(run(steps, 10.0, nullptr) / run(2 * steps, 10.0, nullptr), 2.0, 0.1);
  }
  double energy_error = 0.0;
  run(628318, 628.318, &energy_error);
  EXPECT_LT(energy_error, 1e-3);
}

// The --solver names round-trip; an unknown one is a RunError listing the choices.
TEST(SolverKind, NamesRoundTrip) {
  for (SolverKind kind :
       {SolverKind::rk4, SolverKind::euler, SolverKind::cvode_bdf, SolverKind::cvode_adams}) {
    EXPECT_EQ(parse_solver(solver_name(kind)), kind);
  }
  EXPECT_THROW(parse_solver("cvode"), RunError);
}

}  // namespace
}  // namespace dyson::runtime::solver
