// Issue 17: the JIT (the default of `dyson run`) and the ahead-of-time simulator (`--aot`, g++)
// give the same bytes: every system among the examples, the golden files and the trace tests is
// run both ways and the traces compared byte for byte; so are a training run's trace, summary
// and learned weights (FOX units), and runs under CVODE, whose events go through the zero
// crossings and the forced comparisons.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/dyson_run.hpp"

namespace {

namespace fs = std::filesystem;
using dyson::test_support::read_text;
using dyson::test_support::WorkDirectory;

// Every DND file under these folders that declares a system (paths relative to the source root).
std::vector<std::string> systems() {
  std::vector<std::string> found;
  for (const char* folder : {"examples", "tests/compiler/golden", "tests/compiler/trace"}) {
    for (const auto& entry :
         fs::recursive_directory_iterator(fs::path(DYSON_SOURCE_DIR) / folder)) {
      if (entry.path().extension() != ".dnd") continue;
      if (entry.path().filename().string().starts_with("fail_")) continue;
      std::ifstream in(entry.path());
      std::string line;
      bool has_system = false;
      while (std::getline(in, line)) has_system = has_system || line.starts_with("system ");
      if (has_system) found.push_back(fs::relative(entry.path(), DYSON_SOURCE_DIR).string());
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

// A gtest name for a path: letters and digits only.
std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name;
  for (char c : info.param) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

// Runs `file` both ways with `args`; expects each to succeed and the files written under
// `outputs` (names; each passed after its option) to be the same bytes.
void expect_same(WorkDirectory& work, const std::string& file, std::vector<std::string> args,
                 const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<std::string> jit = args, aot = args;
  for (const auto& [option, name] : outputs) {
    jit.insert(jit.end(), {option, work.file("jit_" + name).string()});
    aot.insert(aot.end(), {option, work.file("aot_" + name).string()});
  }
  aot.push_back("--aot");
  const auto jit_run = work.run(file, jit);
  ASSERT_EQ(jit_run.exit_code, 0) << jit_run.stderr_text;
  const auto aot_run = work.run(file, aot);
  ASSERT_EQ(aot_run.exit_code, 0) << aot_run.stderr_text;
  for (const auto& [option, name] : outputs) {
    const std::string a = read_text(work.file("jit_" + name));
    const std::string b = read_text(work.file("aot_" + name));
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == b) << file << ": " << name << " differs between the JIT and --aot";
  }
}

class JitIdentity : public ::testing::TestWithParam<std::string> {};

TEST_P(JitIdentity, TraceIsTheSameBytesAsTheAheadOfTimeSimulators) {
  WorkDirectory work;
  expect_same(work, GetParam(), {"--until", "2"}, {{"--trace", "trace.csv"}});
}

INSTANTIATE_TEST_SUITE_P(Systems, JitIdentity, ::testing::ValuesIn(systems()), test_name);

TEST(JitIdentity, EveryFolderHasSystems) {
  const auto all = systems();
  for (const char* folder :
       {"examples/hopper", "examples/biped", "tests/compiler/golden/", "tests/compiler/trace/"}) {
    EXPECT_TRUE(std::any_of(all.begin(), all.end(), [&](const std::string& f) {
      return f.starts_with(folder);
    })) << folder;
  }
}

// FOX units learning over iterations: the trace, the summary and the weights.
TEST(JitIdentity, TrainingGivesTheSameWeights) {
  WorkDirectory work;
  expect_same(work, "examples/hopper/hopper.dnd",
              {"--iterations", "3", "--iteration-time", "4", "--fail-when", "fell", "--quiet"},
              {{"--trace", "trace.csv"}, {"--summary", "summary.csv"}, {"--save", "w.fox"}});
}

// Variable steps and located events: zero crossings, forced comparisons, time events.
TEST(JitIdentity, CvodeEventsAreTheSame) {
  for (const char* file :
       {"tests/compiler/trace/events_machine.dnd", "tests/compiler/trace/events_timers.dnd",
        "tests/compiler/trace/bouncing_ball.dnd", "tests/compiler/trace/events_compound.dnd"}) {
    WorkDirectory work;
    expect_same(work, file, {"--until", "3", "--solver", "cvode-adams"}, {{"--trace", "t.csv"}});
  }
}

}  // namespace

namespace {

// A network the JIT refuses (a bug in Dyson; $DYSON_JIT_FAULT makes it refuse on purpose) is
// reported as an internal error naming the system, then run ahead of time: same exit status,
// same trace.
TEST(JitIdentity, ARefusedNetworkIsReportedAndRunAheadOfTime) {
  WorkDirectory work;
  const std::string file = "examples/pendulum/pendulum.dnd";
  const auto normal = work.run(file, {"--until", "0.5", "--trace", work.file("a.csv").string()});
  ASSERT_EQ(normal.exit_code, 0) << normal.stderr_text;
  ASSERT_EQ(setenv("DYSON_JIT_FAULT", "1", 1), 0);
  const auto refused = work.run(file, {"--until", "0.5", "--trace", work.file("b.csv").string()});
  ASSERT_EQ(unsetenv("DYSON_JIT_FAULT"), 0);
  ASSERT_EQ(refused.exit_code, 0) << refused.stderr_text;
  EXPECT_NE(refused.stderr_text.find("internal error: the JIT refused system 'Pendulum' "
                                     "(examples/pendulum/pendulum.dnd:5)"),
            std::string::npos)
      << refused.stderr_text;
  EXPECT_NE(refused.stderr_text.find("building it ahead of time instead"), std::string::npos)
      << refused.stderr_text;
  EXPECT_TRUE(read_text(work.file("a.csv")) == read_text(work.file("b.csv")));
}

}  // namespace
