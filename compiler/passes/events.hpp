// Pass 4 (after schedule): the events of a flat network, for variable-step solvers.
//
// A comparison of numbers (`<`, `<=`, `>`, `>=`) whose operands vary between step boundaries
// (they read time, a continuous state or the plant) and that drives a discrete block is a zero
// crossing: CVODE locates the roots of lhs - rhs, and the discrete blocks step there. "Drives a
// discrete block" is the fan-in, through signals, of every discrete state's next value and
// condition, of the FOX units, of the integrators' resets, and of every bool signal (any of
// which `--fail-when` or `--succeed-when` may name). `==` and `!=` are not crossings, and
// neither is a module sample rate's tick (it steps on the grid). `after d` guards are
// comparisons of time like any other; those affine in time and reading nothing the solver
// integrates (timers, `since`, `pulse`) are also marked time events (passes/time_rate), whose
// instant a fixed-step solver computes at the step's start. The condition of an `if` or
// a `gate` (both without state) counts only as a bool signal: a combinational switch that
// chatters (friction's sign near v = 0) would stop the solver at every flip.
//
// The pass also marks which discrete states the continuous part reads (the derivatives, the
// actuators, the zero crossings, through signals): only their changes need a fresh evaluation
// after update().
#pragma once

#include "compiler/ir/network.hpp"

namespace dyson::compiler::passes {

// Sets network.crossings and each discrete state's read_by_solver. Precondition: `network` was
// elaborated and scheduled without errors.
void find_events(ir::Network& network);

}  // namespace dyson::compiler::passes
