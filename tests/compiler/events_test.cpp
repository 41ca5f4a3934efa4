// Exact events: threshold crossings located by CVODE's root finding (passes/events, the
// generated zero_crossings(), simulation/simulator), against analytic instants; and integrators
// reset at an event, by a bouncing ball against its closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tests/support/dyson_run.hpp"

namespace {

using dyson::test_support::read_trace;
using dyson::test_support::Trace;
using dyson::test_support::WorkDirectory;

const std::vector<std::string> kSolvers{"cvode-bdf", "cvode-adams"};

// `dyson run tests/compiler/trace/FILE --solver SOLVER ARGS... --trace`, its trace read back.
Trace run_traced(WorkDirectory& work, const std::string& file, const std::string& solver,
                 std::vector<std::string> args) {
  const auto trace_file = work.file(solver + ".csv");
  args.insert(args.end(), {"--solver", solver, "--trace", trace_file.string()});
  const auto run = work.run("tests/compiler/trace/" + file, args);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  return read_trace(trace_file);
}

// The same on a grid of 0.01 s up to `until`.
Trace run_on_grid(WorkDirectory& work, const std::string& file, const std::string& solver,
                  const std::string& until) {
  return run_traced(work, file, solver, {"--until", until, "--dt", "0.01"});
}

// Where the ramp x = 0.37 t crosses 0.5.
constexpr double kRampCrossing = 0.5 / 0.37;

// The times of the rows where a bool column is true.
std::vector<double> times_when(const Trace& trace, const std::string& column) {
  const auto time = trace.column("time"), values = trace.column(column);
  std::vector<double> times;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (values[i] != 0) times.push_back(time[i]);
  }
  return times;
}

// The ramp x = 0.37 t crosses 0.5 at 0.5 / 0.37 = 1.35135... s, between the grid's 1.35 and
// 1.36: the edge fires there, the hold samples that instant, and the trace has a row there.
TEST(Events, RampCrossingLocatedBetweenGridTimes) {
  for (const auto& solver : kSolvers) {
    WorkDirectory work;
    const auto trace = run_on_grid(work, "events_ramp.dnd", solver, "2");
    EXPECT_NEAR(trace.column("crossed_at").back(), kRampCrossing, 1e-9) << solver;
    const auto ups = times_when(trace, "up");
    ASSERT_EQ(ups.size(), 1u) << solver;
    EXPECT_NEAR(ups[0], kRampCrossing, 1e-9) << solver;
    // 201 grid rows and the event's.
    EXPECT_EQ(trace.rows.size(), 202u) << solver;
  }
}

// --no-event-rows keeps the trace on the grid; the event is located all the same.
TEST(Events, NoEventRowsLeavesTheGridRowsOnly) {
  WorkDirectory work;
  const auto trace = run_traced(work, "events_ramp.dnd", "cvode-bdf",
                                {"--until", "2", "--dt", "0.01", "--no-event-rows"});
  EXPECT_EQ(trace.rows.size(), 201u);
  EXPECT_NEAR(trace.column("crossed_at").back(), kRampCrossing, 1e-9);
}

// Under RK4 the documented fixed-step semantics stay: the edge fires at the first grid time
// past the crossing, and the trace has only the grid's rows.
TEST(Events, FixedStepSolversKeepTheGrid) {
  for (const std::string solver : {"rk4", "euler"}) {
    WorkDirectory work;
    const auto trace = run_on_grid(work, "events_ramp.dnd", solver, "2");
    EXPECT_EQ(trace.rows.size(), 201u) << solver;
    EXPECT_NEAR(trace.column("crossed_at").back(), 1.36, 1e-12) << solver;
  }
}

// A timer that runs out on the grid stays there under RK4 and Euler: the `after 0.25 s` from
// the grid's 1.36 fires at 1.61, and the trace keeps only the grid's rows.
TEST(Events, GridTimersStayOnTheGrid) {
  for (const std::string solver : {"rk4", "euler"}) {
    WorkDirectory work;
    const auto trace = run_on_grid(work, "events_machine.dnd", solver, "2");
    EXPECT_EQ(trace.rows.size(), 201u) << solver;
    EXPECT_NEAR(trace.column("m.entered_high").back(), 1.36, 1e-12) << solver;
    EXPECT_NEAR(trace.column("m.entered_done").back(), 1.61, 1e-12) << solver;
  }
}

