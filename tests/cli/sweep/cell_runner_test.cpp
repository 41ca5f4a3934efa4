#include "cli/sweep/cell_runner.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/dyson_run.hpp"

namespace dyson::cli::sweep {
namespace {

using test_support::WorkDirectory;

// A training's iteration summary (training_run.hpp): iteration, duration, end, signals.
constexpr const char* kSummary =
    "iteration,duration,end,laps,k1\n"
    "1,2.5,failed,0,0.03\n"
    "2,300,time_limit,1,0.12\n"
    "3,127.5,succeeded,3,0.17\n";

CellResult read(const std::filesystem::path& path, bool needs_succeeded) {
  CellCommand command;
  command.summary_signals = {"laps", "k1"};
  command.success_needs_succeeded = needs_succeeded;
  CellResult result;
  read_iteration_summary(path, command, result);
  return result;
}

TEST(SweepCellRunner, TheSummaryGivesIterationsFallsAndTheFirstSuccess) {
  WorkDirectory work;
  const auto path = work.file("summary.csv");
  std::ofstream(path) << kSummary;
  const CellResult succeeded = read(path, true);
  EXPECT_EQ(succeeded.iterations, 3);
  EXPECT_EQ(succeeded.falls, 1);
  EXPECT_DOUBLE_EQ(succeeded.simulated_seconds, 430.0);
  EXPECT_EQ(succeeded.first_success, 3);  // --succeed-when: the first iteration that succeeded
  EXPECT_EQ(succeeded.final_values, (std::vector<std::string>{"3", "0.17"}));
  EXPECT_EQ(read(path, false).first_success, 2);  // else the first that did not fail
  // A run that stopped before its first iteration ended wrote no summary.
  const CellResult none = read(work.file("absent.csv"), true);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_FALSE(none.first_success);
}

TEST(SweepCellRunner, RefusesASummaryThatIsNotOne) {
  WorkDirectory work;
  const auto path = work.file("summary.csv");
  for (const char* rows : {"1,2.5,failed,0\n", "1,x,failed,0,0\n", "one,2.5,time_limit,0,0\n"}) {
    std::ofstream(path, std::ios::trunc) << "iteration,duration,end,laps,k1\n" << rows;
    EXPECT_THROW(read(path, false), ResultsError) << rows;
  }
}

}  // namespace
}  // namespace dyson::cli::sweep
