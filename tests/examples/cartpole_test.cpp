// The proof that FOX learns (issue 5): the cart-pole of examples/cartpole, trained from zero
// weights with the default (fixed) seed, balances for 10,000 control steps of 0.02 s within
// 100 iterations; the same controller with learning off fails every iteration.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/support/dyson_run.hpp"

namespace dyson::examples {
namespace {

using test_support::read_text;
using test_support::split_commas;
using test_support::WorkDirectory;

// The `duration` column of an iteration summary (iteration,duration,end,...).
std::vector<double> durations_of(const std::filesystem::path& summary) {
  std::vector<double> durations;
  std::istringstream lines(read_text(summary));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(split_commas(line).at(1), "duration");
  while (std::getline(lines, line)) durations.push_back(std::stod(split_commas(line).at(1)));
  return durations;
}

std::vector<double> train(WorkDirectory& work, const std::string& summary, bool learning) {
  std::vector<std::string> args{"--dt",
                                "0.02",
                                "--iterations",
                                "100",
                                "--iteration-time",
                                "200",
                                "--stop-after-successes",
                                "1",
                                "--fail-when",
                                "fell",
                                "--summary",
                                work.file(summary).string(),
                                "--signals",
                                "theta",
                                "--quiet"};
  if (!learning) args.push_back("--no-learning");
  const auto run = work.run("examples/cartpole/cartpole.dnd", args);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  return durations_of(work.file(summary));
}

// Learns: some iteration within the first 100 reaches the 200 s time limit (10,000 steps), and
// not the first one (it starts knowing nothing).
TEST(CartPole, LearnsToBalanceWithinOneHundredIterations) {
  WorkDirectory work;
  const auto durations = train(work, "summary.csv", true);
  ASSERT_FALSE(durations.empty());
  EXPECT_LT(durations.front(), 5.0) << "the untrained controller should fall at once";
  EXPECT_LE(durations.size(), 100u);
  EXPECT_DOUBLE_EQ(durations.back(), 200.0) << "no iteration balanced for 10,000 steps";
}

// The ablation: with learning off the same controller never balances.
TEST(CartPole, WithoutLearningEveryIterationFails) {
  WorkDirectory work;
  const auto durations = train(work, "ablation.csv", false);
  ASSERT_EQ(durations.size(), 100u);
  for (double d : durations) EXPECT_LT(d, 200.0);
}

}  // namespace
// Regression: train.sh's training gives, bit for bit, the summary committed in
// tests/examples/golden/cartpole_summary.csv (see Hopper.TrainingSummaryIsUnchangedBitForBit).
TEST(CartPole, TrainingSummaryIsUnchangedBitForBit) {
  WorkDirectory work;
  const auto summary = work.file("summary.csv");
  const auto run = work.run("examples/cartpole/cartpole.dnd",
                            {"--dt", "0.02", "--iterations", "100", "--iteration-time", "200",
                             "--stop-after-successes", "3", "--fail-when", "fell", "--summary",
                             summary.string(), "--summary-signals", "theta,x", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_EQ(read_text(summary), read_text(std::filesystem::path(DYSON_SOURCE_DIR) /
                                          "tests/examples/golden/cartpole_summary.csv"));
}

}  // namespace dyson::examples
