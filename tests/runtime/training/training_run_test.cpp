#include "runtime/training/training_run.hpp"

#include <gtest/gtest.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/output/number_text.hpp"
#include "runtime/run_error.hpp"
#include "runtime/simulation/run_command.hpp"
#include "tests/runtime/run_support.hpp"
#include "tests/runtime/scratch_directory.hpp"
#include "tests/runtime/test_networks.hpp"

namespace dyson::runtime::training {
namespace {

using testing::run_error_of;

using testing::read_text;
using testing::ScratchDirectory;
using testing::TrainingToy;

struct SummaryRow {
  int iteration;
  double duration;
  std::string end;
  std::vector<double> values;
};

std::vector<SummaryRow> read_summary(const std::string& path, std::string* header = nullptr) {
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  if (header != nullptr) *header = line;
  std::vector<SummaryRow> rows;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string field;
    SummaryRow row{};
    std::getline(fields, field, ',');
    row.iteration = std::stoi(field);
    std::getline(fields, field, ',');
    row.duration = output::parse_finite_double(field).value();
    std::getline(fields, row.end, ',');
    while (std::getline(fields, field, ','))
      row.values.push_back(output::parse_finite_double(field).value());
    rows.push_back(row);
  }
  return rows;
}

simulation::RunOptions training_options(const ScratchDirectory& dir, int iterations) {
  simulation::RunOptions options;
  options.iterations = iterations;
  options.iteration_time = 1.0;
  options.fail_when = "fell";
  options.summary = dir.file("summary.csv");
  options.summary_signals = {"clock", "steps", "fell"};
  options.quiet = true;
  return options;
}

// Each iteration starts from the initial state (the clock and the discrete step count end equal
// to the iteration's own duration), the learner keeps its weights (so iterations last longer
// and longer: about (0.1 + 0.001 w0) / 0.9 s), and every iteration ends as failed.
TEST(TrainingRun, IterationsResetStateAndKeepWeights) {
  ScratchDirectory dir;
  TrainingToy network;
  simulation::run_command(network, training_options(dir, 4), std::cout);
  std::string header;
  const std::vector<SummaryRow> rows = read_summary(dir.file("summary.csv"), &header);
  EXPECT_EQ(header, "iteration,duration,end,clock,steps,fell");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(network.learner().iterations, 4);
  double w0 = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const SummaryRow& row = rows[k];
    EXPECT_EQ(row.iteration, static_cast<int>(k) + 1);
    EXPECT_EQ(row.end, "failed");
    EXPECT_NEAR(row.duration, (0.1 + 0.001 * w0) / 0.9, 2e-3) << "iteration " << k + 1;
    EXPECT_NEAR(row.values[0], row.duration, 1e-12);                 // the clock restarted at 0
    EXPECT_NEAR(row.values[1], std::round(row.duration / 1e-3), 0);  // so did the step count
    EXPECT_EQ(row.values[2], 1.0);
    if (k > 0) {
      EXPECT_GT(row.duration, rows[k - 1].duration);
    }
    w0 += 0.1 * row.values[1];  // one learning update per step
  }
  EXPECT_NEAR(network.learner().weights()[0], w0, 1e-9);
}

// With --no-learning the weights stay and every iteration lasts as long as the first.
TEST(TrainingRun, NoLearningKeepsWeights) {
  ScratchDirectory dir;
  TrainingToy network;
  simulation::RunOptions options = training_options(dir, 3);
  options.no_learning = true;
  simulation::run_command(network, options, std::cout);
  const std::vector<SummaryRow> rows = read_summary(options.summary);
  ASSERT_EQ(rows.size(), 3u);
  for (const SummaryRow& row : rows) EXPECT_EQ(row.duration, rows[0].duration);
  EXPECT_EQ(network.learner().weights()[0], 0.0);
  EXPECT_FALSE(network.learner().learning);
}

