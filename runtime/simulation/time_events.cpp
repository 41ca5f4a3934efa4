#include "runtime/simulation/time_events.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dyson::runtime::simulation {

TimeEvents::TimeEvents(std::size_t num_crossings)
    : rates_(num_crossings, 0.0),
      instants_(num_crossings, 0.0),
      directions_(num_crossings, 0),
      due_(num_crossings, false) {}

bool TimeEvents::next(double t, double t1, const double* g) {
  // The instant each g reaches 0, moving at its rate from its value at t; +inf if it is no time
  // event now, moves away or has just crossed.
  constexpr double never = std::numeric_limits<double>::infinity();
  double earliest = never;
  for (std::size_t k = 0; k < rates_.size(); ++k) {
    const double at = rates_[k] != 0.0 ? t - g[k] / rates_[k] : never;
    instants_[k] = at > t + kTolerance ? at : never;
    earliest = std::min(earliest, instants_[k]);
  }
  due_at_end_ = false;
  if (earliest >= t1 - kTolerance) {
    // None inside: those near t1 fire at t1, where the grid puts them.
    for (std::size_t k = 0; k < rates_.size(); ++k) {
      due_[k] = std::abs(instants_[k] - t1) <= kTolerance;
      due_at_end_ = due_at_end_ || due_[k];
    }
    return false;
  }
  instant_ = earliest;
  for (std::size_t k = 0; k < rates_.size(); ++k) {
    directions_[k] = instants_[k] <= earliest + kTolerance ? (rates_[k] > 0 ? 1 : -1) : 0;
  }
  return true;
}

bool TimeEvents::force_at_end(const double* g) {
  bool any = false;
  for (std::size_t k = 0; k < rates_.size(); ++k) {
    // Not yet crossed: g has not reached 0 in the direction it moves.
    const bool before = due_[k] && (rates_[k] > 0 ? g[k] <= 0.0 : g[k] >= 0.0);
    directions_[k] = before ? (rates_[k] > 0 ? 1 : -1) : 0;
    any = any || before;
  }
  return any;
}

}  // namespace dyson::runtime::simulation