// Timers are time events under every solver: `after`, pulse() and since() that start on the
// grid run out between grid times, where each fires (a row there), not at the next grid time;
// and a pulse whose end on the grid rounds a hair short (0.15 - 0.1 < 0.05) ends there.
TEST(Events, TimersAreExactUnderEverySolver) {
  // The machine: 0.137 s in a, 0.2 s in b, each `after` half a nanosecond early (its slack).
  const double slack = 5e-10;
  const double last_b = 3 * 0.137 + 2 * 0.2 - 5 * slack, last_a = 2 * 0.137 + 2 * 0.2 - 4 * slack;
  // rising(m.b) is an edge of a discrete signal: it fires at the grid time after the entry.
  const double last_edge = 0.82;
  for (const std::string solver : {"rk4", "euler", "cvode-bdf", "cvode-adams"}) {
    WorkDirectory work;
    const auto trace = run_on_grid(work, "events_timers.dnd", solver, "0.9");
    EXPECT_NEAR(trace.column("m.entered_b").back(), last_b, 1e-9) << solver;
    EXPECT_NEAR(trace.column("m.entered_a").back(), last_a, 1e-9) << solver;
    EXPECT_NEAR(trace.column("kick_ended").back(), last_edge + 0.0333, 1e-9) << solver;
    EXPECT_NEAR(trace.column("late_from").back(), last_edge + 0.0777, 1e-9) << solver;
    EXPECT_NEAR(trace.column("on_grid_ended").back(), 0.15, 1e-9) << solver;
    // 91 grid rows and one per timer between them: 5 machine transitions, 3 pulse ends and
    // 4 since() thresholds (the first from the start). None where a timer of a state the
    // machine is not in would run out (0.274 s: `a`'s 0.137 s counted in b). CVODE may add a
    // row where a comparison crosses on the grid (time >= 0.1).
    if (solver == "rk4" || solver == "euler") {
      EXPECT_EQ(trace.rows.size(), 91u + 12u) << solver;
    } else {
      EXPECT_GE(trace.rows.size(), 91u + 12u) << solver;
      EXPECT_LE(trace.rows.size(), 91u + 13u) << solver;
    }
  }
}

// sin(2 pi t) crossing 0.5 (up at k + 1/12, down at k + 5/12), 0.9 (up at k + asin(0.9) / 2pi)
// and -0.5 (down at k + 7/12): every edge once, at its instant.
TEST(Events, SineCrossingSeveralLevels) {
  const double two_pi = 2 * std::numbers::pi;
  for (const auto& solver : kSolvers) {
    WorkDirectory work;
    const auto trace = run_on_grid(work, "events_levels.dnd", solver, "2.95");
    const auto expect_at = [&](const std::string& column, double first) {
      const auto times = times_when(trace, column);
      ASSERT_EQ(times.size(), 3u) << solver << " " << column;
      for (std::size_t k = 0; k < times.size(); ++k) {
        EXPECT_NEAR(times[k], static_cast<double>(k) + first, 1e-9) << solver << " " << column;
      }
    };
    expect_at("up_half", 1.0 / 12.0);
    expect_at("down_half", 5.0 / 12.0);
    expect_at("up_high", std::asin(0.9) / two_pi);
    expect_at("down_low", 7.0 / 12.0);
    EXPECT_EQ(trace.column("count").back(), 12.0) << solver;
  }
}

// A machine guard on a continuous state fires at the crossing, and the `after` that follows is
// a time event 0.25 s later (to the guard's half nanosecond of slack).
TEST(Events, MachineGuardAndAfterTimer) {
  for (const auto& solver : kSolvers) {
    WorkDirectory work;
    const auto trace = run_on_grid(work, "events_machine.dnd", solver, "2");
    EXPECT_NEAR(trace.column("m.entered_high").back(), kRampCrossing, 1e-9) << solver;
    EXPECT_NEAR(trace.column("m.entered_done").back(), kRampCrossing + 0.25, 1e-9) << solver;
  }
}

// A pulse's end and a since() threshold are time events, located exactly (no slack).
TEST(Events, PulseAndSinceAreTimeEvents) {
  for (const auto& solver : kSolvers) {
    WorkDirectory work;
    const auto trace = run_on_grid(work, "events_pulse.dnd", solver, "2");
    EXPECT_NEAR(trace.column("kick_ended").back(), kRampCrossing + 0.1, 1e-9) << solver;
    EXPECT_NEAR(trace.column("late_from").back(), kRampCrossing + 0.25, 1e-9) << solver;
  }
}

