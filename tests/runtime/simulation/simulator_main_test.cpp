#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "runtime/training/checkpoint.hpp"
#include "tests/runtime/scratch_directory.hpp"
#include "tests/runtime/test_networks.hpp"

extern char** environ;

namespace {

using dyson::runtime::testing::read_text;
using dyson::runtime::testing::ScratchDirectory;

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

// The lines of `text`, and whether its last line ends (a whole CSV row).
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Every row has as many fields as the header, and the file ends with a newline.
void expect_whole_rows(const std::string& path) {
  const std::string text = read_text(path);
  ASSERT_FALSE(text.empty()) << path;
  EXPECT_EQ(text.back(), '\n') << path;
  const std::vector<std::string> lines = lines_of(text);
  const auto fields = std::count(lines[0].begin(), lines[0].end(), ',');
  for (const std::string& line : lines) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << path << ": " << line;
  }
}

struct Stopped {
  int exit_code = -1;
  std::string output;
};

// Starts a training run of the oscillator simulator writing a trace, a summary and a
// checkpoint into `dir`, waits until a few iterations have ended, sends it `signal`.
Stopped stop_training_run(const ScratchDirectory& dir, int signal) {
  const std::string log = dir.file("output.txt");
  std::vector<std::string> words{DYSON_TEST_SIMULATOR,
                                 "--iterations",
                                 "1000000",
                                 "--iteration-time",
                                 "0.05",
                                 "--trace",
                                 dir.file("trace.csv"),
                                 "--summary",
                                 dir.file("summary.csv"),
                                 "--save",
                                 dir.file("weights.fox")};
  std::vector<char*> args;
  for (std::string& word : words) args.push_back(word.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  Stopped stopped;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return stopped;
  // Summary rows are synced as iterations end: three of them, and the run is well under way.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (lines_of(read_text(dir.file("summary.csv"))).size() < 4 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, signal);
  int status = 0;
  ::waitpid(pid, &status, 0);
  stopped.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  stopped.output = read_text(log);
  return stopped;
}

// SIGTERM to a running simulator: it stops between two steps and exits 143; the trace is kept
// under its name (whole rows), the summary and the checkpoint stand as of the last completed
// iteration, and the message says so.
TEST(SimulatorMain, SigtermKeepsTraceSummaryAndCheckpoint) {
  ScratchDirectory dir;
  const Stopped stopped = stop_training_run(dir, SIGTERM);
  EXPECT_EQ(stopped.exit_code, 143) << stopped.output;
  EXPECT_EQ(stopped.output.rfind("error: stopped by SIGTERM at t = ", 0), 0u) << stopped.output;
  EXPECT_NE(stopped.output.find("kept in '" + dir.file("trace.csv") + "'"), std::string::npos)
      << stopped.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("trace.csv.partial")));
  expect_whole_rows(dir.file("trace.csv"));
  expect_whole_rows(dir.file("summary.csv"));

  const std::size_t summary_rows = lines_of(read_text(dir.file("summary.csv"))).size() - 1;
  dyson::runtime::testing::HarmonicOscillator network;
  const dyson::runtime::training::TrainingProgress progress =
      dyson::runtime::training::load_checkpoint(dir.file("weights.fox"), network);
  EXPECT_EQ(progress.iterations_completed, summary_rows);
  EXPECT_NE(stopped.output.find("checkpoint '" + dir.file("weights.fox") + "' is of iteration " +
                                std::to_string(summary_rows)),
            std::string::npos)
      << stopped.output;
}

// Ctrl-C (SIGINT) likewise, with exit status 130.
TEST(SimulatorMain, SigintExits130WithTraceKept) {
  ScratchDirectory dir;
  const Stopped stopped = stop_training_run(dir, SIGINT);
  EXPECT_EQ(stopped.exit_code, 130) << stopped.output;
  EXPECT_NE(stopped.output.find("stopped by SIGINT"), std::string::npos) << stopped.output;
  expect_whole_rows(dir.file("trace.csv"));
}

// A trace into a missing folder and an unreadable --load are errors naming the path, exit 1.
TEST(SimulatorMain, BadPathsAreUserErrors) {
  ScratchDirectory dir;
  Outcome outcome = run_simulator("--until 0.1 --trace " + dir.file("missing/trace.csv"));
  EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
  EXPECT_NE(
      outcome.output.find("error: cannot create trace '" + dir.file("missing/trace.csv") + "'"),
      std::string::npos)
      << outcome.output;
  outcome = run_simulator("--until 0.1 --load " + dir.file("absent.fox"));
  EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
  EXPECT_NE(outcome.output.find("error: --load: cannot read checkpoint '" + dir.file("absent.fox") +
                                "': No such file or directory"),
            std::string::npos)
      << outcome.output;
}

}  // namespace