// An iteration that does not fail ends at the time limit; --stop-after-successes 2 stops the run
// after two of them in a row.
TEST(TrainingRun, TimeLimitAndStopAfterSuccesses) {
  ScratchDirectory dir;
  TrainingToy network;
  simulation::RunOptions options = training_options(dir, 10);
  options.iteration_time = 0.05;
  options.stop_after_successes = 2;
  simulation::run_command(network, options, std::cout);
  const std::vector<SummaryRow> rows = read_summary(options.summary);
  ASSERT_EQ(rows.size(), 2u);
  for (const SummaryRow& row : rows) {
    EXPECT_EQ(row.end, "time_limit");
    EXPECT_EQ(row.duration, 0.05);
    EXPECT_EQ(row.values[2], 0.0);
  }
}

// A run of 3 iterations, resumed from its checkpoint up to 5, gives the very summary and
// checkpoint of a straight run of 5; a summary row written after the last checkpoint (a crash
// between the two) is dropped on resume.
TEST(TrainingRun, ResumeContinuesNumberingSummaryAndWeights) {
  ScratchDirectory straight_dir, resumed_dir;
  simulation::RunOptions straight = training_options(straight_dir, 5);
  straight.save = straight_dir.file("weights.ckpt");
  TrainingToy straight_network;
  simulation::run_command(straight_network, straight, std::cout);

  simulation::RunOptions first = training_options(resumed_dir, 3);
  first.save = resumed_dir.file("weights.ckpt");
  TrainingToy first_network;
  simulation::run_command(first_network, first, std::cout);
  ASSERT_EQ(read_summary(first.summary).size(), 3u);
  std::ofstream(first.summary, std::ios::app) << "4,0.5,failed,0.5,500,1\n";  // not checkpointed

  simulation::RunOptions resumed = first;
  resumed.iterations = 5;
  resumed.resume = first.save;
  TrainingToy resumed_network;
  simulation::run_command(resumed_network, resumed, std::cout);
  EXPECT_EQ(resumed_network.learner().iterations, 2);
  EXPECT_EQ(read_text(resumed.summary), read_text(straight.summary));
  EXPECT_EQ(read_text(resumed.save), read_text(straight.save));
  EXPECT_EQ(resumed_network.learner().weights()[0], straight_network.learner().weights()[0]);
}

// A checkpoint that cannot be written stops the run, and the message says what the files hold:
// the summary has the iteration's row, the checkpoint was never written (before, the message
// said it was of that iteration).
TEST(TrainingRun, FailedCheckpointWriteSaysWhatTheFilesHold) {
  ScratchDirectory dir;
  simulation::RunOptions options = training_options(dir, 3);
  options.save = dir.file("weights.ckpt");
  std::filesystem::create_directory(options.save + ".partial");  // where the write goes first
  TrainingToy network;
  const std::string error = run_error_of(network, options);
  EXPECT_NE(error.find("cannot create checkpoint"), std::string::npos) << error;
  EXPECT_NE(error.find("summary '" + options.summary + "' holds iterations 1 to 1"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("checkpoint '" + options.save + "' not written (no iteration saved)"),
            std::string::npos)
      << error;
  EXPECT_EQ(read_summary(options.summary).size(), 1u);
  EXPECT_FALSE(std::filesystem::exists(options.save));
}

// --load takes the weights but starts the numbering and the summary afresh.
TEST(TrainingRun, LoadStartsNumberingAfresh) {
  ScratchDirectory dir;
  simulation::RunOptions first = training_options(dir, 2);
  first.save = dir.file("weights.ckpt");
  TrainingToy trained;
  simulation::run_command(trained, first, std::cout);
  const double first_second = read_summary(first.summary)[1].duration;

  simulation::RunOptions loaded = training_options(dir, 1);
  loaded.load = first.save;
  TrainingToy network;
  simulation::run_command(network, loaded, std::cout);
  const std::vector<SummaryRow> rows = read_summary(loaded.summary);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].iteration, 1);
  EXPECT_GT(rows[0].duration, first_second);  // it starts where the trained weights left off
}

