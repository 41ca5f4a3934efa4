// Issue 17: the JIT (the default of `dyson run`) and the ahead-of-time simulator (`--aot`, g++)
// give the same bytes: every system among the examples, the golden files and the trace tests is
// run both ways and the traces compared byte for byte; so are a training run's trace, summary
// and learned weights (FOX units), and runs under CVODE, whose events go through the zero
// crossings and the forced comparisons.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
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

// The learners' configurations in a checkpoint (runtime/training/checkpoint.hpp's format version
// 2), one "learner: setting = value" line each, in the file's order.
std::vector<std::string> checkpoint_configurations(const std::string& bytes) {
  std::size_t at = 0;
  const auto take = [&](std::size_t n) {
    if (at + n > bytes.size()) throw std::runtime_error("the checkpoint ends early");
    const std::string part = bytes.substr(at, n);
    at += n;
    return part;
  };
  const auto u32 = [&] {
    std::uint32_t v = 0;
    std::memcpy(&v, take(4).data(), 4);  // little-endian, as this machine
    return v;
  };
  const auto text = [&] { return take(u32()); };
  if (take(8) != "DYSONCKP" || u32() != 2) throw std::runtime_error("not a version 2 checkpoint");
  text();           // the network's name
  take(8 + 8 + 8);  // the training progress
  const std::uint32_t learners = u32();
  std::vector<std::string> lines;
  for (std::uint32_t l = 0; l < learners; ++l) {
    const std::string learner = text();
    take(8);  // the weight count
    const std::uint32_t settings = u32();
    for (std::uint32_t k = 0; k < settings; ++k) {
      const std::string name = text();
      lines.push_back(learner + ": " + name + " = " + text());
    }
  }
  return lines;
}

// Every setting a DND `fox` block takes, none at its default, on a unit at the control period and
// one under a module sample rate with `hold`: both paths build the same units (the same
// checkpoint, configurations and weights, byte for byte), and each setting reached its unit.
TEST(JitIdentity, EveryFoxSettingConfiguresTheUnitsAlike) {
  WorkDirectory work;
  expect_same(work, "tests/compiler/jit/fox_every_setting.dnd", {"--until", "2", "--dt", "0.005"},
              {{"--trace", "trace.csv"}, {"--save", "w.fox"}});
  const auto lines = checkpoint_configurations(read_text(work.file("jit_w.fox")));
  const std::string all = [&] {
    std::string joined;
    for (const auto& line : lines) joined += line + "\n";
    return joined;
  }();
  for (const char* expected : {
           "fast: the number of inputs = 2",
           "fast: input 1 = in [-1, 1] / 41",
           "fast: input 2 = in [0, 4] / 97",
           "fast: n_a = 11",
           "fast: weights = 5003",
           "fast: seed = 5",
           "fast: the control period = 0.005 s",
           "fast: the eligibility = second order (t_max)",
           "fast: t_max = 0.25 s",
           "fast: alpha2 = 0.01",
           "fast: alpha1 = 0.005",
           "fast: beta = 0.002",
           "fast: min = -1",
           "fast: max = 2",
           "fast: gate_error = false",
           "fast: gate_edge = true",
           "fast: hold = false",
           "r.slow: the number of inputs = 2",
           "r.slow: input 1 = in [-2, 2] / 37",
           "r.slow: input 2 = in [-1, 1.25] / 23",
           "r.slow: n_a = 9",
           "r.slow: weights = 4099",
           "r.slow: seed = 7",
           "r.slow: the control period = 0.02 s",
           "r.slow: the eligibility = first order (tau)",
           "r.slow: tau = 0.3 s",
           "r.slow: alpha2 = 0.02",
           "r.slow: alpha1 = 0.005",
           "r.slow: beta = 0.001",
           "r.slow: min = -0.75",
           "r.slow: max = 1.5",
           "r.slow: gate_error = true",
           "r.slow: gate_edge = false",
           "r.slow: hold = true",
       }) {
    EXPECT_NE(all.find(std::string(expected) + "\n"), std::string::npos)
        << "missing '" << expected << "' in\n"
        << all;
  }
}

// A count that is not a whole number (or out of its range), given through --set, is refused by
// both paths with the same message, naming the unit and the setting.
TEST(JitIdentity, NonWholeFoxSettingsAreRefusedAlike) {
  const std::pair<const char*, const char*> cases[] = {
      {"n=11.5", "error: FOX unit 'fast': setting n_a = 11.5 is not a whole number"},
      {"size=5003.25", "error: FOX unit 'fast': setting weights = 5003.25 is not a whole number"},
      {"res=40.5", "error: FOX unit 'fast': input 1's resolution = 40.5 is not a whole number"},
      {"seed=5.5", "error: FOX unit 'fast': setting seed = 5.5 is not a whole number"},
      {"seed=-3",
       "error: FOX unit 'fast': setting seed = -3 is out of range (0 to 18446744073709551615)"},
  };
  for (const auto& [set, message] : cases) {
    WorkDirectory work;
    const std::vector<std::string> args{"--until", "0.1", "--set", set};
    std::vector<std::string> aot = args;
    aot.push_back("--aot");
    const auto jit_run = work.run("tests/compiler/jit/fox_every_setting.dnd", args);
    const auto aot_run = work.run("tests/compiler/jit/fox_every_setting.dnd", aot);
    EXPECT_EQ(jit_run.exit_code, 1) << set << "\n" << jit_run.stderr_text;
    EXPECT_EQ(aot_run.exit_code, 1) << set << "\n" << aot_run.stderr_text;
    EXPECT_NE(jit_run.stderr_text.find(message), std::string::npos) << jit_run.stderr_text;
    EXPECT_NE(aot_run.stderr_text.find(message), std::string::npos) << aot_run.stderr_text;
  }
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
