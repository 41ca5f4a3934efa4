#include "runtime/simulation/run_options.hpp"

#include <gtest/gtest.h>
#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "runtime/run_error.hpp"

namespace dyson::runtime::simulation {
namespace {

RunOptions parse(std::vector<std::string> words) {
  CLI::App app("test", "simulator");
  RunOptions options;
  add_run_options(app, options);
  // CLI11 takes the arguments in reverse order from a vector.
  std::reverse(words.begin(), words.end());
  app.parse(words);
  return options;
}

// With no arguments the options are the struct's defaults.
TEST(RunOptions, DefaultsWithoutArguments) {
  EXPECT_EQ(parse({}), RunOptions{});
}

// Every option is parsed; --set repeats; --signals splits at commas and repeats.
TEST(RunOptions, ParsesEveryOption) {
  const RunOptions options =
      parse({"--until", "2.5", "--dt", "1e-4", "--set", "gain=2", "--set", "pid.kp=-1", "--trace",
             "out.csv", "--signals", "a,b", "--signals", "c", "--list-signals", "--list-parameters",
             "--quiet"});
  EXPECT_EQ(options.until, 2.5);
  EXPECT_EQ(options.dt, 1e-4);
  EXPECT_EQ(options.set, (std::vector<std::string>{"gain=2", "pid.kp=-1"}));
  EXPECT_EQ(options.trace, "out.csv");
  EXPECT_EQ(options.signals, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(options.list_signals && options.list_parameters && options.quiet);
}

// to_arguments gives words that parse back to equal options, doubles bit-exactly.
TEST(RunOptions, ToArgumentsRoundTrips) {
  RunOptions options;
  options.until = 1.0 / 3.0;
  options.dt = 0.1 + 0.2;
  options.set = {"gain=-1", "pid.kp=1e-300"};
  options.trace = "-odd name.csv";
  options.signals = {"a", "hold.force"};
  options.quiet = true;
  options.terrain = "-worlds/ramp up.json";
  EXPECT_EQ(parse(to_arguments(options)), options);
  EXPECT_EQ(parse(to_arguments(RunOptions{})), RunOptions{});
  RunOptions lists;
  lists.list_signals = lists.list_parameters = true;
  EXPECT_EQ(parse(to_arguments(lists)), lists);
}

// The solver, training and checkpoint options parse and round-trip through to_arguments.
TEST(RunOptions, SolverTrainingAndCheckpointOptionsRoundTrip) {
  const RunOptions parsed = parse({"--solver",
                                   "cvode-bdf",
                                   "--rtol",
                                   "1e-8",
                                   "--atol",
                                   "1e-10",
                                   "--control-dt",
                                   "0.02",
                                   "--iterations",
                                   "100",
                                   "--iteration-time",
                                   "300",
                                   "--stop-after-successes",
                                   "3",
                                   "--fail-when",
                                   "fell",
                                   "--summary",
                                   "s.csv",
                                   "--summary-signals",
                                   "x,y",
                                   "--no-learning",
                                   "--save",
                                   "w.ckpt",
                                   "--resume",
                                   "w.ckpt"});
  EXPECT_EQ(parsed.solver, "cvode-bdf");
  EXPECT_EQ(parsed.rtol, 1e-8);
  EXPECT_EQ(parsed.atol, 1e-10);
  EXPECT_EQ(parsed.control_dt, 0.02);
  EXPECT_EQ(parsed.iterations, 100);
  EXPECT_EQ(parsed.iteration_time, 300.0);
  EXPECT_EQ(parsed.stop_after_successes, 3);
  EXPECT_EQ(parsed.fail_when, "fell");
  EXPECT_EQ(parsed.summary, "s.csv");
  EXPECT_EQ(parsed.summary_signals, (std::vector<std::string>{"x", "y"}));
  EXPECT_TRUE(parsed.no_learning);
  EXPECT_EQ(parsed.save, "w.ckpt");
  EXPECT_EQ(parsed.resume, "w.ckpt");
  EXPECT_EQ(parse(to_arguments(parsed)), parsed);
  RunOptions load;
  load.load = "-w.ckpt";
  EXPECT_EQ(parse(to_arguments(load)), load);
}

// The recording options parse, round-trip, and are refused without --record or at a bad rate.
TEST(RunOptions, RecordingOptionsRoundTripAndNeedRecord) {
  const RunOptions parsed = parse({"--record", "-run.dysonrec", "--record-rate", "29.97",
                                   "--record-signals", "x,y", "--record-model", "view.urdf",
                                   "--record-joint", "cart=x", "--record-joint", "pole=theta"});
  EXPECT_EQ(parsed.record, "-run.dysonrec");
  EXPECT_EQ(parsed.record_rate, 29.97);
  EXPECT_EQ(parsed.record_signals, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(parsed.record_model, "view.urdf");
  EXPECT_EQ(parsed.record_joints, (std::vector<std::string>{"cart=x", "pole=theta"}));
  EXPECT_EQ(parse(to_arguments(parsed)), parsed);
  EXPECT_NO_THROW(validate(parsed));
  const auto refused = [](auto change) {
    RunOptions options;
    change(options);
    EXPECT_THROW(validate(options), RunError);
  };
  refused([](RunOptions& o) { o.record_signals = {"x"}; });
  refused([](RunOptions& o) { o.record_model = "view.urdf"; });
  refused([](RunOptions& o) { o.record_joints = {"cart=x"}; });
  refused([](RunOptions& o) {
    o.record = "r.dysonrec";
    o.record_rate = 0.0;
  });
}

// An empty value in a list option is refused: to_arguments() would write it as "--record-joint="
// and CLI11 would take the next word for it, so the simulator would see other options (found by
// tests/fuzz/run_options_fuzz.cpp).
TEST(RunOptions, EmptyListValuesAreRefused) {
  RunOptions options;
  options.record = "r.dysonrec";
  options.record_joints = {"cart=x", ""};
  options.quiet = true;
  EXPECT_NE(parse(to_arguments(options)), options);  // why: the round trip loses it
  try {
    validate(options);
    ADD_FAILURE() << "no error";
  } catch (const RunError& e) {
    EXPECT_EQ(std::string(e.what()), "--record-joint: an empty value (each names something)");
  }
  RunOptions set;
  set.set = {""};
  EXPECT_THROW(validate(set), RunError);
}

// Bad solver names, tolerances, counts and combinations are refused.
TEST(RunOptions, ValidateRejectsBadTrainingOptions) {
  const auto refused = [](auto change) {
    RunOptions options;
    change(options);
    EXPECT_THROW(validate(options), RunError);
  };
  refused([](RunOptions& o) { o.solver = "cvode"; });
  refused([](RunOptions& o) { o.rtol = 0.0; });
  refused([](RunOptions& o) { o.atol = -1.0; });
  refused([](RunOptions& o) { o.control_dt = -1.0; });
  refused([](RunOptions& o) { o.iterations = 0; });
  refused([](RunOptions& o) { o.iteration_time = -1.0; });
  refused([](RunOptions& o) { o.summary_signals = {"x"}; });
  refused([](RunOptions& o) { o.trace_every = 0; });
  refused([](RunOptions& o) { o.load = o.resume = "w.ckpt"; });
}

// dt must be positive, until non-negative, both finite.
TEST(RunOptions, ValidateRejectsBadTimes) {
  EXPECT_NO_THROW(validate(RunOptions{}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double dt : {0.0, -1e-3, nan, inf}) {
    RunOptions options;
    options.dt = dt;
    EXPECT_THROW(validate(options), RunError) << dt;
  }
  for (double until : {-1.0, nan, inf}) {
    RunOptions options;
    options.until = until;
    EXPECT_THROW(validate(options), RunError) << until;
  }
  RunOptions zero;
  zero.until = 0.0;
  EXPECT_NO_THROW(validate(zero));
}

// A value that is not a number is CLI11's parse error, not a silent default.
TEST(RunOptions, NonNumericTimeIsParseError) {
  EXPECT_THROW(parse({"--dt", "fast"}), CLI::ParseError);
  EXPECT_THROW(parse({"--until"}), CLI::ParseError);
}

}  // namespace
}  // namespace dyson::runtime::simulation