// Learning blocks that exist only from the network's first reset() on (as generated FOX units)
// get their checkpoint all the same.
TEST(TrainingRun, LoadsIntoLearnersBuiltAtFirstReset) {
  ScratchDirectory dir;
  simulation::RunOptions first = training_options(dir, 2);
  first.save = dir.file("weights.ckpt");
  TrainingToy trained;
  simulation::run_command(trained, first, std::cout);

  simulation::RunOptions resumed = training_options(dir, 3);
  resumed.resume = first.save;
  TrainingToy lazy(3, "k1", true);
  simulation::run_command(lazy, resumed, std::cout);
  EXPECT_EQ(read_summary(resumed.summary).size(), 3u);
  EXPECT_GT(lazy.learner().weights()[0], trained.learner().weights()[0]);
}

// The trace of several iterations holds them all, with an `iteration` column first and the time
// starting at 0 in each.
TEST(TrainingRun, TraceHasIterationColumn) {
  ScratchDirectory dir;
  TrainingToy network;
  simulation::RunOptions options = training_options(dir, 2);
  options.trace = dir.file("trace.csv");
  options.signals = {"clock"};
  simulation::run_command(network, options, std::cout);
  std::istringstream in(read_text(options.trace));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "iteration,time,clock");
  std::getline(in, line);
  EXPECT_EQ(line, "1,0,0");
  int restarts = 0;
  std::string previous;
  while (std::getline(in, line)) {
    if (line.rfind("2,0,", 0) == 0) ++restarts;
    previous = line;
  }
  EXPECT_EQ(restarts, 1);
  EXPECT_EQ(previous.rfind("2,", 0), 0u);
}

// --succeed-when ends an iteration as succeeded at the first sample where its signal holds, and
// successes count towards --stop-after-successes.
TEST(TrainingRun, SucceedWhenEndsIterationsAsSucceeded) {
  ScratchDirectory dir;
  TrainingToy network;
  simulation::RunOptions options = training_options(dir, 5);
  options.fail_when.clear();
  options.succeed_when = "done";
  options.stop_after_successes = 2;
  simulation::run_command(network, options, std::cout);
  const std::vector<SummaryRow> rows = read_summary(dir.file("summary.csv"));
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) {
    EXPECT_EQ(row.end, "succeeded");
    EXPECT_NEAR(row.duration, 0.25, 1e-12);
  }
}

// --fail-when must name a boolean signal; unknown names get suggestions.
TEST(TrainingRun, FailWhenMustBeBooleanSignal) {
  ScratchDirectory dir;
  TrainingToy network;
  simulation::RunOptions options = training_options(dir, 2);
  options.fail_when = "clock";
  EXPECT_NE(
      run_error_of(network, options).find("--fail-when clock: the signal (toy.dnd:2) is real"),
      std::string::npos)
      << run_error_of(network, options);
  options.fail_when = "fel";
  EXPECT_NE(run_error_of(network, options)
                .find("--fail-when: unknown signal 'fel'; did you mean 'fell'?"),
            std::string::npos)
      << run_error_of(network, options);
}

// Without --summary-signals the summary has only the three fixed columns.
TEST(TrainingRun, SummaryWithoutSignals) {
  ScratchDirectory dir;
  TrainingToy network;
  simulation::RunOptions options = training_options(dir, 1);
  options.summary_signals.clear();
  simulation::run_command(network, options, std::cout);
  std::string header;
  const std::vector<SummaryRow> rows = read_summary(options.summary, &header);
  EXPECT_EQ(header, "iteration,duration,end");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].values.empty());
}

// A summary whose columns differ from this run's is not continued.
TEST(TrainingRun, ResumeRefusesSummaryWithOtherColumns) {
  ScratchDirectory dir;
  simulation::RunOptions first = training_options(dir, 1);
  first.save = dir.file("weights.ckpt");
  TrainingToy network;
  simulation::run_command(network, first, std::cout);
  simulation::RunOptions resumed = first;
  resumed.iterations = 2;
  resumed.resume = first.save;
  resumed.summary_signals = {"clock"};
  TrainingToy again;
  EXPECT_NE(run_error_of(again, resumed).find("are not this run's"), std::string::npos);
}

// The progress line names the iteration, its duration, the best so far and the speed.
TEST(TrainingRun, ProgressText) {
  EXPECT_EQ(progress_text(12, 34.56, 120.0, 850.0),
            "iteration 12: 34.6 s, best 120.0 s, 850 simulated s per s");
}

}  // namespace
}  // namespace dyson::runtime::training
