// The compiler against simulated traces: DND programs run through `dyson run`, and their traces
// are checked against analytic answers, not against the implementation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include "tests/support/dyson_run.hpp"

namespace {

using dyson::test_support::read_trace;
using dyson::test_support::WorkDirectory;

// Two integrators in a loop give x0 cos(omega t) to RK4 accuracy, and the energy is conserved.
TEST(Trace, HarmonicOscillatorFollowsCosine) {
  WorkDirectory work;
  const auto trace_file = work.file("oscillator.csv");
  const auto run = work.run("tests/compiler/trace/harmonic_oscillator.dnd",
                            {"--until", "10", "--dt", "0.001", "--set", "omega=3", "--set",
                             "x0=0.5", "--trace", trace_file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = read_trace(trace_file);
  const auto time = trace.column("time"), x = trace.column("x"), v = trace.column("v");
  const auto energy = trace.column("energy");
  ASSERT_EQ(time.size(), 10001u);
  const double e0 = 0.5 * 9.0 * 0.25;
  for (std::size_t i = 0; i < time.size(); ++i) {
    ASSERT_NEAR(x[i], 0.5 * std::cos(3.0 * time[i]), 1e-9) << "t = " << time[i];
    ASSERT_NEAR(v[i], -1.5 * std::sin(3.0 * time[i]), 3e-9) << "t = " << time[i];
    ASSERT_NEAR(energy[i] / e0, 1.0, 1e-9) << "t = " << time[i];
  }
}

}  // namespace

namespace {

using dyson::test_support::read_trace;
using dyson::test_support::WorkDirectory;

// A first-order lag's step response is 1 - exp(-t / tau) to RK4 accuracy.
TEST(Trace, FirstOrderLagStepResponse) {
  WorkDirectory work;
  const auto file = work.file("lag.csv");
  const auto run = work.run("tests/compiler/trace/first_order_lag.dnd",
                            {"--until", "2", "--dt", "0.001", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = read_trace(file);
  const auto time = trace.column("time"), y = trace.column("y");
  for (std::size_t i = 0; i < time.size(); ++i) {
    ASSERT_NEAR(y[i], 1.0 - std::exp(-time[i] / 0.25), 1e-12) << "t = " << time[i];
  }
}

// Edges fire exactly once per crossing, at the first sample past it; hold keeps the time of the
// last rising edge; since() counts from it; pre() is the previous sample.
TEST(Trace, EdgesHoldAndTimersAtCrossings) {
  WorkDirectory work;
  const auto file = work.file("events.csv");
  const double dt = 0.001;
  const auto run = work.run("tests/compiler/trace/discrete_events.dnd",
                            {"--until", "3.2", "--dt", "0.001", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = read_trace(file);
  const auto time = trace.column("time"), wave = trace.column("wave");
  const auto up = trace.column("up"), down = trace.column("down");
  const auto sampled = trace.column("sampled"), elapsed = trace.column("elapsed");
  const auto previous = trace.column("previous");
  // sin(2 pi t) > 0.5 for t in (1/12, 5/12) + k: rising at k + 1/12, falling at k + 5/12.
  std::vector<double> rises, falls;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (up[i] != 0) rises.push_back(time[i]);
    if (down[i] != 0) falls.push_back(time[i]);
  }
  ASSERT_EQ(rises.size(), 4u);
  ASSERT_EQ(falls.size(), 3u);
  for (std::size_t k = 0; k < rises.size(); ++k) {
    const double crossing = static_cast<double>(k) + 1.0 / 12.0;
    EXPECT_GE(rises[k], crossing);
    EXPECT_LT(rises[k], crossing + dt + 1e-12);
  }
  for (std::size_t k = 0; k < falls.size(); ++k) {
    const double crossing = static_cast<double>(k) + 5.0 / 12.0;
    EXPECT_GE(falls[k], crossing);
    EXPECT_LT(falls[k], crossing + dt + 1e-12);
  }
  for (std::size_t i = 1; i < time.size(); ++i) {
    // The held value and the timer change only after an edge (their outputs hold still for the
    // step after the boundary that sampled them).
    double last_rise = -1;
    for (double r : rises) {
      if (r < time[i] - 1e-12) last_rise = r;
    }
    ASSERT_DOUBLE_EQ(sampled[i], last_rise) << "t = " << time[i];
    ASSERT_NEAR(elapsed[i], time[i] - (last_rise < 0 ? 0.0 : last_rise), 1e-12);
    ASSERT_DOUBLE_EQ(previous[i], wave[i - 1]) << "t = " << time[i];
  }
}

}  // namespace

namespace {

// A state machine's transitions happen at the first step boundary where their guard holds, and
// each state's outputs apply from that boundary on: transition times checked to one step.
TEST(Trace, StateMachineTransitionTimes) {
  dyson::test_support::WorkDirectory work;
  const auto file = work.file("machine.csv");
  const auto run = work.run("tests/compiler/trace/state_machine.dnd",
                            {"--until", "1.5", "--dt", "0.001", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = dyson::test_support::read_trace(file);
  const auto time = trace.column("time"), state = trace.column("state");
  const auto level = trace.column("level");
  // Each logged row shows the state before that boundary's update: entries appear one row later.
  std::vector<std::pair<double, double>> changes;  // (time first seen, new state)
  for (std::size_t i = 1; i < time.size(); ++i) {
    if (state[i] != state[i - 1]) changes.emplace_back(time[i], state[i]);
    ASSERT_EQ(level[i], state[i] == 0 ? 0.0 : state[i]) << "t = " << time[i];
  }
  // idle(0) -> run(1) at 0.3; run -> rest(2) after 0.25 s; rest -> idle after 0.1 s; idle -> run.
  const std::vector<double> expected_states{1, 2, 0, 1, 2, 0, 1, 2};
  ASSERT_GE(changes.size(), 6u);
  double entry = 0.3;
  const double dt = 0.001;
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(changes[k].second, expected_states[k]) << "change " << k;
    // The transition is taken at the boundary `entry` (to a step), and shows one row later.
    EXPECT_NEAR(changes[k].first, entry + dt, 0.5 * dt + 1e-9) << "change " << k;
    // One transition per boundary: leaving idle at once still takes one step.
    const double dwell = expected_states[k] == 1 ? 0.25 : expected_states[k] == 2 ? 0.1 : dt;
    entry = changes[k].first - dt + dwell;
  }
}

// A machine nested in a state (tests/compiler/trace/nested_machine.dnd): it alternates every
// 0.1 s while its parent is in that state, holds its state while the parent is elsewhere, and
// restarts at its initial state, entry action included, whenever the parent enters the state:
// also when it is already in its initial state then (on_for = 0.25).
TEST(Trace, NestedMachineRunsOnlyInItsParentsState) {
  struct Expected {
    double time, mode, blink, entries;
  };
  const auto check = [](const std::string& on_for, const std::vector<Expected>& expected,
                        double restart_time) {
    dyson::test_support::WorkDirectory work;
    const auto file = work.file("nested.csv");
    const auto run = work.run(
        "tests/compiler/trace/nested_machine.dnd",
        {"--until", "1", "--dt", "0.001", "--set", "on_for=" + on_for, "--trace", file.string()});
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    const auto trace = dyson::test_support::read_trace(file);
    const auto time = trace.column("time"), mode = trace.column("mode_state");
    const auto blink = trace.column("blink_state"), entries = trace.column("entries");
    const auto since = trace.column("blink_since");
    for (const Expected& e : expected) {
      const auto row = static_cast<std::size_t>(std::lround(e.time / 0.001));
      ASSERT_LT(row, time.size());
      EXPECT_EQ(mode[row], e.mode) << "on_for " << on_for << ", t = " << time[row];
      EXPECT_EQ(blink[row], e.blink) << "on_for " << on_for << ", t = " << time[row];
      EXPECT_EQ(entries[row], e.entries) << "on_for " << on_for << ", t = " << time[row];
    }
    // Restarted: its time in state counts from the parent's entry (a row shows the value before
    // that boundary's update, hence one step).
    const auto row = static_cast<std::size_t>(std::lround((restart_time + 0.05) / 0.001));
    EXPECT_NEAR(since[row], 0.05, 1.5e-3) << "on_for " << on_for;
  };
  // mode: on 0-0.35, off 0.35-0.55, on 0.55-0.9. blink: lit, dark, lit, dark (held while off),
  // then lit again at 0.55.
  check("0.35",
        {{0.05, 0, 0, 1},
         {0.15, 0, 1, 1},
         {0.25, 0, 0, 2},
         {0.33, 0, 1, 2},
         {0.45, 1, 1, 2},
         {0.60, 0, 0, 3},
         {0.70, 0, 1, 3},
         {0.80, 0, 0, 4}},
        0.55);
  // mode leaves while blink is lit (0.2-0.25); on re-entry at 0.45 blink restarts at lit anyway.
  check("0.25", {{0.30, 1, 0, 2}, {0.40, 1, 0, 2}, {0.50, 0, 0, 3}, {0.58, 0, 1, 3}}, 0.45);
}

}  // namespace

namespace {

// The block library (lib/blocks.dnd) against its definitions: a lag's exact sine response, a
// limiter, a dead zone, a hysteresis comparator sampled at the steps, a rate limiter's bound,
// and a PID loop that removes the steady-state error.
TEST(Trace, LibraryBlocksBehaveAsDefined) {
  dyson::test_support::WorkDirectory work;
  const auto file = work.file("blocks.csv");
  const double dt = 0.001;
  const auto run = work.run("tests/compiler/trace/lib_blocks.dnd",
                            {"--until", "10", "--dt", "0.001", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = dyson::test_support::read_trace(file);
  const auto t = trace.column("time"), u = trace.column("source");
  const auto lagged = trace.column("lagged"), limited = trace.column("limited");
  const auto dead = trace.column("dead_zone"), rate = trace.column("rate_limited");
  const auto on = trace.column("switch"), tracked = trace.column("tracked");
  const double amplitude = 2, tau = 0.1, w = 2 * std::numbers::pi, wt = w * tau, g = 1 + wt * wt;
  bool expected_on = false;
  double steepest = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double lag = amplitude / g * (std::sin(w * t[i]) - wt * std::cos(w * t[i])) +
                       amplitude * wt / g * std::exp(-t[i] / tau);
    ASSERT_NEAR(lagged[i], lag, 1e-8) << "t = " << t[i];
    ASSERT_EQ(limited[i], std::clamp(u[i], -1.0, 1.5)) << "t = " << t[i];
    const double zone = std::abs(u[i]) < 0.5 ? 0.0 : u[i] - (u[i] < 0 ? -0.5 : 0.5);
    ASSERT_EQ(dead[i], zone) << "t = " << t[i];
    // The comparator sees its own previous value (pre), i.e. the state of the row before.
    expected_on = u[i] > 1 ? true : (u[i] < -1 ? false : expected_on);
    ASSERT_EQ(on[i] != 0, expected_on) << "t = " << t[i];
    if (i > 0) {
      const double step = std::abs(rate[i] - rate[i - 1]);
      ASSERT_LE(step, 3 * dt * (1 + 1e-9)) << "t = " << t[i];
      steepest = std::max(steepest, step);
    }
  }
  EXPECT_GT(steepest, 0.99 * 3 * dt);  // the limit is reached: the sine is faster than 3/s
  EXPECT_NEAR(tracked.back(), 1.0, 1e-6);
}

}  // namespace

namespace {

double rms_between(const std::vector<double>& t, const std::vector<double>& x, double from,
                   double to) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= from && t[i] < to) {
      sum += x[i] * x[i];
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

// A FOX unit written in DND learns on line: the disturbance it cancels leaves a tenth of the
// error after a minute; with its learning rate at zero (the ablation) the error stays.
TEST(Trace, FoxUnitLearnsToCancelADisturbance) {
  dyson::test_support::WorkDirectory work;
  const auto learned = work.file("learned.csv"), ablated = work.file("ablated.csv");
  auto run = work.run("tests/compiler/trace/fox_learns.dnd",
                      {"--until", "60", "--trace", learned.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  run = work.run("tests/compiler/trace/fox_learns.dnd",
                 {"--until", "60", "--set", "rate=0", "--trace", ablated.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto a = dyson::test_support::read_trace(learned);
  const auto b = dyson::test_support::read_trace(ablated);
  const double first = rms_between(a.column("time"), a.column("x"), 0, 4);
  const double last = rms_between(a.column("time"), a.column("x"), 56, 60);
  const double ablation = rms_between(b.column("time"), b.column("x"), 56, 60);
  EXPECT_LT(last, first / 10) << "first " << first << ", last " << last;
  EXPECT_GT(ablation, 0.5) << "without learning the disturbance is not cancelled";
}

}  // namespace

namespace {

using dyson::test_support::read_trace;
using dyson::test_support::WorkDirectory;

// Plant sensors through a whole simulator: the falling hopper's body position and velocity are
// ballistic, its foot is 0.015 m (the sole's half thickness) higher than the sole, and contact
// turns on at the first sample after t = sqrt(2 drop / g), with a ground force. (The light foot
// then bounces: table 7.1's contact damping pushes 0.3 kg off at a 1.4 m/s impact.)
TEST(Trace, PlantSensorsOfAFallingHopper) {
  WorkDirectory work;
  const auto file = work.file("fall.csv");
  const auto run = work.run("tests/compiler/trace/falling_hopper.dnd",
                            {"--until", "0.2", "--dt", "0.001", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = read_trace(file);
  const auto time = trace.column("time"), x = trace.column("x"), z = trace.column("z");
  const auto vx = trace.column("vx"), vz = trace.column("vz"), pitch = trace.column("pitch");
  const auto clearance = trace.column("clearance"), touching = trace.column("touching");
  const auto corner = trace.column("corner"), push = trace.column("push");
  const double g = 9.81, drop = 0.1, contact_time = std::sqrt(2.0 * drop / g);
  std::size_t checked = 0;
  bool landed = false;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double t = time[i];
    if (t < contact_time) {
      ASSERT_NEAR(x[i], 0.3 * t, 1e-9) << "t = " << t;
      ASSERT_NEAR(z[i], 0.865 - 0.5 * g * t * t, 1e-9) << "t = " << t;
      ASSERT_NEAR(vx[i], 0.3, 1e-9) << "t = " << t;
      ASSERT_NEAR(vz[i], -g * t, 1e-9) << "t = " << t;
      ASSERT_NEAR(pitch[i], 0.0, 1e-9) << "t = " << t;
      ASSERT_NEAR(clearance[i], drop - 0.5 * g * t * t + 0.015, 1e-9) << "t = " << t;
      ASSERT_EQ(touching[i], 0.0) << "t = " << t;
      ASSERT_EQ(push[i], 0.0) << "t = " << t;
      ++checked;
    } else if (!landed) {  // the first sample past the contact time
      landed = true;
      ASSERT_LT(t, contact_time + 1e-3);
      ASSERT_EQ(touching[i], 1.0) << "t = " << t;
      ASSERT_EQ(corner[i], 1.0) << "t = " << t;
      ASSERT_GT(push[i], 0.0) << "t = " << t;
    }
  }
  EXPECT_TRUE(landed);
  EXPECT_GT(checked, 100u);
}

// A terrain probe (<dyson:probe>, tests/compiler/trace/probe_sled.urdf) 0.5 m ahead of a body
// reads the ground in front of it, not under the body: facing +x at x = 1.8 it sees the ramp's
// up-slope (atan(0.2 / 2)) while the body stands on the flat; turned round (yaw pi) at x = 3.2 it
// is at x = 2.7, where the same slope descends along its heading.
TEST(Trace, TerrainProbeReadsTheGroundAhead) {
  const double slope = std::atan(0.1), g = 9.81;
  struct Case {
    std::vector<std::string> settings;
    double body_slope, x, height_at_0, forward;
  };
  const std::vector<Case> cases{
      {{}, 0.0, 2.3, 1.0 - 0.1 * 0.3, slope},
      {{"--set", "sled.body.x0=3.2", "--set", "sled.body.yaw0=3.141592653589793"},
       -slope,
       2.7,
       1.0 - 0.1 * 0.7,
       -slope}};
  for (const Case& c : cases) {
    WorkDirectory work;
    const auto file = work.file("probe.csv");
    std::vector<std::string> args{"--until", "0.05", "--dt", "0.001", "--trace", file.string()};
    args.insert(args.end(), c.settings.begin(), c.settings.end());
    const auto run = work.run("tests/compiler/trace/probe_sled.dnd", args);
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    const auto trace = read_trace(file);
    const auto time = trace.column("time"), x = trace.column("ahead_x");
    const auto z = trace.column("ahead_z"), height = trace.column("ahead_height");
    ASSERT_GT(time.size(), 40u);
    for (std::size_t i = 0; i < time.size(); ++i) {
      const double t = time[i];
      EXPECT_NEAR(trace.column("body_slope")[i], c.body_slope, 1e-12) << "t = " << t;
      EXPECT_NEAR(x[i], c.x, 1e-9) << "t = " << t;
      EXPECT_NEAR(z[i], 1.0 - 0.5 * g * t * t, 1e-9) << "t = " << t;  // it falls freely
      EXPECT_NEAR(height[i], c.height_at_0 - 0.5 * g * t * t, 1e-9) << "t = " << t;
      EXPECT_NEAR(trace.column("ahead_slope")[i], c.forward, 1e-12) << "t = " << t;
      EXPECT_NEAR(trace.column("ahead_slope_x")[i], slope, 1e-12) << "t = " << t;
      EXPECT_NEAR(trace.column("ahead_slope_y")[i], 0.0, 1e-12) << "t = " << t;
    }
  }
}

// --terrain puts the same network in another world: the sled's probe then reads that world's
// ground (a steeper ramp, or none), and a file that is not there is an error that names it.
TEST(Trace, TerrainOptionReplacesThePlantsWorld) {
  WorkDirectory work;
  const auto steeper = work.file("steeper.json"), flat = work.file("flat.json");
  std::ofstream(steeper) << R"({"ramps": [{"name": "r", "start": [2, 0], "width": 2, "rise": 0.4,
                                        "up_length": 2, "top_length": 1, "down_length": 2}]})";
  std::ofstream(flat) << "{}";
  for (const auto& [world, slope] : {std::pair{steeper, std::atan(0.2)}, std::pair{flat, 0.0}}) {
    const auto file = work.file("world.csv");
    const auto run = work.run("tests/compiler/trace/probe_sled.dnd",
                              {"--until", "0.01", "--dt", "0.001", "--terrain", world.string(),
                               "--trace", file.string()});
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    const auto trace = read_trace(file);
    EXPECT_NEAR(trace.column("ahead_slope_x").front(), slope, 1e-12) << world;
    EXPECT_NEAR(trace.column("ahead_height").front(), 1.0 - std::tan(slope) * 0.3, 1e-9) << world;
  }
  const auto missing = work.run("tests/compiler/trace/probe_sled.dnd",
                                {"--until", "0.01", "--terrain", "no_such_world.json"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.stderr_text.find("--terrain: no_such_world.json: error: cannot open"),
            std::string::npos)
      << missing.stderr_text;
}

}  // namespace

namespace {

// der() of an integrator's output is its input: cos(t) for x = integral of cos, and for a
// harmonic oscillator p' = q and q' = -omega^2 p, row by row, to rounding.
TEST(Trace, DerivativeOfAnIntegratorIsItsInput) {
  dyson::test_support::WorkDirectory work;
  const auto file = work.file("der.csv");
  const auto run = work.run("tests/compiler/trace/derivative.dnd",
                            {"--until", "5", "--dt", "0.001", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = dyson::test_support::read_trace(file);
  const auto t = trace.column("time"), x = trace.column("x"), dx = trace.column("dx");
  const auto p = trace.column("p"), q = trace.column("q");
  const auto dp = trace.column("dp"), dq = trace.column("dq");
  ASSERT_EQ(t.size(), 5001u);
  for (std::size_t i = 0; i < t.size(); ++i) {
    ASSERT_NEAR(dx[i], std::cos(t[i]), 1e-12) << "t = " << t[i];
    ASSERT_NEAR(x[i], std::sin(t[i]), 1e-9) << "t = " << t[i];
    ASSERT_NEAR(dp[i], q[i], 1e-12) << "t = " << t[i];
    ASSERT_NEAR(dq[i], -9.0 * p[i], 1e-12) << "t = " << t[i];
    ASSERT_NEAR(dp[i], -3.0 * std::sin(3.0 * t[i]), 1e-8) << "t = " << t[i];
  }
}

}  // namespace

namespace {

// Entry actions take effect at the instant that enters the state (shown one row later): run
// counts its entries and samples the time of each; idle samples its entry time into a
// machine-local variable, at the first boundary too (the initial state's entry), and its guard,
// a time event, fires 50.5 ms after that, between grid times (the trace has a row there).
TEST(Trace, EntryActionsSampleAtTransitions) {
  dyson::test_support::WorkDirectory work;
  const auto file = work.file("entries.csv");
  const auto run = work.run("tests/compiler/trace/entry_actions.dnd",
                            {"--until", "2", "--dt", "0.001", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = dyson::test_support::read_trace(file);
  const auto time = trace.column("time"), state = trace.column("state");
  const auto entries = trace.column("entries"), sampled = trace.column("sampled");
  const auto armed = trace.column("idle_since");
  ASSERT_EQ(entries[0], 0.0);
  ASSERT_EQ(sampled[0], -1.0);
  ASSERT_EQ(armed[0], -1.0);
  double expected_entries = 0, expected_sampled = -1, expected_armed = 0;
  for (std::size_t i = 1; i < time.size(); ++i) {
    if (state[i] != state[i - 1]) {
      // The discrete blocks stepped at the previous row's instant (a grid time or an event).
      const double instant = time[i - 1];
      if (state[i] == 1) {
        // The instant both conditions hold, to the `after`s' half nanosecond of slack and
        // time events' snap to a grid time within 1 ns (TimeEvents::kTolerance).
        EXPECT_NEAR(instant, std::max(0.3, expected_armed + 0.0505), 2e-9) << "t = " << time[i];
        ++expected_entries;
        expected_sampled = instant;
      }
      if (state[i] == 0) expected_armed = instant;
    }
    ASSERT_EQ(entries[i], expected_entries) << "t = " << time[i];
    ASSERT_NEAR(sampled[i], expected_sampled, 1e-12) << "t = " << time[i];
    ASSERT_NEAR(armed[i], expected_armed, 1e-12) << "t = " << time[i];
  }
  // A cycle is 0.25 s in run, 0.1 s in rest and 50.5 ms in idle: run is entered at 0.3,
  // 0.7005, 1.101, 1.5015 and 1.902.
  EXPECT_EQ(expected_entries, 5);
  EXPECT_NEAR(expected_sampled, 1.902, 1e-8);
}

}  // namespace

namespace {

// A module at 100 Hz under a 1 kHz simulation: its pre holds the time of the last tick for ten
// rows, its edge fires once per crossing at the first tick past it, its machine's `after 25 ms`
// waits for the tick at 30 ms; the system's own pre still steps every row.
TEST(Trace, ModuleSampleRateStepsItsBlocksAtTicks) {
  dyson::test_support::WorkDirectory work;
  const auto file = work.file("rate.csv");
  const auto run = work.run("tests/compiler/trace/sample_rate.dnd",
                            {"--until", "2", "--dt", "0.001", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = dyson::test_support::read_trace(file);
  const auto time = trace.column("time"), slow = trace.column("slow_previous");
  const auto fast = trace.column("fast_previous"), up = trace.column("slow_up");
  const auto phase = trace.column("slow_phase");
  ASSERT_EQ(time.size(), 2001u);
  ASSERT_EQ(slow[0], -1.0);
  ASSERT_EQ(fast[0], -1.0);
  std::vector<double> rises;
  std::size_t last_change = 1;
  for (std::size_t i = 1; i < time.size(); ++i) {
    ASSERT_EQ(fast[i], time[i - 1]) << "t = " << time[i];
    // Ticks at rows 0, 10, 20, ...; a row shows the value stored at the last tick before it.
    ASSERT_EQ(slow[i], time[10 * ((i - 1) / 10)]) << "t = " << time[i];
    if (up[i] != 0) {
      EXPECT_EQ(i % 10, 0u) << "an edge fires at a tick, t = " << time[i];
      rises.push_back(time[i]);
    }
    if (phase[i] != phase[i - 1]) {
      EXPECT_EQ(i - last_change, 30u) << "t = " << time[i];
      last_change = i;
    }
  }
  ASSERT_EQ(rises.size(), 2u);  // sin(2 pi t) > 0.5 from 1/12 and 1 + 1/12 on
  for (std::size_t k = 0; k < rises.size(); ++k) {
    const double crossing = static_cast<double>(k) + 1.0 / 12.0;
    EXPECT_GE(rises[k], crossing);
    EXPECT_LT(rises[k], crossing + 0.01);
  }
  EXPECT_GT(last_change, 1900u);  // the machine kept blinking
}

}  // namespace

namespace {

// int arithmetic is exact: the counter adds `step` once per crossing, its remainder and its
// quotient follow; an int parameter refuses a --set value that is not whole.
TEST(Trace, IntCounterIsExactAndRefusesRealParameters) {
  dyson::test_support::WorkDirectory work;
  const auto file = work.file("ints.csv");
  auto run = work.run("tests/compiler/trace/int_counter.dnd",
                      {"--until", "3.5", "--dt", "0.001", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = dyson::test_support::read_trace(file);
  const auto time = trace.column("time"), up = trace.column("up"), count = trace.column("count");
  const auto phase = trace.column("phase"), half = trace.column("half");
  double rises = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    ASSERT_EQ(count[i], 2 * rises) << "t = " << time[i];  // pre: the edges before this row
    ASSERT_EQ(phase[i], std::fmod(2 * rises, 3)) << "t = " << time[i];
    ASSERT_EQ(half[i], 2 * rises / 4) << "t = " << time[i];
    if (up[i] != 0) ++rises;
  }
  EXPECT_EQ(rises, 4);  // at 1/12 + k, k = 0..3
  run = work.run("tests/compiler/trace/int_counter.dnd", {"--until", "1", "--set", "step=1.5"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.stderr_text.find("parameter 'step' is an int"), std::string::npos)
      << run.stderr_text;
}

}  // namespace

namespace {

// Piecewise-linear interpolation of a ramp, against the table computed here, and clamped at
// both ends; the second table's value is a parameter.
TEST(Trace, LookupTableInterpolatesAndClamps) {
  dyson::test_support::WorkDirectory work;
  const auto file = work.file("lookup.csv");
  const auto run =
      work.run("tests/compiler/trace/lookup_table.dnd",
               {"--until", "2", "--dt", "0.001", "--set", "scale=4", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = dyson::test_support::read_trace(file);
  const auto t = trace.column("time"), y = trace.column("y"), z = trace.column("z");
  const std::vector<double> xs{-0.5, 0, 1.5, 2}, ys{1, 0, 3, -1};
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double x = 2 * t[i] - 1;
    double expected = x <= xs.front() ? ys.front() : ys.back();
    for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
      if (x > xs[k] && x <= xs[k + 1]) {
        expected = ys[k] + (ys[k + 1] - ys[k]) * (x - xs[k]) / (xs[k + 1] - xs[k]);
      }
    }
    ASSERT_NEAR(y[i], expected, 1e-12) << "t = " << t[i];
    ASSERT_NEAR(z[i], 4 * std::clamp(x, 0.0, 1.0), 1e-12) << "t = " << t[i];
  }
}

}  // namespace

namespace {

using dyson::test_support::read_trace;
using dyson::test_support::WorkDirectory;

// A vector's name selects its elements for the trace (`--signals p` logs p[0] and p[1]), but
// cannot be a stop condition, which is one boolean signal.
TEST(Trace, VectorNameSelectsItsElements) {
  WorkDirectory work;
  const auto file = work.file("selected.csv");
  const auto run = work.run("tests/compiler/trace/vector_oscillator.dnd",
                            {"--until", "0.01", "--dt", "0.001", "--trace", file.string(),
                             "--signals", "radius,p,ahead"});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const std::string text = dyson::test_support::read_text(file);
  EXPECT_EQ(text.substr(0, text.find('\n')), "time,radius,p[0],p[1],ahead[0],ahead[1]");
  const auto stop = work.run("tests/compiler/trace/vector_oscillator.dnd",
                             {"--until", "0.01", "--dt", "0.001", "--fail-when", "ahead"});
  EXPECT_NE(stop.exit_code, 0);
  EXPECT_NE(stop.stderr_text.find("'ahead' is a vector; a stop condition is one boolean signal"),
            std::string::npos)
      << stop.stderr_text;
}

// Vector signals are scalarised element by element: a 2-D oscillator written with vectors
// follows cos/sin per element, its reductions keep |p| = 1 and p.q = 0, and vector instance
// ports connect positionally and by name (a scalar broadcast to a vector port).
TEST(Trace, VectorOscillatorFollowsCosineAndSine) {
  WorkDirectory work;
  const auto trace_file = work.file("vectors.csv");
  const auto run = work.run("tests/compiler/trace/vector_oscillator.dnd",
                            {"--until", "5", "--dt", "0.001", "--trace", trace_file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = read_trace(trace_file);
  const auto time = trace.column("time");
  const auto p0 = trace.column("p[0]"), p1 = trace.column("p[1]");
  const auto q0 = trace.column("q[0]"), q1 = trace.column("q[1]");
  const auto radius = trace.column("radius"), pq = trace.column("pq");
  const auto energy = trace.column("energy"), total = trace.column("total");
  const auto ahead0 = trace.column("ahead[0]"), ahead1 = trace.column("ahead[1]");
  const auto y1 = trace.column("y1"), twice0 = trace.column("twice[0]");
  const auto n_y0 = trace.column("n.y[0]"), n_y1 = trace.column("n.y[1]");
  const auto dp0 = trace.column("dp[0]"), dp1 = trace.column("dp[1]");
  ASSERT_EQ(time.size(), 5001u);
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double t = time[i], c = std::cos(t), s = std::sin(t);
    ASSERT_NEAR(p0[i], c, 1e-9) << "t = " << t;
    ASSERT_NEAR(p1[i], s, 1e-9) << "t = " << t;
    ASSERT_NEAR(q0[i], -s, 1e-9) << "t = " << t;
    ASSERT_NEAR(q1[i], c, 1e-9) << "t = " << t;
    ASSERT_NEAR(dp0[i], q0[i], 1e-12) << "t = " << t;  // der(p) is the integrators' input, q
    ASSERT_NEAR(dp1[i], q1[i], 1e-12) << "t = " << t;
    ASSERT_NEAR(radius[i], 1.0, 1e-9) << "t = " << t;
    ASSERT_NEAR(pq[i], 0.0, 1e-9) << "t = " << t;
    ASSERT_NEAR(energy[i], 2.0, 1e-9) << "t = " << t;
    ASSERT_NEAR(total[i], c + s, 1e-9) << "t = " << t;
    ASSERT_EQ(ahead0[i], p0[i] > 0 ? 1.0 : 0.0) << "t = " << t;
    ASSERT_EQ(ahead1[i], p1[i] > 0.5 ? 1.0 : 0.0) << "t = " << t;
    ASSERT_NEAR(y1[i], 2 * q1[i] + 1, 1e-12) << "t = " << t;
    ASSERT_NEAR(twice0[i], 2 * q0[i], 1e-12) << "t = " << t;
    ASSERT_EQ(n_y0[i], 3.0);
    ASSERT_EQ(n_y1[i], 3.0);
  }
}

}  // namespace

namespace {

using dyson::test_support::read_trace;
using dyson::test_support::WorkDirectory;

// wrap computed another way: fmod (exact) to (-2 pi, 2 pi), then one step of 2 pi into
// (-pi, pi], exact by Sterbenz's lemma; (-pi, pi] holds one x - 2 pi k, so wrap must equal it.
double reference_wrap(double x) {
  const double pi = std::numbers::pi, two_pi = 2 * std::numbers::pi;
  double r = std::fmod(x, two_pi);
  if (r > pi) {
    r -= two_pi;
  } else if (r <= -pi) {
    r += two_pi;
  }
  return r;
}

// wrap, deg and rad in generated code: wrap is exactly pi at ±pi and ±3 pi, exact far out and
// near zero, and along an angle turning through 22 turns it stays in (-pi, pi] pointing the
// angle's way; rad undoes deg; deg(time) >= 90 is a time event (deg scales time's rate), so under
// RK4 the edge fires at pi/2 s, between the grid's 1.57 and 1.58.
TEST(Trace, AnglesWrapAndConvert) {
  WorkDirectory work;
  const auto file = work.file("angles.csv");
  const auto run = work.run(
      "tests/compiler/trace/angles.dnd",
      {"--until", "20", "--dt", "0.01", "--set", "a=-4", "--set", "w=7", "--trace", file.string()});
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const auto trace = read_trace(file);
  const double pi = std::numbers::pi;
  EXPECT_EQ(trace.column("at_pi").back(), pi);
  EXPECT_EQ(trace.column("at_minus_pi").back(), pi);
  EXPECT_EQ(trace.column("at_3pi").back(), pi);
  EXPECT_EQ(trace.column("at_minus_3pi").back(), pi);
  EXPECT_EQ(trace.column("far").back(), reference_wrap(1e9));
  EXPECT_NEAR(std::sin(trace.column("far").back()), std::sin(1e9), 6e-8);  // 1e9's half ulp
  EXPECT_EQ(trace.column("tiny").back(), 1e-300);
  EXPECT_EQ(trace.column("given").back(), 2 * pi - 4);
  EXPECT_NEAR(trace.column("degrees").back(), -4 * 180 / pi, 1e-13);
  EXPECT_NEAR(trace.column("round_trip").back(), -4.0, 1e-15);
  EXPECT_EQ(trace.column("right_angle").back(), 90.0);
  EXPECT_NEAR(trace.column("quarter_turn").back(), pi / 2, 1e-9);
  const auto time = trace.column("time"), turning = trace.column("turning");
  ASSERT_GE(time.size(), 2001u);
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double angle = 7 * time[i];
    ASSERT_GT(turning[i], -pi) << "t = " << time[i];
    ASSERT_LE(turning[i], pi) << "t = " << time[i];
    ASSERT_EQ(turning[i], reference_wrap(angle)) << "t = " << time[i];
    ASSERT_NEAR(std::sin(turning[i]), std::sin(angle), 1e-13) << "t = " << time[i];
    ASSERT_NEAR(std::cos(turning[i]), std::cos(angle), 1e-13) << "t = " << time[i];
  }
}

}  // namespace
