// Run-time hints (docs/language.md, What the compiler checks): states that diverge soon after
// the start under an explicit solver are reported with what to try, a smaller --dt or
// --solver cvode-bdf; a value that stops being finite for another reason gets no such hint
// (tests/runtime/simulation/simulator_test.cpp: a NaN derivative, an infinite signal).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/support/dyson_run.hpp"

namespace {

using dyson::test_support::WorkDirectory;

// dx/dt = -gain x: RK4 with dt = 1 ms is stable only for gain below about 2800.
const char* kNetworks = R"(// Written by run_hints_test.cpp.
system Stiff(gain: real = 100000) {
  output x: real = integrate(-gain * x, init = 1);
}
system LateLog {
  output y: real = log(5 - time);   // infinite at t = 5 s: not a matter of stiffness
}
)";

std::string write_networks(const WorkDirectory& work) {
  const std::string path = work.file("networks.dnd").string();
  std::ofstream(path) << kNetworks;
  return path;
}

// The stiff lag diverges within the first steps under RK4: the error names the state, and the
// note after it says how far the states grew and what to try.
TEST(RunHints, StiffGainUnderRk4SuggestsSmallerDtOrCvodeBdf) {
  WorkDirectory work;
  const auto result = work.run(write_networks(work), {"--system", "Stiff", "--until", "1"});
  EXPECT_EQ(result.exit_code, 1) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("error: state 'x' is "), std::string::npos)
      << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("\nnote: the states grew to "), std::string::npos)
      << result.stderr_text;
  EXPECT_NE(result.stderr_text.find(
                "a stiff network (a large gain) makes rk4 diverge; try a smaller --dt (now 0.001 "
                "s) or --solver cvode-bdf\n"),
            std::string::npos)
      << result.stderr_text;
}

// The hint's advice works: the same network under cvode-bdf runs to the end.
TEST(RunHints, StiffGainRunsUnderCvodeBdf) {
  WorkDirectory work;
  const auto result = work.run(write_networks(work),
                               {"--system", "Stiff", "--until", "1", "--solver", "cvode-bdf"});
  EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_EQ(result.stderr_text.find("error:"), std::string::npos) << result.stderr_text;
}

// A signal that becomes infinite half way through the run is reported without the hint.
TEST(RunHints, LateBlowUpHasNoStiffnessHint) {
  WorkDirectory work;
  const auto result = work.run(write_networks(work), {"--system", "LateLog", "--until", "10"});
  EXPECT_EQ(result.exit_code, 1) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("error: signal 'y' "), std::string::npos) << result.stderr_text;
  EXPECT_EQ(result.stderr_text.find("note:"), std::string::npos) << result.stderr_text;
}

}  // namespace
