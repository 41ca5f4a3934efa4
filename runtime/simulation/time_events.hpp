// Time events under a fixed-step solver (RK4, Euler): the crossings whose lhs - rhs g moves only
// with time between step boundaries, at a rate the discrete state gives
// (Network::crossing_time_rates: `after d` timers, `since(e) > c`, `pulse`). At a step's start
// their instants t - g / rate are known, so the simulator ends the step at the earliest one inside
// it, steps the discrete blocks there, and goes on: timers are exact, not rounded up to the grid.
// CVODE needs none of this: its root finding locates them like every other crossing.
#pragma once

#include <cstddef>
#include <vector>

namespace dyson::runtime::simulation {

class TimeEvents {
 public:
  // An instant within this of a step's end fires at the end, and one within it of the step's
  // start has just fired: timers on the grid (`after 0.1` on a 1 ms grid) stay on the grid,
  // whatever the rounding of t - entered.
  static constexpr double kTolerance = 1e-9;  // s

  TimeEvents() = default;
  explicit TimeEvents(std::size_t num_crossings);

  bool empty() const { return rates_.empty(); }
  // Where the network writes each crossing's rate for the step about to start.
  double* rates() { return rates_.data(); }

  // For a step from t to t1, with g the crossings at t and rates() theirs: whether a time event
  // falls strictly inside, in (t + kTolerance, t1 - kTolerance). If so, instant() is the earliest
  // and directions() says which crossings fire there (+1 rising, -1 falling, 0 not), as CVODE's
  // root information does. Otherwise due_at_end() tells whether one falls within kTolerance of
  // t1. Allocates nothing.
  bool next(double t, double t1, const double* g);
  double instant() const { return instant_; }
  const int* directions() const { return directions_.data(); }
  bool due_at_end() const { return due_at_end_; }
  // At t1, with g the crossings there as computed: the crossings due at t1 that still read as
  // before their crossing (by rounding, t - entered a hair short of d), which the event must
  // force past it; whether there is any. The directions are then in directions().
  bool force_at_end(const double* g);

 private:
  std::vector<double> rates_;     // d g / dt of every crossing (0: not a time event)
  std::vector<double> instants_;  // next(): when each crossing fires (+inf: not in this step)
  std::vector<int> directions_;
  std::vector<bool> due_;  // the crossings due within kTolerance of the step's end
  double instant_ = 0.0;
  bool due_at_end_ = false;
};

}  // namespace dyson::runtime::simulation
