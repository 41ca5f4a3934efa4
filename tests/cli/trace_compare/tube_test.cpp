// The tube of trace_compare/tube.hpp on curves whose answer is known: what passes, what fails,
// where and by how much.
#include "cli/trace_compare/tube.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace dyson::cli::trace_compare {
namespace {

struct Samples {
  std::vector<double> times, values;
  Curve curve() const { return {times, values}; }
};

// f at t = i * dt for i = 0..n.
template <class F>
Samples sample(std::size_t n, double dt, F f) {
  Samples s;
  for (std::size_t i = 0; i <= n; ++i) {
    s.times.push_back(static_cast<double>(i) * dt);
    s.values.push_back(f(s.times.back()));
  }
  return s;
}

// A unit step at `at`, sampled every 1/64 s on [0, 2] (binary fractions: the window's ends fall
// exactly on samples).
Samples step(double at) {
  return sample(128, 1.0 / 64, [at](double t) { return t >= at ? 1.0 : 0.0; });
}

Samples sine(double gain) {
  return sample(300, 0.01, [gain](double t) { return gain * std::sin(t); });
}

TEST(Tube, IdenticalCurvesAreInsideWithNoDifference) {
  const auto a = sine(1.0);
  const auto r = check_tube(a.curve(), a.curve(), {});
  EXPECT_TRUE(r.inside());
  EXPECT_EQ(r.max_difference, 0.0);
  EXPECT_EQ(r.max_distance, 0.0);
}

// A step shifted by 2/64 s is inside a tube 3/64 s wide, outside one 1/64 s wide: first at
// 65/64 s, where the whole window is after the reference's step and the tested value still 0.
TEST(Tube, StepShiftedWithinTheTimeToleranceIsInsideAndBeyondItOutside) {
  const auto reference = step(1.0);
  const auto shifted = step(1.0 + 2.0 / 64);
  EXPECT_TRUE(check_tube(reference.curve(), shifted.curve(), {0, 0, 3.0 / 64}).inside());
  const auto r = check_tube(reference.curve(), shifted.curve(), {0, 0, 1.0 / 64});
  ASSERT_TRUE(r.first_violation);
  EXPECT_EQ(r.first_violation->time, 65.0 / 64);
  EXPECT_EQ(r.first_violation->value, 0.0);
  EXPECT_EQ(r.first_violation->lower, 1.0);
  EXPECT_EQ(r.first_violation->upper, 1.0);
  EXPECT_EQ(r.first_violation->distance, 1.0);
  EXPECT_EQ(r.max_distance, 1.0);
  // The shift the other way is caught as well, before the tested step.
  const auto early = check_tube(reference.curve(), step(1.0 - 2.0 / 64).curve(), {0, 0, 1.0 / 64});
  ASSERT_TRUE(early.first_violation);
  EXPECT_EQ(early.first_violation->time, 1.0 - 2.0 / 64);
}

// A gain 1% larger differs by at most 0.01 (|sin| <= 1, reached near t = pi/2): outside a
// tolerance of 0.5%, inside one of 2%, whether absolute or relative, and with no time tolerance
// the largest difference is that of the values.
TEST(Tube, GainChangedByOnePercentFailsTighterTolerancesAndPassesLooserOnes) {
  const auto a = sine(1.0);
  const auto b = sine(1.01);
  EXPECT_FALSE(check_tube(a.curve(), b.curve(), {0.005, 0, 0}).inside());
  EXPECT_TRUE(check_tube(a.curve(), b.curve(), {0.02, 0, 0}).inside());
  EXPECT_FALSE(check_tube(a.curve(), b.curve(), {0, 0.005, 0}).inside());
  EXPECT_TRUE(check_tube(a.curve(), b.curve(), {0, 0.02, 0}).inside());
  const auto r = check_tube(a.curve(), b.curve(), {0.02, 0, 0});
  EXPECT_NEAR(r.max_difference, 0.01, 1e-6);
  EXPECT_NEAR(r.max_difference_time, 1.57, 0.01);
}

// Inside the window, the reference's samples count as well as its values at the window's ends:
// a peak within `time` of an instant widens the tube there, upwards only.
TEST(Tube, ReferenceSamplesInsideTheWindowWidenTheTube) {
  const Samples peak{{0, 0.5, 1, 1.5, 2}, {0, 0, 1, 0, 0}};
  const Samples high{{1.25}, {0.9}};
  EXPECT_TRUE(check_tube(peak.curve(), high.curve(), {0, 0, 0.5}).inside());
  const auto narrow = check_tube(peak.curve(), high.curve(), {0, 0, 0.125});
  ASSERT_TRUE(narrow.first_violation);
  EXPECT_EQ(narrow.first_violation->lower, 0.25);  // the window's ends, interpolated
  EXPECT_EQ(narrow.first_violation->upper, 0.75);
  EXPECT_NEAR(narrow.first_violation->distance, 0.15, 1e-12);
  const Samples low{{1.25}, {-0.1}};
  const auto below = check_tube(peak.curve(), low.curve(), {0, 0, 0.5});
  ASSERT_TRUE(below.first_violation);
  EXPECT_EQ(below.first_violation->lower, 0.0);
  EXPECT_EQ(below.first_violation->upper, 1.0);
  EXPECT_NEAR(below.first_violation->distance, 0.1, 1e-12);
}

// The relative tolerance is a fraction of |reference value|: 1% of 100 covers 0.5, 1% of 1
// does not, and a negative value is measured by its magnitude.
TEST(Tube, RelativeToleranceScalesWithTheValue) {
  const Samples times{{0, 1}, {0, 0}};
  const auto constant = [&](double v) { return Samples{times.times, {v, v}}; };
  const Tolerance one_percent{0, 0.01, 0};
  EXPECT_TRUE(check_tube(constant(100).curve(), constant(100.5).curve(), one_percent).inside());
  EXPECT_TRUE(check_tube(constant(-100).curve(), constant(-100.5).curve(), one_percent).inside());
  const auto r = check_tube(constant(1).curve(), constant(1.5).curve(), one_percent);
  ASSERT_TRUE(r.first_violation);
  EXPECT_DOUBLE_EQ(r.first_violation->upper, 1.01);
  EXPECT_DOUBLE_EQ(r.first_violation->distance, 0.49);
}

// B's instants need not be A's: the reference is interpolated linearly between its samples.
TEST(Tube, TestedInstantsBetweenTheReferenceSamplesUseItsInterpolation) {
  const Samples line{{0, 1, 2}, {0, 2, 4}};
  const Samples on_it{{0.25, 0.5, 1.5, 2}, {0.5, 1, 3, 4}};
  const auto inside = check_tube(line.curve(), on_it.curve(), {});
  EXPECT_TRUE(inside.inside());
  EXPECT_EQ(inside.max_difference, 0.0);
  const Samples off_it{{0.25, 0.5, 1.5}, {0.5, 1.1, 3}};
  const auto r = check_tube(line.curve(), off_it.curve(), {0.05, 0, 0});
  ASSERT_TRUE(r.first_violation);
  EXPECT_EQ(r.first_violation->time, 0.5);
  EXPECT_DOUBLE_EQ(r.first_violation->lower, 0.95);
  EXPECT_DOUBLE_EQ(r.first_violation->upper, 1.05);
  EXPECT_NEAR(r.first_violation->distance, 0.05, 1e-12);
  EXPECT_NEAR(r.max_difference, 0.1, 1e-12);
}

// A NaN fails at its instant, whichever curve holds it, whatever the tolerance.
TEST(Tube, NanIsAFailureAtItsInstant) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Samples a{{0, 1, 2}, {0, 1, 2}};
  const Samples b{{0, 1, 2}, {0, nan, 2}};
  const auto tested = check_tube(a.curve(), b.curve(), {1e9, 1e9, 1});
  EXPECT_FALSE(tested.inside());
  ASSERT_TRUE(tested.nan);
  EXPECT_EQ(tested.nan->time, 1.0);
  EXPECT_FALSE(tested.nan->in_reference);
  const auto reference = check_tube(b.curve(), a.curve(), {1e9, 1e9, 1});
  ASSERT_TRUE(reference.nan);
  EXPECT_TRUE(reference.nan->in_reference);
}

