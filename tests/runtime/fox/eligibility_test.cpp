#include "runtime/fox/eligibility.hpp"

#include <gtest/gtest.h>
#include <cmath>

namespace dyson::runtime::fox {
namespace {

// The second-order profile's impulse response (a unit-area pulse of one step) peaks at t_max
// (within 1.5 steps: the pulse's centre is half a step late), has unit area, and matches (t /
// t_max^2) exp(-t / t_max) to O(dt).
TEST(EligibilityFilter, SecondOrderImpulsePeaksAtTmaxWithUnitArea) {
  for (double t_max : {0.05, 0.4, 1.0}) {
    const double dt = 0.001;
    const EligibilityFilter filter(EligibilityProfile::second_order, t_max, dt);
    EligibilityState e;
    filter.advance(e, 1.0 / dt);
    double area = 0.0, peak = 0.0, peak_time = 0.0, max_error = 0.0;
    for (int k = 1; k * dt < 40 * t_max; ++k) {
      const double t = k * dt;
      area += e.xi * dt;
      if (e.xi > peak) peak = e.xi, peak_time = t;
      max_error = std::max(max_error, std::abs(e.xi - t / (t_max * t_max) * std::exp(-t / t_max)));
      filter.advance(e, 0.0);
    }
    EXPECT_NEAR(peak_time, t_max, 1.5 * dt) << "t_max = " << t_max;
    EXPECT_NEAR(area, 1.0, 1e-9) << "t_max = " << t_max;
    EXPECT_LT(max_error, dt / (t_max * t_max)) << "t_max = " << t_max;
  }
}

// The first-order profile decays by e per time constant from a unit-area pulse, area 1.
TEST(EligibilityFilter, FirstOrderDecaysWithItsTimeConstant) {
  const double tau = 0.2, dt = 0.001;
  const EligibilityFilter filter(EligibilityProfile::first_order, tau, dt);
  EligibilityState e;
  filter.advance(e, 1.0 / dt);
  const double xi0 = e.xi;
  double area = 0.0;
  for (int k = 0; k < 200; ++k) area += e.xi * dt, filter.advance(e, 0.0);
  EXPECT_NEAR(e.xi / xi0, std::exp(-1.0), 1e-12);  // 200 steps = tau
  for (int k = 200; k * dt < 40 * tau; ++k) area += e.xi * dt, filter.advance(e, 0.0);
  EXPECT_NEAR(area, 1.0, 1e-9);
  EXPECT_NEAR(xi0, 1.0 / tau, 1.0 / tau * dt / tau);  // starts at 1 / tau, to O(dt)
}

// The closed-form free decay over n steps equals n single steps.
TEST(EligibilityFilter, ClosedFormDecayEqualsStepping) {
  const EligibilityFilter filter(EligibilityProfile::second_order, 0.3, 0.001);
  EligibilityState stepped, closed;
  for (int k = 0; k < 50; ++k) filter.advance(stepped, 1.0), filter.advance(closed, 1.0);
  for (int k = 0; k < 700; ++k) filter.advance(stepped, 0.0);
  filter.decay(closed, 700, std::pow(filter.c(), 700));
  EXPECT_NEAR(closed.xi, stepped.xi, 1e-14);
  EXPECT_NEAR(closed.stage, stepped.stage, 1e-14);
}

}  // namespace
}  // namespace dyson::runtime::fox
