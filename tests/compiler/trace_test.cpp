// The compiler against simulated traces: DND programs run through `dyson run`, and their traces
// are checked against analytic answers, not against the implementation.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/dyson_run.hpp"

namespace {

using dyson::test_support::read_trace;
using dyson::test_support::WorkDirectory;

// Two integrators in a loop give x0 cos(omega t) to RK4 accuracy, and the energy is conserved.
TEST(Trace, HarmonicOscillatorFollowsCosine) {
  WorkDirectory work;
  const auto trace_file = work.file("oscillator.csv");
  const auto run = work.run("tests/compiler/trace/harmonic_oscillator.dnd",
                            {"--until", "10", "--dt", "0.001", "--set", "omega=3", "--set",
                             "x0=0.5", "--trace", trace_file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = read_trace(trace_file);
  const auto time = trace.column("time"), x = trace.column("x"), v = trace.column("v");
  const auto energy = trace.column("energy");
  ASSERT_EQ(time.size(), 10001u);
  const double e0 = 0.5 * 9.0 * 0.25;
  for (std::size_t i = 0; i < time.size(); ++i) {
    ASSERT_NEAR(x[i], 0.5 * std::cos(3.0 * time[i]), 1e-9) << "t = " << time[i];
    ASSERT_NEAR(v[i], -1.5 * std::sin(3.0 * time[i]), 3e-9) << "t = " << time[i];
    ASSERT_NEAR(energy[i] / e0, 1.0, 1e-9) << "t = " << time[i];
  }
}

}  // namespace
