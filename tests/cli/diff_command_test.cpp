// `dyson diff`: its report and exit status on small traces (in process), and end to end on the
// pendulum's traces with one gain changed.
#include "cli/diff_command.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/dyson_run.hpp"

namespace dyson::cli {
namespace {

using test_support::read_text;
using test_support::shell_quote;
using test_support::WorkDirectory;

struct Outcome {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string write(const WorkDirectory& work, const std::string& name, const std::string& text) {
  const auto path = work.file(name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

Outcome diff(const DiffCommandOptions& options) {
  std::ostringstream out, err;
  Outcome outcome;
  outcome.exit_code = run_diff_command(options, out, err);
  outcome.out = out.str();
  outcome.err = err.str();
  return outcome;
}

TEST(DiffCommand, ColumnsOfOneFileAreNamedAndTheCommonOnesCompared) {
  WorkDirectory work;
  const auto a = write(work, "a.csv", "time,x,only_a\n0,1,0\n1,2,0\n");
  const auto b = write(work, "b.csv", "time,only_b,x\n0,0,1\n0.5,0,1.5\n1,0,2.25\n");
  const auto r = diff({a, b, {}, 0.5, 0, 0});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "note: the column 'only_a' is only in " + a +
                       "\nnote: the column 'only_b' is only in " + b +
                       "\nx: inside the tube; largest difference 0.25 at t = 1 s\n");
  const auto outside = diff({a, b, {"x"}, 0.1, 0, 0});
  EXPECT_EQ(outside.exit_code, 1);
  EXPECT_NE(outside.out.find("x: outside the tube at t = 1 s by 0.15 (value 2.25, tube [1.9, "
                             "2.1]); largest distance outside 0.15 at t = 1 s\n"),
            std::string::npos)
      << outside.out;
}

TEST(DiffCommand, ErrorsExitWithTwoAndAMessage) {
  WorkDirectory work;
  const auto a = write(work, "a.csv", "time,x\n0,1\n1,2\n");
  const auto b = write(work, "b.csv", "time,y\n0,1\n1,2\n");
  const auto longer = write(work, "longer.csv", "time,x\n0,1\n1,2\n3,2\n");
  const auto missing = diff({a, b, {"x"}, 0, 0, 0});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, b + ": error: no column 'x' (named by --signals)\n");
  const auto no_common = diff({a, b, {}, 0, 0, 0});
  EXPECT_EQ(no_common.exit_code, 2);
  EXPECT_EQ(no_common.err, "dyson diff: error: " + a + " and " + b + " have no signal in common\n");
  const auto uncovered = diff({a, longer, {}, 0, 0, 0});
  EXPECT_EQ(uncovered.exit_code, 2);
  EXPECT_EQ(uncovered.err, longer +
                               ": error: 'x': t = 3 s is not covered: the reference spans [0, "
                               "1] s (of " +
                               a + ")\n");
  const auto empty = write(work, "empty.csv", "time,x\n");
  const auto no_rows = diff({empty, a, {}, 0, 0, 0});
  EXPECT_EQ(no_rows.exit_code, 2);
  EXPECT_EQ(no_rows.err, empty + ": error: the reference trace has no rows\n");
  EXPECT_EQ(diff({a, a, {}, -1, 0, 0}).exit_code, 2);
  EXPECT_EQ(diff({a, work.file("none.csv").string(), {}, 0, 0, 0}).exit_code, 2);
}

TEST(DiffCommand, NanIsAFailureNamingTheSignalAndInstant) {
  WorkDirectory work;
  const auto a = write(work, "a.csv", "time,x\n0,1\n1,2\n");
  const auto b = write(work, "b.csv", "time,x\n0,1\n0.5,nan\n1,2\n");
  const auto r = diff({a, b, {}, 1, 0, 0});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "x: NaN at t = 0.5 s in " + b + "\n");
}

// Training runs' traces are compared iteration by iteration (time starts again in each).
TEST(DiffCommand, TrainingTracesAreComparedIterationByIteration) {
  WorkDirectory work;
  const auto a = write(work, "a.csv", "iteration,time,x\n1,0,0\n1,1,1\n2,0,5\n2,1,5\n");
  const auto b = write(work, "b.csv", "iteration,time,x\n1,0,0\n1,1,1\n2,0,5\n2,1,6\n");
  const auto r = diff({a, b, {}, 0.5, 0, 0});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("x: outside the tube at iteration 2, t = 1 s by 0.5"), std::string::npos)
      << r.out;
  const auto plain = write(work, "plain.csv", "time,x\n0,0\n1,1\n");
  EXPECT_EQ(diff({a, plain, {}, 0, 0, 0}).exit_code, 2);
}

// Runs `dyson diff ARGS` from the source folder.
Outcome dyson_diff(const WorkDirectory& work, const std::vector<std::string>& args) {
  const auto out = work.file("diff_out.txt");
  const auto err = work.file("diff_err.txt");
  std::string command = "cd ";
  command += shell_quote(DYSON_SOURCE_DIR);
  command += " && ";
  command += shell_quote(DYSON_EXECUTABLE);
  command += " diff";
  for (const auto& arg : args) {
    command += " ";
    command += shell_quote(arg);
  }
  command += " >";
  command += shell_quote(out.string());
  command += " 2>";
  command += shell_quote(err.string());
  const int status = std::system(command.c_str());
  Outcome outcome;
  if (status != -1 && WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  outcome.out = read_text(out);
  outcome.err = read_text(err);
  return outcome;
}

// The pendulum with its gain 50 and 55: a trace equals itself, the changed gain is outside the
// tube (theta, at an instant), inside a tube wide enough; a missing file and a bad option are
// errors.
TEST(DiffCommand, PendulumWithAChangedGainIsOutsideTheTube) {
  WorkDirectory work;
  const auto a = work.file("a.csv").string();
  const auto b = work.file("b.csv").string();
  ASSERT_EQ(work.run("examples/pendulum/pendulum.dnd", {"--until", "2", "--trace", a}).exit_code,
            0);
  ASSERT_EQ(
      work.run("examples/pendulum/pendulum.dnd", {"--until", "2", "--set", "gain=55", "--trace", b})
          .exit_code,
      0);
  const auto same = dyson_diff(work, {a, a});
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.out.find("theta: inside the tube; largest difference 0 at"), std::string::npos)
      << same.out;
  const auto changed = dyson_diff(work, {a, b});
  EXPECT_EQ(changed.exit_code, 1) << changed.err;
  EXPECT_NE(changed.out.find("theta: outside the tube at t = "), std::string::npos) << changed.out;
  const auto wide = dyson_diff(work, {a, b, "--abs", "100"});
  EXPECT_EQ(wide.exit_code, 0) << wide.out << wide.err;
  const auto one =
      dyson_diff(work, {a, b, "--signals", "theta", "--abs", "0.05", "--time", "0.01"});
  EXPECT_EQ(one.exit_code, 0) << one.out << one.err;
  const auto missing = dyson_diff(work, {a, work.file("none.csv").string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.csv: error: cannot read the trace"), std::string::npos)
      << missing.err;
  EXPECT_EQ(dyson_diff(work, {a, b, "--abs", "x"}).exit_code, 2);
  EXPECT_EQ(dyson_diff(work, {a}).exit_code, 2);
}

}  // namespace
}  // namespace dyson::cli
