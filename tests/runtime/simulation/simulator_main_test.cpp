#include <gtest/gtest.h>
#include <sys/wait.h>
#include <cstdio>
#include <string>

namespace {

struct Outcome {
  int exit_code;
  std::string output;  // stdout and stderr
};

// Runs the oscillator simulator (linked with dyson_simulator_main) with `arguments`.
Outcome run_simulator(const std::string& arguments) {
  const std::string command = std::string(DYSON_TEST_SIMULATOR) + " " + arguments + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  Outcome outcome{-1, ""};
  if (pipe == nullptr) return outcome;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
    outcome.output.append(buffer, n);
  }
  const int status = ::pclose(pipe);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

// A good run exits 0 and prints the summary.
TEST(SimulatorMain, RunPrintsSummaryAndExitsZero) {
  const Outcome outcome = run_simulator("--until 0.5 --signals x");
  EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
  EXPECT_NE(outcome.output.find("oscillator: simulated 0.5 s in 500 steps"), std::string::npos)
      << outcome.output;
}

// A user error (bad option value, unknown parameter) is "error: ..." and exit code 1.
TEST(SimulatorMain, UserErrorsExitOne) {
  Outcome outcome = run_simulator("--dt 0");
  EXPECT_EQ(outcome.exit_code, 1);
  EXPECT_EQ(outcome.output.rfind("error: --dt 0:", 0), 0u) << outcome.output;
  outcome = run_simulator("--set x1=2 --set omegaa=1");
  EXPECT_EQ(outcome.exit_code, 1);
  EXPECT_NE(outcome.output.find("error: unknown parameter 'x1'; did you mean 'x0'?\n"
                                "error: unknown parameter 'omegaa'; did you mean 'spring.omega'?"),
            std::string::npos)
      << outcome.output;
}

// A command-line parse error is CLI11's message with CLI11's exit code; --help exits 0.
TEST(SimulatorMain, ParseErrorsUseCliExitCodes) {
  const Outcome bad = run_simulator("--dt fast");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("--dt"), std::string::npos) << bad.output;
  const Outcome help = run_simulator("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--list-parameters"), std::string::npos) << help.output;
  EXPECT_NE(help.output.find("oscillator"), std::string::npos) << help.output;
}

}  // namespace
