// The tube check of one signal against a reference, as the Modelica Association's csv-compare
// (https://github.com/modelica-tools/csv-compare) builds it: around every point of the
// reference curve (linearly interpolated between its samples) a rectangle of half-width
// `time` and half-height `abs + rel * |value|`. The tube's lower envelope at t is the smallest
// (value - tolerance) of the reference within [t - time, t + time], its upper envelope the
// largest (value + tolerance): its samples inside the window and its interpolated values at
// the window's ends (clipped to the reference's time range). A tested value must lie between
// them at each of its instants. So a step shifted by less than `time` passes, a changed gain
// fails. Linear in the number of samples (a sliding window with monotone queues), no recursion:
// traces can be millions of rows. Used by `dyson diff` (cli/diff_command), and meant for
// `dyson test`'s golden traces.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>

namespace dyson::cli::trace_compare {

// A call the tube cannot answer: mismatched or decreasing times, a negative tolerance, a tested
// instant outside the reference's time range (not covered). The message names no file; the
// caller adds it.
class TubeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Tolerance {
  double abs = 0.0;   // value, absolute
  double rel = 0.0;   // value, relative to |reference value|
  double time = 0.0;  // half-width of the time window, in seconds
};

// A sampled curve: `times` do not decrease (equal times are a jump, as at an event).
struct Curve {
  std::span<const double> times;
  std::span<const double> values;
};

// The first tested instant outside the tube.
struct Violation {
  double time = 0.0;
  double value = 0.0;
  double lower = 0.0;  // the tube there
  double upper = 0.0;
  double distance = 0.0;  // how far outside
};

// A NaN in either curve: a failure at that instant.
struct NanValue {
  double time = 0.0;
  bool in_reference = false;  // else in the tested curve
};

struct TubeResult {
  double max_distance = 0.0;         // the largest distance outside the tube (0 when inside)
  double max_distance_time = 0.0;    // where (the tested instant)
  double max_difference = 0.0;       // the largest |reference - tested| at the tested instants
  double max_difference_time = 0.0;  // where
  std::optional<Violation> first_violation;
  std::optional<NanValue> nan;

  bool inside() const { return !first_violation && !nan; }
};

// Checks `tested` against the tube around `reference`. Throws TubeError for an empty
// reference, sizes that differ, decreasing times, a negative or non-finite tolerance, or a
// tested instant outside the reference's time range.
TubeResult check_tube(const Curve& reference, const Curve& tested, const Tolerance& tolerance);

}  // namespace dyson::cli::trace_compare
