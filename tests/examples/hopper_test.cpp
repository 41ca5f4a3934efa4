// Issue 6's learning bound: the hopping monoped of examples/hopper, trained from zero FOX weights,
// first hops three laps of the square course over the ramp without falling within 20
// iterations; with learning off the same controller falls before it finishes the first lap.
//
// The hopping is chaotic over a minute: a rounding-level change to the physics could change
// which iteration succeeds, and for some seed whether one does. So the bound is checked over
// kSeeds fixed seeds (each drawing the CMACs' tables), as a rate: a single seed's pass or fail
// would say more about the build's rounding than about the learning. docs/hopper.md has the
// measured rates (64 of 64 seeds, each at its fourth iteration); the bound leaves one seed of
// margin.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/support/dyson_run.hpp"
#include "tests/support/sanitizer_build.hpp"

namespace dyson::examples {
namespace {

using test_support::read_text;
using test_support::split_commas;
using test_support::WorkDirectory;

struct Iteration {
  double duration;
  std::string end;
  double laps;
};

// The rows of an iteration summary written with --summary-signals laps.
std::vector<Iteration> iterations_of(const std::filesystem::path& summary) {
  std::vector<Iteration> rows;
  std::istringstream lines(read_text(summary));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "iteration,duration,end,laps");
  while (std::getline(lines, line)) {
    const auto fields = split_commas(line);
    rows.push_back({std::stod(fields.at(1)), fields.at(2), std::stod(fields.at(3))});
  }
  return rows;
}

std::vector<Iteration> train(WorkDirectory& work, const std::string& summary, int iterations,
                             bool learning, int seed = 1) {
  std::vector<std::string> args{"--dt",
                                "0.001",
                                "--iterations",
                                std::to_string(iterations),
                                "--iteration-time",
                                "300",
                                "--stop-after-successes",
                                "1",
                                "--fail-when",
                                "fell",
                                "--succeed-when",
                                "done",
                                "--summary",
                                work.file(summary).string(),
                                "--summary-signals",
                                "laps",
                                "--signals",
                                "x",
                                "--quiet"};
  if (!learning) args.push_back("--no-learning");
  args.insert(args.end(), {"--set", "learn.seed=" + std::to_string(seed)});
  const auto run = work.run("examples/hopper/hopper.dnd", args);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  return iterations_of(work.file(summary));
}

// The untrained hopper falls within seconds; for at least kMinSuccesses of kSeeds seeds, one of
// the first 20 iterations does three laps (and training stops there). The sanitizers' short form
// trains 3 seeds, and each must learn.
TEST(Hopper, LearnsThreeLapsWithinTwentyIterationsForMostSeeds) {
  constexpr int kSeeds = test_support::kSanitizerBuild ? 3 : 12;
  constexpr int kMinSuccesses = test_support::kSanitizerBuild ? 3 : 11;
  int successes = 0;
  std::string record;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    WorkDirectory work;
    const auto rows = train(work, "summary.csv", 20, true, seed);
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(rows.front().end, "failed");
    EXPECT_LT(rows.front().duration, 10.0) << "the untrained controller should fall at once";
    for (std::size_t i = 0; i + 1 < rows.size(); ++i) EXPECT_EQ(rows[i].end, "failed");
    const bool learned = rows.back().end == "succeeded";
    if (learned) {
      EXPECT_EQ(rows.back().laps, 3.0);
      ++successes;
    }
    record += " " + std::to_string(seed) + ":" + (learned ? std::to_string(rows.size()) : "-");
  }
  RecordProperty("first_success_by_seed", record);
  EXPECT_GE(successes, kMinSuccesses) << "first iteration with three laps, by seed:" << record;
}

// The ablation: with learning off (k1 = k4 = 0) it falls before finishing the first lap.
TEST(Hopper, WithoutLearningFallsBeforeTheFirstLap) {
  WorkDirectory work;
  const auto rows = train(work, "ablation.csv", 1, false);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows.front().end, "failed");
  EXPECT_EQ(rows.front().laps, 0.0);
}

}  // namespace
// Regression: train.sh's training (seed 1) gives, bit for bit, the summary committed in
// tests/examples/golden/hopper_summary.csv. A change that moves RK4's results by a rounding
// (the physics, the integrator, FOX, the event handling) shows here; if it is meant, say so and
// commit the new summary (the command: examples/hopper/train.sh's first `dyson run`).
TEST(Hopper, TrainingSummaryIsUnchangedBitForBit) {
  WorkDirectory work;
  const auto summary = work.file("summary.csv");
  const auto run = work.run(
      "examples/hopper/hopper.dnd",
      {"--dt", "0.001", "--iterations", "20", "--iteration-time", "300", "--stop-after-successes",
       "1", "--fail-when", "fell", "--succeed-when", "done", "--summary", summary.string(),
       "--summary-signals", "laps,x,y,k1,k4", "--signals", "x", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_EQ(read_text(summary), read_text(std::filesystem::path(DYSON_SOURCE_DIR) /
                                          "tests/examples/golden/hopper_summary.csv"));
}

}  // namespace dyson::examples
