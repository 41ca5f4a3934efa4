#include "runtime/solver/cvode_integrator.hpp"

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/run_error.hpp"
#include "runtime/simulation/run_command.hpp"
#include "runtime/simulation/simulator.hpp"
#include "tests/runtime/allocation_counter.hpp"
#include "tests/runtime/scratch_directory.hpp"
#include "tests/runtime/test_networks.hpp"

namespace dyson::runtime::solver {
namespace {

using testing::BouncingBall;
using testing::HarmonicOscillator;
using testing::read_text;
using testing::ScratchDirectory;

// x'' = -x as [x, v]' = [v, -x].
class Oscillator final : public OdeSystem {
 public:
  std::size_t size() const override { return 2; }
  void rhs(double /*t*/, const double* x, double* dxdt) override {
    dxdt[0] = x[1];
    dxdt[1] = -x[0];
  }
};

// The largest error of (x, v) against (cos t, -sin t) over 100 outputs on [0, 10], relative to
// rtol (atol = rtol / 100).
double max_error_over_rtol(SolverKind kind, double rtol) {
  Oscillator system;
  CvodeIntegrator cvode(system, {kind, rtol, rtol * 1e-2});
  std::vector<double> x = {1.0, 0.0};
  cvode.reset(0.0, x.data());
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double t0 = (k - 1) * 0.1, t1 = k * 0.1;
    const StepEnd end = cvode.advance(t0, t1, x.data(), nullptr);
    EXPECT_EQ(end.time, t1);
    EXPECT_FALSE(end.event);
    worst = std::max({worst, std::abs(x[0] - std::cos(t1)), std::abs(x[1] + std::sin(t1))});
  }
  return worst / rtol;
}

// BDF and Adams follow cos t to their tolerances. The tolerances bound the local error of each
// step, so over 1.6 periods (hundreds of steps) the global error is a modest multiple of rtol
// (measured: Adams 9 to 22, BDF 14 to 123, BDF's damping costing more on an undamped
// oscillator), and it shrinks with the tolerance: by more than 500 from rtol 1e-6 to 1e-10.
TEST(CvodeIntegrator, OscillatorToTolerances) {
  for (SolverKind kind : {SolverKind::cvode_bdf, SolverKind::cvode_adams}) {
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      EXPECT_LT(max_error_over_rtol(kind, rtol), 200.0) << solver_name(kind) << " rtol " << rtol;
    }
    EXPECT_GT(max_error_over_rtol(kind, 1e-6) * 1e-6 / (max_error_over_rtol(kind, 1e-10) * 1e-10),
              500.0)
        << solver_name(kind);
  }
}

// The root of the ball's height is located to 1e-9 s of the analytic impact time, update() is
// called there with h = 0 to the same accuracy, and the next impacts follow the reflected flight.
TEST(CvodeIntegrator, BouncingBallImpactsLocatedByRootFinding) {
  for (SolverKind kind : {SolverKind::cvode_bdf, SolverKind::cvode_adams}) {
    BouncingBall ball;
    simulation::Simulator simulator(ball, nullptr, {{kind, 1e-10, 1e-12}, 1});
    const simulation::StepGrid grid =
        simulation::make_step_grid(1.5, 0.01);  // impacts at 0.4515, 1.174 s: off the grid
    simulator.run(grid, nullptr);
    ASSERT_GE(ball.impacts, 2u) << solver_name(kind);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_NEAR(ball.impact_times[k], BouncingBall::impact_time(k), 1e-9)
          << solver_name(kind) << " impact " << k;
      EXPECT_NEAR(ball.impact_heights[k], 0.0, 1e-9);
    }
    EXPECT_GE(simulator.events(), 2);
  }
}

// A fixed-step solver sees the impact only at the next step boundary: within one step.
TEST(CvodeIntegrator, FixedStepSeesImpactAtNextStep) {
  BouncingBall ball;
  simulation::Simulator simulator(ball, nullptr);
  simulator.run(simulation::make_step_grid(0.6, 0.01), nullptr);
  ASSERT_GE(ball.impacts, 1u);
  EXPECT_GT(ball.impact_times[0], BouncingBall::impact_time(0));
  EXPECT_LE(ball.impact_times[0], BouncingBall::impact_time(0) + 0.01 + 1e-12);
}