// --fail-when ends the run at the instant its comparison crosses, not at the next grid time.
TEST(Events, FailWhenEndsTheRunAtTheCrossing) {
  for (const auto& solver : kSolvers) {
    WorkDirectory work;
    const auto trace = run_traced(work, "events_fall.dnd", solver,
                                  {"--until", "10", "--dt", "0.01", "--fail-when", "fallen"});
    const auto time = trace.column("time");
    EXPECT_NEAR(time.back(), 1.7 / 0.37, 1e-9) << solver;
    EXPECT_EQ(trace.column("fallen").back(), 1.0) << solver;
    EXPECT_NEAR(trace.column("h").back(), 0.3, 1e-9) << solver;
    // Only the grid rows before it, then the row at the crossing.
    EXPECT_LT(time[time.size() - 2], time.back()) << solver;
    EXPECT_EQ(time.size(), 461u) << solver;
  }
}

// `x > 0.5 and y > 1` begins at x's crossing and ends at y's: each comparison is located.
TEST(Events, CompoundConditionLocatesEachComparison) {
  for (const auto& solver : kSolvers) {
    WorkDirectory work;
    const auto trace = run_on_grid(work, "events_compound.dnd", solver, "3");
    EXPECT_NEAR(trace.column("began").back(), kRampCrossing, 1e-9) << solver;
    EXPECT_NEAR(trace.column("ended").back(), 1.0 / 0.45, 1e-9) << solver;
  }
}

// A crossing exactly at a grid time (t = 1 on a 1/64 s grid) fires once, at that time: neither
// twice (the event and the grid's update) nor never.
TEST(Events, CrossingAtAStepBoundaryFiresOnce) {
  for (const auto& solver : kSolvers) {
    WorkDirectory work;
    const auto trace =
        run_traced(work, "events_on_grid.dnd", solver, {"--until", "2", "--dt", "0.015625"});
    EXPECT_NEAR(trace.column("crossed_at").back(), 1.0, 1e-9) << solver;
    EXPECT_EQ(times_when(trace, "up").size(), 1u) << solver;
    EXPECT_EQ(trace.column("ups").back(), 1.0) << solver;
  }
}

// A ball dropped from 1 m bouncing with restitution 0.8: impact n at
// t_n = t_1 + sum_{k<n} 2 e^k v_1 / g, with t_1 = sqrt(2 h0 / g) and v_1 = g t_1; the apex after
// impact n at t_n + e^n v_1 / g, e^(2n) h0 high. The first ten of each, to 1e-7.
TEST(Events, BouncingBallMatchesTheClosedForm) {
  const double g = 9.81, e = 0.8, h0 = 1.0;
  const double t1 = std::sqrt(2 * h0 / g), v1 = g * t1;
  for (const auto& solver : kSolvers) {
    WorkDirectory work;
    const auto trace =
        run_traced(work, "bouncing_ball.dnd", solver,
                   {"--until", "4", "--dt", "0.01", "--rtol", "1e-10", "--atol", "1e-12"});
    const auto time = trace.column("time"), h = trace.column("h");
    const auto impacts = times_when(trace, "impact");
    std::vector<double> apex_times, apex_heights;
    const auto top = trace.column("top");
    for (std::size_t i = 0; i < time.size(); ++i) {
      if (top[i] != 0) {
        apex_times.push_back(time[i]);
        apex_heights.push_back(h[i]);
      }
    }
    ASSERT_GE(impacts.size(), 10u) << solver;
    ASSERT_GE(apex_times.size(), 10u) << solver;
    double impact = t1, speed = v1;
    for (std::size_t n = 0; n < 10; ++n) {
      EXPECT_NEAR(impacts[n], impact, 1e-7) << solver << ", impact " << n + 1;
      speed *= e;  // after impact n + 1
      EXPECT_NEAR(apex_times[n], impact + speed / g, 1e-7) << solver << ", apex " << n + 1;
      EXPECT_NEAR(apex_heights[n], speed * speed / (2 * g), 1e-7) << solver << ", apex " << n + 1;
      impact += 2 * speed / g;
    }
  }
}

}  // namespace
