// Reading traces (trace_compare/trace_table.hpp): columns, iterations, and located errors for
// files that are not traces.
#include "cli/trace_compare/trace_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "tests/support/dyson_run.hpp"

namespace dyson::cli::trace_compare {
namespace {

using test_support::WorkDirectory;

std::string write(const WorkDirectory& work, const std::string& text) {
  const auto path = work.file("trace.csv").string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    read_trace_table(path);
  } catch (const TraceTableError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TraceTable, ReadsTheColumnsOfATrace) {
  WorkDirectory work;
  const auto t = read_trace_table(write(work, "time,theta,hold.force\n0,1,nan\n0.5,2e-3,-4\n"));
  EXPECT_FALSE(t.has_iteration);
  EXPECT_EQ(t.time, (std::vector<double>{0, 0.5}));
  EXPECT_EQ(t.signal_names, (std::vector<std::string>{"theta", "hold.force"}));
  EXPECT_EQ(*t.signal("theta"), (std::vector<double>{1, 2e-3}));
  EXPECT_TRUE(std::isnan(t.signal("hold.force")->at(0)));
  EXPECT_EQ(t.signal("time"), nullptr);
  ASSERT_EQ(t.iterations().size(), 1u);
  EXPECT_EQ(t.iterations()[0].end, 2u);
}

// A training run's trace: time starts again in each iteration, which is not going back.
TEST(TraceTable, ReadsTheIterationsOfATrainingRun) {
  WorkDirectory work;
  const auto t = read_trace_table(
      write(work, "iteration,time,x\r\n1,0,1\r\n1,1,2\r\n2,0,3\r\n2,1,4\r\n2,2,5\r\n"));
  EXPECT_TRUE(t.has_iteration);
  const auto iterations = t.iterations();
  ASSERT_EQ(iterations.size(), 2u);
  EXPECT_EQ(iterations[1].iteration, 2.0);
  EXPECT_EQ(iterations[1].begin, 2u);
  EXPECT_EQ(iterations[1].end, 5u);
  EXPECT_EQ(*t.signal("x"), (std::vector<double>{1, 2, 3, 4, 5}));
}

TEST(TraceTable, BadFilesAreLocatedErrors) {
  WorkDirectory work;
  const auto missing = work.file("missing.csv").string();
  EXPECT_EQ(error_of(missing),
            missing + ": error: cannot read the trace: No such file or directory");
  auto path = write(work, "time,theta\n0,1\n0.1,x1\n");
  EXPECT_EQ(error_of(path), path + ":3: error: 'x1' in the column 'theta' is not a number");
  path = write(work, "time,theta,omega\n0,1\n");
  EXPECT_EQ(error_of(path), path + ":2: error: 2 fields, but the header has 3");
  path = write(work, "theta,time\n1,0\n");
  EXPECT_EQ(error_of(path), path +
                                ":1: error: the header does not start with a `time` column "
                                "(expected `time,<signal>,...` or `iteration,time,<signal>,...`)");
  path = write(work, "");
  EXPECT_EQ(error_of(path), path + ":1: error: no header (expected `time,<signal>,...`)");
  path = write(work, "time,a\n1,0\n0.5,0\n");
  EXPECT_EQ(error_of(path), path + ":3: error: the time 0.5 is before the previous row's 1");
  path = write(work, "time,a,a\n");
  EXPECT_EQ(error_of(path), path + ":1: error: the column 'a' appears twice");
}

}  // namespace
}  // namespace dyson::cli::trace_compare