std::string error_of(const Curve& reference, const Curve& tested, const Tolerance& tolerance) {
  try {
    check_tube(reference, tested, tolerance);
  } catch (const TubeError& e) {
    return e.what();
  }
  return "no error";
}

// An instant of B outside A's time range is not covered: an error naming the range, not a
// silent skip; so are decreasing times and a negative tolerance.
TEST(Tube, InstantsBeyondTheReferenceAndBadCallsAreErrors) {
  const Samples a{{0, 1, 2}, {0, 1, 2}};
  EXPECT_EQ(error_of(a.curve(), Samples{{1, 2.5}, {1, 2.5}}.curve(), {}),
            "t = 2.5 s is not covered: the reference spans [0, 2] s");
  EXPECT_EQ(error_of(a.curve(), Samples{{-1}, {0}}.curve(), {0, 0, 5}),
            "t = -1 s is not covered: the reference spans [0, 2] s");
  EXPECT_EQ(error_of(a.curve(), Samples{{1, 0.5}, {1, 0.5}}.curve(), {}),
            "the tested curve's time decreases from 1 to 0.5 s");
  EXPECT_EQ(error_of(a.curve(), a.curve(), {-1, 0, 0}),
            "a tolerance must be finite and not negative, not -1");
  EXPECT_EQ(error_of(Samples{}.curve(), a.curve(), {}), "the reference curve has no samples");
}

// A million rows with a window of ten thousand samples: a sliding window, not a scan of the
// window per instant nor recursion (no timing assert: that it finishes at all in the suite).
TEST(Tube, MillionRowTraceIsCheckedInOnePass) {
  const auto a = sample(1'000'000, 1e-6, [](double t) { return std::sin(10 * t); });
  // Delayed by 2 ms, and at rest before (the reference has no value before 0 to compare with).
  const auto b =
      sample(1'000'000, 1e-6, [](double t) { return std::sin(10 * std::max(t - 0.002, 0.0)); });
  const auto r = check_tube(a.curve(), b.curve(), {1e-9, 0, 0.005});
  EXPECT_TRUE(r.inside()) << r.max_distance;
  EXPECT_NEAR(r.max_difference, 0.02, 1e-3);
  EXPECT_FALSE(check_tube(a.curve(), b.curve(), {1e-9, 0, 0.001}).inside());
}

}  // namespace
}  // namespace dyson::cli::trace_compare
