// The walking biped's first rungs (issue 14; examples/biped/biped.dnd, docs/biped.md): its LLJCs
// with the ankle's tilt feedback hold it standing, without that feedback it falls, the motion
// sequencer alone makes it fall within a few steps (thesis figure 7.13), world-frame balance
// keeps it stepping, a short training lengthens its iterations until one walks (7.12), the
// committed checkpoint walks, without hip side compensation it rocks (7.14), and the circle task
// turns it (7.19).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/dyson_run.hpp"
#include "tests/support/sanitizer_build.hpp"

namespace dyson::examples {
namespace {

using test_support::read_text;
using test_support::read_trace;
using test_support::WorkDirectory;

constexpr const char* kBiped = "examples/biped/biped.dnd";

// The sequencer stopped, learning off, and the stance ankles' walking set point (table 7.4's
// -0.12, a forward lean) at 0.
std::vector<std::string> standing(const WorkDirectory& work, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"--until",
                                "5",
                                "--dt",
                                "0.0005",
                                "--set",
                                "sequencer=0",
                                "--no-learning",
                                "--set",
                                "left.ankle_bias=0",
                                "--set",
                                "right.ankle_bias=0",
                                "--trace",
                                work.file("stand.csv").string(),
                                "--signals",
                                "z,y,phi,theta,left_touch,right_touch",
                                "--trace-every",
                                "20"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(Biped, LljcsHoldItStandingForFiveSeconds) {
  WorkDirectory work;
  const auto run = work.run(kBiped, standing(work));
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = read_trace(work.file("stand.csv"));
  const auto z = trace.column("z"), y = trace.column("y"), tilt = trace.column("phi"),
             lean = trace.column("theta"), left = trace.column("left_touch"),
             right = trace.column("right_touch"), time = trace.column("time");
  ASSERT_NEAR(time.back(), 5.0, 1e-9);
  for (std::size_t i = 0; i < time.size(); ++i) {
    // Landed from 5 mm, the pelvis settles about 9 mm below its standing height of 0.92 m.
    EXPECT_GT(z[i], 0.9) << time[i];
    EXPECT_LT(std::abs(tilt[i]), 0.03) << time[i];
    EXPECT_LT(std::abs(lean[i]), 1e-6) << time[i];
    EXPECT_LT(std::abs(y[i]), 0.02) << time[i];
    if (time[i] >= 0.1) {
      EXPECT_EQ(left[i], 1.0) << time[i];
      EXPECT_EQ(right[i], 1.0) << time[i];
    }
  }
  // At rest by the end: the last second moves the pelvis by less than a tenth of a millimetre.
  const std::size_t one_second = 40;  // rows: 20 steps of 0.5 ms each
  EXPECT_LT(std::abs(z.back() - z[z.size() - 1 - one_second]), 1e-4);
  EXPECT_LT(std::abs(tilt.back() - tilt[tilt.size() - 1 - one_second]), 1e-4);
}

TEST(Biped, WithoutTheAnkleTiltFeedbackItFallsBackwards) {
  // On table 7.1's ground the feet's four points each are too soft a base for the stiff LLJCs
  // alone: the whole robot tips back on its heels (docs/biped.md).
  WorkDirectory work;
  const auto run = work.run(
      kBiped, standing(work, {"--set", "left.ankle_tilt=0", "--set", "left.ankle_tilt_rate=0",
                              "--set", "right.ankle_tilt=0", "--set", "right.ankle_tilt_rate=0",
                              "--fail-when", "fell", "--summary", work.file("s.csv").string()}));
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto summary = read_text(work.file("s.csv"));
  EXPECT_NE(summary.find(",failed"), std::string::npos) << summary;
  const auto tilt = read_trace(work.file("stand.csv")).column("phi");
  // Backwards (positive), to near max_tilt = 0.8, where the iteration ends.
  EXPECT_GT(*std::max_element(tilt.begin(), tilt.end()), 0.6);
  EXPECT_GT(*std::min_element(tilt.begin(), tilt.end()), -0.01);
}

TEST(Biped, TheSequencerAloneFallsWithinFiveSeconds) {
  WorkDirectory work;
  // modules = 0: every term of table 7.4 but the sequencer's off, as in figure 7.13.
  const auto run =
      work.run(kBiped, {"--until", "5", "--dt", "0.0005", "--set", "modules=0", "--no-learning",
                        "--fail-when", "fell", "--summary", work.file("s.csv").string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto rows = read_text(work.file("s.csv"));
  // iteration,duration,end: one iteration, ended by the fall well before the 5 s.
  const std::string row = rows.substr(rows.find('\n') + 1);
  const double duration = std::stod(row.substr(row.find(',') + 1));
  EXPECT_NE(row.find(",failed"), std::string::npos) << rows;
  EXPECT_LT(duration, 5.0);
  EXPECT_GT(duration, 0.5);  // it steps before it falls, it does not collapse at once
}

// Every module with learning off: table 7.4 as written falls at the first single support; with
// world-frame balance (SIMBICON's rules, docs/biped.md) the same modules step on. The window is
// 15 s: at the default the first fall comes after 85.5 s, and 10% away from it in torso_pitch,
// torso_roll or step_width after 27-72 s.
double first_iteration(WorkDirectory& work, std::vector<std::string> extra,
                       const std::string& until = "15") {
  std::vector<std::string> args{"--until", until,           "--dt",
                                "0.0005",  "--no-learning", "--fail-when",
                                "fell",    "--summary",     work.file("s.csv").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = work.run(kBiped, args);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto rows = read_text(work.file("s.csv"));
  const std::string row = rows.substr(rows.find('\n') + 1);
  return std::stod(row.substr(row.find(',') + 1));
}

TEST(Biped, WorldFrameBalanceStepsWhereTheTableAsWrittenFalls) {
  WorkDirectory work;
  EXPECT_LT(first_iteration(work, {}), 2.5);
  EXPECT_NEAR(first_iteration(work, {"--set", "world_frame=1", "--set", "ramp=5"}), 15.0, 1e-9);
}

// examples/biped/trained_weights.fox.gz is examples/biped/train.sh's checkpoint (seed 1): the
// weights after the first iteration that walked 300 s. Unzipped into `work`: its path, or ""
// (with a failure) if gzip failed.
std::string trained_weights(WorkDirectory& work) {
  const std::string weights = work.file("trained.fox").string();
  const std::string unzip = "gzip -dc " +
                            test_support::shell_quote(std::string(DYSON_SOURCE_DIR) +
                                                      "/examples/biped/trained_weights.fox.gz") +
                            " > " + test_support::shell_quote(weights);
  if (std::system(unzip.c_str()) != 0) {
    ADD_FAILURE() << unzip;
    return "";
  }
  return weights;
}

// Frozen, the checkpoint's weights walk on where the untrained controller falls (after 85.5 s).
// The sanitizers' short form loads the checkpoint and walks 10 s on it; the contrast with the
// untrained controller, whose fall comes after 85.5 s, is the Release build's.
TEST(Biped, TrainedWeightsWalkWhereTheUntrainedFall) {
  WorkDirectory work;
  const std::string weights = trained_weights(work);
  ASSERT_FALSE(weights.empty());
  const std::vector<std::string> world{"--set", "world_frame=1", "--set", "ramp=5"};
  if (test_support::kSanitizerBuild) {
    std::vector<std::string> trained = world;
    trained.insert(trained.end(), {"--load", weights});
    EXPECT_NEAR(first_iteration(work, trained, "10"), 10.0, 1e-9);
    return;
  }
  const double untrained = first_iteration(work, world, "120");
  EXPECT_LT(untrained, 120.0);
  EXPECT_GT(untrained, 15.0);
  std::vector<std::string> trained = world;
  trained.insert(trained.end(), {"--load", weights});
  EXPECT_NEAR(first_iteration(work, trained, "120"), 120.0, 1e-9);
}

// The training of ShortTrainingLengthensTheIterationsUntilOneWalks, with `extra` options.
std::vector<std::string> biped_training(const WorkDirectory& work, std::vector<std::string> extra) {
  std::vector<std::string> args{"--dt",           "0.0005",    "--fail-when",
                                "fell",           "--set",     "world_frame=1",
                                "--set",          "ramp=5",    "--set",
                                "rate_G1=0",      "--set",     "rate_G2=0",
                                "--set",          "rate_f7=0", "--set",
                                "rate_f5=0.0005", "--summary", work.file("train.csv").string(),
                                "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// The sanitizers' short form of the training below (whose 354 simulated seconds take minutes
// there): the units learn on line from the first step, so 5 s of the first iteration with
// learning leave the walk different from the same 5 s without, and neither falls. That it learns
// to walk is the Release build's test.
TEST(Biped, LearningOnLineChangesTheFirstSecondsOfTheWalk) {
  WorkDirectory work;
  const auto first_seconds = [&](bool learning, const std::string& trace) {
    std::vector<std::string> extra{
        "--iterations", "1", "--iteration-time", "5", "--trace", work.file(trace).string()};
    if (!learning) extra.push_back("--no-learning");
    const auto run = work.run(kBiped, biped_training(work, extra));
    EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_NE(read_text(work.file("train.csv")).find("time_limit"), std::string::npos)
        << "it fell within 5 s, learning " << (learning ? "on" : "off");
    return read_trace(work.file(trace));
  };
  const auto learned = first_seconds(true, "learning.csv");
  const auto fixed = first_seconds(false, "fixed.csv");
  ASSERT_EQ(learned.columns, fixed.columns);
  ASSERT_EQ(learned.rows.size(), fixed.rows.size());
  ASSERT_FALSE(learned.rows.empty());
  // The first row is before any learning step; the last has moved away.
  EXPECT_EQ(learned.rows.front(), fixed.rows.front());
  EXPECT_NE(learned.rows.back(), fixed.rows.back());
}

// Figure 7.12's first iterations: train.sh's training (seed 1, from zero weights) for up to 10
// iterations of at most 100 s. Measured: 43.4, 38.6, 36.3, 35.9, 30.7 and 70.4 s (falls; learning
// shortens them at first, as f5 and f2 move away from zero), then 100 s without a fall. Release
// only (LearningOnLineChangesTheFirstSecondsOfTheWalk is the sanitizers' short form).
TEST(Biped, ShortTrainingLengthensTheIterationsUntilOneWalks) {
  if (test_support::kSanitizerBuild) GTEST_SKIP() << "the sanitizers run the short form";
  WorkDirectory work;
  const auto run = work.run(kBiped, {"--dt",
                                     "0.0005",
                                     "--iterations",
                                     "10",
                                     "--iteration-time",
                                     "100",
                                     "--stop-after-successes",
                                     "1",
                                     "--fail-when",
                                     "fell",
                                     "--set",
                                     "world_frame=1",
                                     "--set",
                                     "ramp=5",
                                     "--set",
                                     "rate_G1=0",
                                     "--set",
                                     "rate_G2=0",
                                     "--set",
                                     "rate_f7=0",
                                     "--set",
                                     "rate_f5=0.0005",
                                     "--summary",
                                     work.file("train.csv").string(),
                                     "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  // iteration,duration,end
  std::vector<double> durations;
  std::vector<std::string> ends;
  std::istringstream rows(read_text(work.file("train.csv")));
  std::string row;
  std::getline(rows, row);
  while (std::getline(rows, row)) {
    const auto first = row.find(','), second = row.find(',', first + 1);
    durations.push_back(std::stod(row.substr(first + 1, second - first - 1)));
    ends.push_back(row.substr(second + 1));
  }
  ASSERT_GE(durations.size(), 3u);
  EXPECT_EQ(ends.back(), "time_limit") << "no iteration walked 100 s in 10";
  for (std::size_t i = 0; i + 1 < ends.size(); ++i) EXPECT_EQ(ends[i], "failed") << i + 1;
  // The mean iteration of the training's second half against its first half's.
  const std::size_t half = durations.size() / 2;
  double early = 0, late = 0;
  for (std::size_t i = 0; i < durations.size(); ++i) (i < half ? early : late) += durations[i];
  early /= static_cast<double>(half);
  late /= static_cast<double>(durations.size() - half);
  EXPECT_GT(late, 1.5 * early) << early << " s, then " << late << " s";
}

// The mean, over the stepping cycles (0.75 Hz) that start in [from, to), of a signal's
// peak-to-peak within each cycle: how far it swings side to side at each step.
double swing_per_cycle(const test_support::Trace& trace, const std::string& name, double from,
                       double to) {
  const auto time = trace.column("time"), value = trace.column(name);
  const double period = 1 / 0.75;
  double total = 0;
  int cycles = 0;
  for (double start = from; start + period <= to + 1e-9; start += period, ++cycles) {
    double low = 1e9, high = -1e9;
    for (std::size_t i = 0; i < time.size(); ++i) {
      if (time[i] < start || time[i] >= start + period) continue;
      low = std::min(low, value[i]);
      high = std::max(high, value[i]);
    }
    total += high - low;
  }
  return total / cycles;
}

// Figure 7.14: without the stance leg's hip side compensation (`hip_side = 0`: no roll hold, no
// f2; the stance hip side holds the angle it landed at) the body rocks from side to side as it
// steps, the head swinging with it. Learning off; measured 0.08 rad against 0.13 rad per cycle
// over 10-20 s (docs/biped.md, "Ablations").
TEST(Biped, WithoutHipSideCompensationTheBodyRocksSideToSide) {
  WorkDirectory work;
  std::vector<double> lean;
  for (const std::string hip_side : {"1", "0"}) {
    const auto run = work.run(
        kBiped, {"--until", "20", "--dt", "0.0005", "--no-learning", "--fail-when", "fell", "--set",
                 "world_frame=1", "--set", "ramp=5", "--set", "hip_side=" + hip_side, "--trace",
                 work.file("sway.csv").string(), "--signals", "theta", "--trace-every", "20"});
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    const auto trace = read_trace(work.file("sway.csv"));
    ASSERT_NEAR(trace.column("time").back(), 20.0, 1e-9) << "hip_side=" << hip_side << " fell";
    lean.push_back(swing_per_cycle(trace, "theta", 10, 20));
  }
  EXPECT_GT(lean[1], 1.4 * lean[0]) << lean[0] << " " << lean[1];
}

// Figure 7.19: the circle task changes only the direction reference and the path deviation
// (`circle_radius`). The straight walker's trained weights, frozen, then turn clockwise round a
// marker 3 m to the right, and anticlockwise round one to the left, while on the straight path
// the heading stays near 0 (docs/biped.md, "The circle task"). Measured after 30 s: psi 0.07
// straight, -1.64 and +1.51 rad round the markers.
// Not under the sanitizers: its three 30 s walks take minutes there, and what it runs (a
// checkpoint loaded, frozen weights walking) is TrainedWeightsWalkWhereTheUntrainedFall's short
// form there; the circle only changes the references.
TEST(Biped, TheCircleTaskTurnsTheTrainedWalkerRoundTheMarker) {
  if (test_support::kSanitizerBuild) GTEST_SKIP() << "Release only: minutes under the sanitizers";
  WorkDirectory work;
  const std::string weights = trained_weights(work);
  ASSERT_FALSE(weights.empty());
  std::vector<double> heading;
  for (const std::string radius : {"0", "3", "-3"}) {
    const auto run = work.run(kBiped, {"--until",
                                       "30",
                                       "--dt",
                                       "0.0005",
                                       "--no-learning",
                                       "--fail-when",
                                       "fell",
                                       "--set",
                                       "world_frame=1",
                                       "--set",
                                       "ramp=5",
                                       "--load",
                                       weights,
                                       "--set",
                                       "circle_radius=" + radius,
                                       "--trace",
                                       work.file("circle.csv").string(),
                                       "--signals",
                                       "psi,offset",
                                       "--trace-every",
                                       "200"});
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    const auto trace = read_trace(work.file("circle.csv"));
    ASSERT_NEAR(trace.column("time").back(), 30.0, 1e-9) << "circle_radius=" << radius << " fell";
    heading.push_back(trace.column("psi").back());
  }
  EXPECT_LT(std::abs(heading[0]), 0.5) << heading[0];
  EXPECT_LT(heading[1], -0.7) << heading[1];  // clockwise (psi grows anticlockwise)
  EXPECT_GT(heading[2], 0.7) << heading[2];
}

}  // namespace
}  // namespace dyson::examples
