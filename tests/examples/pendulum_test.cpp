// The default example end to end: `dyson run` on examples/pendulum/*.dnd, its CSV trace checked
// against the analytic physics of a uniform rod on a hinge held by the LLJC of eq. 7.1.
#include <sys/wait.h>

#include <unistd.h>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/dyson_run.hpp"

namespace dyson::examples {
namespace {

namespace fs = std::filesystem;
using test_support::number_text;
using test_support::read_trace;
using test_support::RunResult;
using test_support::Trace;
using test_support::WorkDirectory;

// examples/pendulum/pendulum.urdf: a 1 kg uniform rod, 1 m long, hinged at one end, in gravity
// 9.81 m/s^2. Its centre of mass is l = L/2 below the hinge and its inertia about the hinge is
// m L^2 / 3 (the URDF's m L^2 / 12 about the centre of mass, plus m l^2).
constexpr double kMass = 1.0;
constexpr double kRodLength = 1.0;
constexpr double kComDistance = kRodLength / 2.0;
constexpr double kGravity = 9.81;
constexpr double kHingeInertia = kMass * kRodLength * kRodLength / 3.0;
constexpr double kGravityTorque = kMass * kGravity * kComDistance;  // m g l: torque at 90 degrees

// ---------------------------------------------------------------------------------------------
// The analytic model

// The angle where the LLJC's spring balances gravity: gain (ref - theta) = m g l sin(theta),
// solved by Newton's method from theta = ref.
double equilibrium_angle(double ref, double gain) {
  double theta = ref;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double residual = gain * (ref - theta) - kGravityTorque * std::sin(theta);
    const double slope = -gain - kGravityTorque * std::cos(theta);
    const double step = residual / slope;
    theta -= step;
    if (std::abs(step) < 1e-14) return theta;
  }
  throw std::runtime_error("Newton's method did not converge");
}

// Linearised about theta*, I x'' + d x' + k x = 0 with stiffness k = gain + m g l cos(theta*).
struct LinearModel {
  double natural_frequency;  // omega_n = sqrt(k / I), rad/s
  double damping_ratio;      // zeta = d / (2 sqrt(k I))
};

LinearModel linearise(double theta_star, double gain, double damping) {
  const double stiffness = gain + kGravityTorque * std::cos(theta_star);
  return {std::sqrt(stiffness / kHingeInertia),
          damping / (2.0 * std::sqrt(stiffness * kHingeInertia))};
}

double total_energy(double theta, double omega) {
  return 0.5 * kHingeInertia * omega * omega - kGravityTorque * std::cos(theta);
}

// ---------------------------------------------------------------------------------------------
// The tests

// Runs the controlled pendulum for 30 s and returns its final angle.
double settled_angle(WorkDirectory& work, double ref, double gain, double damping) {
  const fs::path trace_file = work.file("settle.csv");
  const RunResult run =
      work.run("examples/pendulum/pendulum.dnd",
               {"--until", "30", "--dt", "0.001", "--set", "ref=" + number_text(ref), "--set",
                "gain=" + number_text(gain), "--set", "damping=" + number_text(damping), "--trace",
                trace_file.string(), "--signals", "theta,omega", "--quiet"});
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  const Trace trace = read_trace(trace_file);
  EXPECT_EQ(trace.rows.size(), 30001u);
  EXPECT_DOUBLE_EQ(trace.column("time").back(), 30.0);
  return trace.column("theta").back();
}

// With ref = 0.5 and gain = 50 the rod settles where gain (ref - theta) = m g l sin(theta).
TEST(Pendulum, SettlesWhereControllerBalancesGravity) {
  WorkDirectory work;
  const double expected = equilibrium_angle(0.5, 50.0);
  const double theta = settled_angle(work, 0.5, 50.0, 5.0);
  std::cout << "settled: theta = " << number_text(theta) << ", theta* = " << number_text(expected)
            << ", error = " << theta - expected << " rad\n";
  EXPECT_NEAR(theta, expected, 1e-6);
}

// A second operating point far from the first (ref = 1.2, gain = 20, so gravity pulls theta* well
// below ref) shows the first is no coincidence.
TEST(Pendulum, SettlesWhereControllerBalancesGravityAtSecondOperatingPoint) {
  WorkDirectory work;
  const double expected = equilibrium_angle(1.2, 20.0);
  ASSERT_LT(expected, 1.2 - 0.1);  // gravity's share is visible, not lost in the tolerance
  const double theta = settled_angle(work, 1.2, 20.0, 5.0);
  std::cout << "settled: theta = " << number_text(theta) << ", theta* = " << number_text(expected)
            << ", error = " << theta - expected << " rad\n";
  EXPECT_NEAR(theta, expected, 1e-6);
}

// Released 0.01 rad from theta* with light damping, the rod rings at the natural frequency and
// damping ratio of the linearised model I x'' + d x' + (gain + m g l cos theta*) x = 0.
TEST(Pendulum, SmallSignalResponseMatchesLinearisedModel) {
  WorkDirectory work;
  const double ref = 0.5, gain = 50.0, damping = 0.5, offset = 0.01, dt = 1e-4;
  const double theta_star = equilibrium_angle(ref, gain);
  const LinearModel model = linearise(theta_star, gain, damping);
  const double damped_period =
      2.0 * std::numbers::pi /
      (model.natural_frequency * std::sqrt(1.0 - model.damping_ratio * model.damping_ratio));
  const double until = std::ceil(10.5 * damped_period);  // about ten periods

  const fs::path trace_file = work.file("ring.csv");
  const RunResult run = work.run(
      "examples/pendulum/pendulum.dnd",
      {"--until", number_text(until), "--dt", number_text(dt), "--set", "ref=" + number_text(ref),
       "--set", "gain=" + number_text(gain), "--set", "damping=" + number_text(damping), "--set",
       "arm.hinge.q0=" + number_text(theta_star + offset), "--trace", trace_file.string(),
       "--signals", "theta", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const Trace trace = read_trace(trace_file);
  const std::vector<double> time = trace.column("time");
  std::vector<double> x = trace.column("theta");
  for (double& value : x) value -= theta_star;
  ASSERT_GT(x.size(), 3u);
  ASSERT_NEAR(x.front(), offset, 1e-15);

  // Zero crossings of x, interpolated linearly between samples.
  std::vector<double> crossings;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if ((x[i - 1] > 0.0) != (x[i] > 0.0)) {
      crossings.push_back(time[i - 1] + (time[i] - time[i - 1]) * x[i - 1] / (x[i - 1] - x[i]));
    }
  }
  // Positive peaks of x, each refined by the parabola through the three samples around it.
  std::vector<double> peaks;
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    if (x[i] > 0.0 && x[i] > x[i - 1] && x[i] >= x[i + 1]) {
      const double curvature = x[i - 1] - 2.0 * x[i] + x[i + 1];
      const double shift = 0.5 * (x[i - 1] - x[i + 1]) / curvature;  // in samples, |shift| <= 1/2
      peaks.push_back(x[i] - 0.25 * (x[i - 1] - x[i + 1]) * shift);
    }
  }
  ASSERT_GE(crossings.size(), 18u) << "fewer than nine periods of ringing";
  ASSERT_GE(peaks.size(), 8u);

  // The damped period from crossings a full period apart (same direction), so that the small
  // quadratic shift of the mean from the nonlinearity cancels.
  double period_sum = 0.0;
  for (std::size_t k = 2; k < crossings.size(); ++k) period_sum += crossings[k] - crossings[k - 2];
  const double measured_period = period_sum / static_cast<double>(crossings.size() - 2);
  // The logarithmic decrement between successive peaks, one period apart.
  double decrement_sum = 0.0;
  for (std::size_t k = 1; k < peaks.size(); ++k) decrement_sum += std::log(peaks[k - 1] / peaks[k]);
  const double decrement = decrement_sum / static_cast<double>(peaks.size() - 1);

  const double zeta =
      decrement / std::sqrt(4.0 * std::numbers::pi * std::numbers::pi + decrement * decrement);
  const double omega_n = 2.0 * std::numbers::pi / measured_period / std::sqrt(1.0 - zeta * zeta);
  const double omega_n_error = omega_n / model.natural_frequency - 1.0;
  const double zeta_error = zeta / model.damping_ratio - 1.0;
  std::cout << "small signal: omega_n = " << omega_n << " rad/s (model " << model.natural_frequency
            << ", relative error " << omega_n_error << "), zeta = " << zeta << " (model "
            << model.damping_ratio << ", relative error " << zeta_error << "), " << crossings.size()
            << " crossings, " << peaks.size() << " peaks\n";
  EXPECT_LT(std::abs(omega_n_error), 0.01);
  EXPECT_LT(std::abs(zeta_error), 0.01);
}

// The free pendulum (no actuator) from 1 rad, integrated by RK4 at dt = 1e-3 for 10 s, keeps
// E = 0.5 I omega^2 - m g l cos(theta) within 1e-6 of E(0), relative, at every logged row.
TEST(Pendulum, FreePendulumConservesEnergy) {
  WorkDirectory work;
  const fs::path trace_file = work.file("free.csv");
  const RunResult run = work.run("examples/pendulum/free_pendulum.dnd",
                                 {"--until", "10", "--dt", "0.001", "--trace", trace_file.string(),
                                  "--signals", "theta,omega", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const Trace trace = read_trace(trace_file);
  const std::vector<double> theta = trace.column("theta");
  const std::vector<double> omega = trace.column("omega");
  ASSERT_EQ(theta.size(), 10001u);
  ASSERT_EQ(theta.front(), 1.0);  // free_pendulum.dnd's hinge.q0
  ASSERT_EQ(omega.front(), 0.0);

  const double initial_energy = total_energy(theta.front(), omega.front());
  double max_drift = 0.0, min_theta = theta.front();
  for (std::size_t i = 0; i < theta.size(); ++i) {
    const double drift =
        std::abs(total_energy(theta[i], omega[i]) - initial_energy) / std::abs(initial_energy);
    max_drift = std::max(max_drift, drift);
    min_theta = std::min(min_theta, theta[i]);
  }
  std::cout << "energy: E(0) = " << initial_energy << " J, max relative drift = " << max_drift
            << "\n";
  EXPECT_LT(min_theta, -0.99);  // it really swings through to the other side
  EXPECT_LT(max_drift, 1e-6);
}

// A second identical `dyson run` reuses the simulator the first compiled into the cache.
// (The ahead-of-time path; the JIT's cache: tests/compiler/jit/jit_cache_test.cpp.)
TEST(Pendulum, SecondIdenticalRunReusesCachedSimulator) {
  WorkDirectory work;
  const fs::path cache = work.file("cache");  // fresh: nothing compiled yet
  const std::vector<std::string> args = {"--until", "0.1", "--quiet", "--aot"};
  const RunResult first = work.run("examples/pendulum/free_pendulum.dnd", args, cache);
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  EXPECT_NE(first.stderr_text.find("dyson: compiled"), std::string::npos) << first.stderr_text;
  ASSERT_TRUE(fs::exists(cache) && !fs::is_empty(cache));

  const RunResult second = work.run("examples/pendulum/free_pendulum.dnd", args, cache);
  ASSERT_EQ(second.exit_code, 0) << second.stderr_text;
  EXPECT_EQ(second.stderr_text.find("dyson: compiled"), std::string::npos) << second.stderr_text;
}

// A misspelt parameter is an error that names the parameter the user meant.
TEST(Pendulum, MisspeltParameterFailsAndSuggestsTheRightName) {
  WorkDirectory work;
  const RunResult run =
      work.run("examples/pendulum/pendulum.dnd", {"--until", "0.1", "--set", "gian=3", "--quiet"});
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.exit_code, -1) << "dyson did not exit normally";
  EXPECT_NE(run.stderr_text.find("'gian'"), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("'gain'"), std::string::npos) << run.stderr_text;
}

}  // namespace
}  // namespace dyson::examples
