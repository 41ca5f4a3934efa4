// How fast an expression of a flat network moves with time between step boundaries, when it is
// affine in time there: `time - entered + 5e-10` moves at 1, `0.37 * time` at 0.37, `k * time`
// at k, `(if m.a then m.time_in_state else 0)` at 1 while m is in a and at 0 otherwise; `x` (a
// continuous state), the plant, or `sin(time)` at no rate that the step's start gives. Discrete
// states, parameters and constants hold still between boundaries. passes/events uses it to find
// the time events (timers, `since`, `pulse`), whose instants fixed-step solvers compute at a
// step's start, so that `after d` is exact under every solver.
#pragma once

#include <unordered_map>
#include <vector>

#include "compiler/ir/network.hpp"

namespace dyson::compiler::passes {

class TimeRates {
 public:
  // Rates of every signal, in evaluation order. Precondition: `network` was scheduled.
  explicit TimeRates(const ir::Network& network);

  // d/dt of `e` between boundaries, as an expression of values that hold still there (folded to
  // a constant where it can be), or nullptr when there is none (`e` reads a continuous state or
  // the plant, is not affine in time, or its rate would be a tree of more than kMaxRateSize
  // nodes). Iterative: no recursion on the expression's depth.
  ir::ExprPtr of(const ir::ExprPtr& e);

  static constexpr std::size_t kMaxRateSize = 256;

 private:
  struct Rate {
    ir::ExprPtr rate;      // nullptr: none
    std::size_t size = 1;  // of `rate` written out as a tree (saturating)
  };
  struct Entry {
    Rate rate;
    std::size_t value_size = 1;  // of the expression itself written out as a tree (saturating)
  };
  Rate combine(const ir::Expr& e);

  std::vector<Rate> signal_rates_;
  std::unordered_map<const ir::Expr*, Entry> memo_;
};

// Whether `e` is the constant `value`.
bool is_constant(const ir::ExprPtr& e, double value);

}  // namespace dyson::compiler::passes