// RK4, semi-implicit Euler and both CVODE methods agree on the oscillator at t = 5: RK4 and CVODE
// to 1e-7, Euler (first order, dt = 1e-4) to 1e-3.
TEST(CvodeIntegrator, SolversAgreeOnSmoothProblem) {
  const auto final_state = [](SolverKind kind, double dt) {
    HarmonicOscillator network;
    simulation::Simulator simulator(network, nullptr, {{kind, 1e-10, 1e-12}, 1});
    simulator.run(simulation::make_step_grid(5.0, dt), nullptr);
    return std::vector<double>(simulator.state().begin(), simulator.state().end());
  };
  const std::vector<double> exact = {std::cos(5.0), -std::sin(5.0)};
  const std::vector<double> rk4 = final_state(SolverKind::rk4, 1e-3);
  const std::vector<double> bdf = final_state(SolverKind::cvode_bdf, 1e-2);
  const std::vector<double> adams = final_state(SolverKind::cvode_adams, 1e-2);
  const std::vector<double> euler = final_state(SolverKind::euler, 1e-4);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(rk4[i], exact[i], 1e-9);
    EXPECT_NEAR(bdf[i], rk4[i], 1e-7);
    EXPECT_NEAR(adams[i], rk4[i], 1e-7);
    EXPECT_NEAR(euler[i], rk4[i], 1e-3);
  }
}

// Two CVODE runs with identical inputs write byte-identical traces, events included.
TEST(CvodeIntegrator, IdenticalRunsGiveByteIdenticalTraces) {
  ScratchDirectory dir;
  for (const char* solver : {"cvode-bdf", "cvode-adams"}) {
    std::string traces[2];
    for (int i = 0; i < 2; ++i) {
      BouncingBall ball;
      simulation::RunOptions options;
      options.until = 3.0;
      options.dt = 0.01;
      options.solver = solver;
      options.quiet = true;
      options.trace = dir.file(std::string(solver) + std::to_string(i) + ".csv");
      std::ostringstream out;
      simulation::run_command(ball, options, out);
      traces[i] = read_text(options.trace);
      EXPECT_GE(ball.impacts, 3u);
    }
    EXPECT_GT(traces[0].size(), 3000u);
    EXPECT_EQ(traces[0], traces[1]) << solver;
  }
}

// A derivative that turns NaN makes CVODE give up; the RunError names the method, the time and
// the state whose derivative is NaN.
TEST(CvodeIntegrator, NanDerivativeIsRunErrorNamingState) {
  testing::NanAfterQuarterSecond network;
  simulation::RunOptions options;
  options.dt = 0.1;
  options.solver = "cvode-bdf";
  std::ostringstream out;
  try {
    simulation::run_command(network, options, out);
    FAIL() << "no error";
  } catch (const RunError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("cvode-bdf: CVode failed at t = ", 0), 0u) << message;
    EXPECT_NE(message.find("the derivative of state 'integrator.y' is NaN at t = "),
              std::string::npos)
        << message;
  }
}

// A state changed by the caller between advances (a clamp) restarts CVODE from it.
TEST(CvodeIntegrator, ChangedStateRestartsFromIt) {
  Oscillator system;
  CvodeIntegrator cvode(system, {SolverKind::cvode_adams, 1e-10, 1e-12});
  std::vector<double> x = {1.0, 0.0};
  cvode.reset(0.0, x.data());
  cvode.advance(0.0, 1.0, x.data(), nullptr);
  x = {0.0, 1.0};  // now x = sin(t - 1)
  cvode.advance(1.0, 2.0, x.data(), nullptr);
  EXPECT_NEAR(x[0], std::sin(1.0), 1e-8);
  EXPECT_NEAR(x[1], std::cos(1.0), 1e-8);
}

// Once running, CVODE steps, root returns, update()s and re-initialisations allocate nothing.
TEST(CvodeIntegrator, StepLoopWithEventsAllocatesNothing) {
  BouncingBall ball;
  simulation::Simulator simulator(ball, nullptr, {{SolverKind::cvode_bdf, 1e-8, 1e-10}, 1});
  simulator.reset();
  simulator.step_to(0.01);
  const std::size_t before = testing::allocation_count();
  for (int k = 2; k <= 300; ++k) simulator.step_to(k * 0.01);
  EXPECT_EQ(testing::allocation_count(), before);
  EXPECT_GE(ball.impacts, 3u);
}

}  // namespace
}  // namespace dyson::runtime::solver
