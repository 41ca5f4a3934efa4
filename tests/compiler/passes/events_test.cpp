// passes/events: which comparisons become zero crossings (those that drive a discrete block or a
// bool signal and vary between step boundaries), one crossing per distinct comparison, and which
// discrete states the continuous part reads.
#include "compiler/passes/events.hpp"
#include "compiler/driver/compilation.hpp"
#include "compiler/ir/print.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::ir::Network;

struct Events {
  std::vector<std::string> crossings;   // each as DND
  std::vector<std::string> time_rates;  // each crossing's, as DND ("": not a time event)
  std::vector<std::string> read_by_solver;
  std::vector<std::string> not_read_by_solver;
};

// Compiles `text` as `dyson emit` does (passes/events runs last) and reads off its events.
Events events_of(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "events";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
  std::optional<Network> network;
  if (c.load(path) && c.check()) network = c.network();
  Events events;
  EXPECT_TRUE(network.has_value()) << name;
  if (!network) return events;
  for (const auto& crossing : network->crossings) {
    events.crossings.push_back(dyson::compiler::ir::to_dnd(*crossing.comparison, *network));
    events.time_rates.push_back(
        crossing.time_rate ? dyson::compiler::ir::to_dnd(*crossing.time_rate, *network) : "");
  }
  for (const auto& d : network->discrete_states) {
    (d.read_by_solver ? events.read_by_solver : events.not_read_by_solver).push_back(d.name);
  }
  return events;
}

using Names = std::vector<std::string>;

// Comparisons of varying numbers under an edge, a hold's condition and a bool signal are
// crossings; one of constants and discrete states only, or one that only a real signal reads,
// is not; `==` is not.
TEST(Events, CrossingsAreTheVaryingComparisonsThatDriveDiscreteBlocks) {
  const Events e = events_of("drive.dnd", R"(system S(level: real = 0.5) {
  output x: real = integrate(1);
  output up: bool = rising(x > level);
  output held: real = hold(x, when = time >= 2);
  output count: int = pre(count + up, init = 0);
  output many: bool = count > 2;
  output scaled: real = if x < 3 then 1 else 0;
  output exact: bool = x == 1;
  output fallen: bool = x <= -1;
})");
  EXPECT_EQ(e.crossings, (Names{"x > level", "x <= -1", "time >= 2"}));
}

// gate() has no state: its condition is a crossing as a bool signal, not written inline (a
// combinational switch, like `if`).
TEST(Events, AGateConditionIsACrossingAsABoolSignal) {
  const Events e = events_of("gate.dnd", R"(system S {
  output x: real = integrate(1);
  signal open: bool = x > 0.3;
  output named: real = gate(x, when = open);
  output inline: real = gate(x, when = x > 0.6);
})");
  EXPECT_EQ(e.crossings, (Names{"x > 0.3"}));
}

// An edge's condition is read by its signal and by its memory: one crossing, not two.
TEST(Events, TheSameComparisonIsOneCrossing) {
  const Events e = events_of("same.dnd", R"(system S {
  output x: real = integrate(1);
  output up: bool = rising(x > 1 and x < 2);
})");
  EXPECT_EQ(e.crossings, (Names{"x > 1", "x < 2"}));
}

// A module's sample-rate tick steps on the grid: no crossing; the comparisons under it are.
TEST(Events, ASampleRateTickIsNoCrossing) {
  const Events e = events_of("rate.dnd", R"(module Slow rate 10 ms {
  input u: real;
  output up: bool = rising(u > 0);
}
system S {
  instance slow = Slow(sin(time));
  output up: bool = slow.up;
})");
  EXPECT_EQ(e.crossings, (Names{"slow.u > 0"}));
}

// Machine guards on varying signals and `after` timers are crossings; a reset's event too.
TEST(Events, GuardsTimersAndResetsAreCrossings) {
  const Events e = events_of("machine.dnd", R"(system S {
  output h: real = integrate(v, init = 1);
  output v: real = integrate(-9.81, reset = falling(h > 0), to = -0.8 * v);
  machine m initial a {
    state a { -> b when h < 0.5; }
    state b { -> a after 0.2 s; }
  }
})");
  EXPECT_EQ(e.crossings,
            (Names{"h < 0.5", "(if held(m.active) == 1 then m.time_in_state else 0) + 5e-10 >= 0.2",
                   "h > 0"}));
}

