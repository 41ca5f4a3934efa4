#include "cli/trace_compare/tube.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

namespace dyson::cli::trace_compare {
namespace {

void check_curve(const Curve& curve, const char* name) {
  if (curve.times.size() != curve.values.size()) {
    throw TubeError(fmt::format("the {} curve has {} times but {} values", name, curve.times.size(),
                                curve.values.size()));
  }
  for (std::size_t i = 0; i < curve.times.size(); ++i) {
    if (!std::isfinite(curve.times[i])) {
      throw TubeError(fmt::format("the {} curve's time {} is not finite", name, curve.times[i]));
    }
    if (i > 0 && curve.times[i] < curve.times[i - 1]) {
      throw TubeError(fmt::format("the {} curve's time decreases from {:.9g} to {:.9g} s", name,
                                  curve.times[i - 1], curve.times[i]));
    }
  }
}

// The reference linearly interpolated at instants that do not decrease, each found from where
// the previous one was: linear over a whole sweep. At a jump (equal times) the later value.
class Interpolator {
 public:
  explicit Interpolator(const Curve& curve) : curve_(curve) {}

  // `x` within the curve's time range.
  double at(double x) {
    const auto& t = curve_.times;
    while (k_ + 1 < t.size() && t[k_ + 1] <= x) ++k_;
    if (k_ + 1 == t.size()) return curve_.values[k_];
    // t[k_] <= x < t[k_ + 1], so the interval is not empty.
    const double w = (x - t[k_]) / (t[k_ + 1] - t[k_]);
    return curve_.values[k_] + w * (curve_.values[k_ + 1] - curve_.values[k_]);
  }

 private:
  const Curve& curve_;
  std::size_t k_ = 0;
};

// The extremum of keys[i] over a window of indices that only moves right: a monotone queue
// (each index enters and leaves once). Indices enter in increasing order, so a vector with a
// moving head is the queue.
class WindowExtremum {
 public:
  WindowExtremum(const std::vector<double>& keys, bool minimum) : keys_(keys), minimum_(minimum) {
    queue_.reserve(keys.size());
  }

  void push(std::size_t i) {
    while (queue_.size() > head_ && !better(queue_.back(), i)) queue_.pop_back();
    queue_.push_back(i);
  }
  // Drops the indices before `first`.
  void drop_before(std::size_t first) {
    while (head_ < queue_.size() && queue_[head_] < first) ++head_;
  }
  bool empty() const { return head_ == queue_.size(); }
  double value() const { return keys_[queue_[head_]]; }

 private:
  // Whether the queued `kept` stays in front of the newer `i`: strictly better than it.
  bool better(std::size_t kept, std::size_t i) const {
    return minimum_ ? keys_[kept] < keys_[i] : keys_[kept] > keys_[i];
  }

  const std::vector<double>& keys_;
  bool minimum_;
  std::vector<std::size_t> queue_;
  std::size_t head_ = 0;
};

std::optional<std::size_t> first_nan(const Curve& curve) {
  for (std::size_t i = 0; i < curve.values.size(); ++i) {
    if (std::isnan(curve.values[i])) return i;
  }
  return std::nullopt;
}

}  // namespace

TubeResult check_tube(const Curve& reference, const Curve& tested, const Tolerance& tolerance) {
  for (const double t : {tolerance.abs, tolerance.rel, tolerance.time}) {
    if (!(t >= 0.0) || !std::isfinite(t)) {
      throw TubeError(fmt::format("a tolerance must be finite and not negative, not {}", t));
    }
  }
  check_curve(reference, "reference");
  check_curve(tested, "tested");
  if (reference.times.empty()) throw TubeError("the reference curve has no samples");
  const double first = reference.times.front();
  const double last = reference.times.back();
  for (const double t : tested.times) {
    if (t < first || t > last) {
      throw TubeError(
          fmt::format("t = {:.9g} s is not covered: the reference spans [{:.9g}, "
                      "{:.9g}] s",
                      t, first, last));
    }
  }

  TubeResult result;
  const auto nan_reference = first_nan(reference);
  const auto nan_tested = first_nan(tested);
  if (nan_reference || nan_tested) {
    const bool in_reference = nan_reference && (!nan_tested || reference.times[*nan_reference] <=
                                                                   tested.times[*nan_tested]);
    result.nan = NanValue{
        in_reference ? reference.times[*nan_reference] : tested.times[*nan_tested], in_reference};
    return result;
  }

  const auto tol = [&](double value) { return tolerance.abs + tolerance.rel * std::abs(value); };
  const std::size_t n = reference.times.size();
  std::vector<double> low(n), high(n);
  for (std::size_t i = 0; i < n; ++i) {
    low[i] = reference.values[i] - tol(reference.values[i]);
    high[i] = reference.values[i] + tol(reference.values[i]);
  }
  WindowExtremum lowest(low, true), highest(high, false);
  Interpolator at_start(reference), at_end(reference), at_instant(reference);
  std::size_t next = 0;   // the first reference sample not yet in the window
  std::size_t start = 0;  // the first reference sample in the window
  for (std::size_t j = 0; j < tested.times.size(); ++j) {
    const double t = tested.times[j];
    const double value = tested.values[j];
    const double window_start = std::max(t - tolerance.time, first);
    const double window_end = std::min(t + tolerance.time, last);
    while (next < n && reference.times[next] <= window_end) {
      lowest.push(next);
      highest.push(next);
      ++next;
    }
    while (start < next && reference.times[start] < window_start) ++start;
    lowest.drop_before(start);
    highest.drop_before(start);

    const double start_value = at_start.at(window_start);
    const double end_value = at_end.at(window_end);
    double lower = std::min(start_value - tol(start_value), end_value - tol(end_value));
    double upper = std::max(start_value + tol(start_value), end_value + tol(end_value));
    if (!lowest.empty()) lower = std::min(lower, lowest.value());
    if (!highest.empty()) upper = std::max(upper, highest.value());

    const double difference = std::abs(at_instant.at(t) - value);
    if (difference > result.max_difference) {
      result.max_difference = difference;
      result.max_difference_time = t;
    }
    const double distance = value > upper ? value - upper : value < lower ? lower - value : 0.0;
    if (distance > 0.0 && !result.first_violation) {
      result.first_violation = Violation{t, value, lower, upper, distance};
    }
    if (distance > result.max_distance) {
      result.max_distance = distance;
      result.max_distance_time = t;
    }
  }
  return result;
}

}  // namespace dyson::cli::trace_compare