// Comparisons affine in time that read nothing the solver integrates are time events, with the
// rate of lhs - rhs: timers (in their state only), since(), pulse(), a time scaled by a constant
// or a parameter, through signals and a held value. One that reads a state or a nonlinear
// function of time is not.
TEST(Events, TimeEventsAreTheComparisonsAffineInTime) {
  const Events e = events_of("time_rates.dnd", R"(system S(k: real = 2) {
  output x: real = integrate(1);
  signal up: bool = rising(x > 1);
  signal slow: real = 0.37 * time - hold(time, when = up) / 2;
  signal late: bool = slow > 0.5;
  signal ends: bool = since(up) > 0.25 s;
  signal kick: bool = pulse(up, 0.1 s);
  signal wave: bool = sin(time) > 0.5;
  signal scaled: bool = k * time > 3;
  signal falling_time: bool = 4 - time / 2 < 1;
  machine m initial a { state a { -> b after 0.2 s; } state b { } }
})");
  EXPECT_EQ(e.crossings,
            (Names{"x > 1", "slow > 0.5", "time - held(ends.since3) > 0.25",
                   "time - held(kick.pulse4) < 0.1", "sin(time) > 0.5", "k * time > 3",
                   "4 - time / 2 < 1",
                   "(if held(m.active) == 0 then m.time_in_state else 0) + 5e-10 >= 0.2"}));
  EXPECT_EQ(e.time_rates,
            (Names{"", "0.37", "1", "1", "", "k", "-0.5", "if held(m.active) == 0 then 1 else 0"}));
}

// deg and rad are products by a constant: they scale the rate, folded when it is a number;
// wrap jumps by 2 pi, so a comparison of it is no time event.
TEST(Events, DegAndRadScaleTheRateWrapIsNoTimeEvent) {
  const Events e = events_of("angle_rates.dnd", R"(system S(k: real = 2) {
  signal turned: bool = deg(time) >= 90;
  signal scaled: bool = rad(k * time) > 1;
  signal wrapped: bool = wrap(time) > 1;
})");
  EXPECT_EQ(e.crossings, (Names{"deg(time) >= 90", "rad(k * time) > 1", "wrap(time) > 1"}));
  EXPECT_EQ(e.time_rates, (Names{"57.29577951308232", "rad(k)", ""}));
}

// A rate that would be written out as a huge tree (each signal adds its predecessor to itself:
// 2^40 terms) is no time event, and finding that out is quick: sizes saturate.
TEST(Events, AHugeRateIsNoTimeEvent) {
  std::string text = "system S(k: real = 2) {\n  signal s0: real = k * time;\n";
  for (int i = 1; i <= 40; ++i) {
    text += "  signal s" + std::to_string(i) + ": real = s" + std::to_string(i - 1) + " + s" +
            std::to_string(i - 1) + ";\n";
  }
  text += "  output late: bool = s40 > 3;\n  output early: bool = s3 > 3;\n}\n";
  const Events e = events_of("huge_rate.dnd", text);
  EXPECT_EQ(e.crossings, (Names{"s40 > 3", "s3 > 3"}));
  EXPECT_EQ(e.time_rates, (Names{"", "k + k + (k + k) + (k + k + (k + k))"}));
}

// Only the discrete states that the derivatives, the actuators or a crossing read need a fresh
// evaluation when they change: here the hold feeds a derivative, pre() only the trace.
TEST(Events, DiscreteStatesTheSolverReads) {
  const Events e = events_of("solver_reads.dnd", R"(system S {
  output x: real = integrate(held - x);
  output held: real = hold(sin(time), when = rising(x > 0.3));
  output previous: real = pre(x);
})");
  EXPECT_EQ(e.read_by_solver, (Names{"held.state"}));
  EXPECT_EQ(e.not_read_by_solver, (Names{"held.rising1", "previous.state"}));
}

}  // namespace
