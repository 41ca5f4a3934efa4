// runtime/dnd_math.hpp's angle functions: wrap against a reduction computed another way, at its
// edges, far out, near zero and at NaN; deg and rad against exact values and each other.
#include "runtime/dnd_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace {

using dyson::runtime::deg;
using dyson::runtime::rad;
using dyson::runtime::wrap;

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// wrap computed another way: fmod (exact) to (-2 pi, 2 pi), then one step of 2 pi into
// (-pi, pi], exact by Sterbenz's lemma (the operands are within a factor of two). Both this and
// wrap give x - 2 pi k exactly, and (-pi, pi] holds one such value, so they must agree bit for bit.
double reference_wrap(double x) {
  double r = std::fmod(x, kTwoPi);
  if (r > kPi) {
    r -= kTwoPi;
  } else if (r <= -kPi) {
    r += kTwoPi;
  }
  return r;
}

// Angles of every size: steps through the first turns, powers of ten up to 1e300, the doubles
// next to odd multiples of pi (where the result jumps), and random doubles of every exponent.
std::vector<double> angles() {
  std::vector<double> xs;
  for (int k = -2000; k <= 2000; ++k) xs.push_back(0.0123 * k);
  for (int e = -300; e <= 300; ++e) {
    xs.push_back(std::pow(10.0, e));
    xs.push_back(-std::pow(10.0, e));
  }
  for (int k = -1001; k <= 1001; k += 2) {
    const double odd = k * kPi;
    for (double x : {odd, std::nextafter(odd, -INFINITY), std::nextafter(odd, INFINITY)}) {
      xs.push_back(x);
    }
  }
  std::mt19937_64 random(20261222);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 20000; ++i) xs.push_back(std::ldexp(mantissa(random), exponent(random)));
  return xs;
}

// The edges of (-pi, pi]: pi stays, -pi becomes pi, and so do the odd multiples of pi that are
// doubles exactly (3 pi is); whole turns give zero, keeping the sign.
TEST(Wrap, IsPiAtTheEdges) {
  EXPECT_EQ(wrap(kPi), kPi);
  EXPECT_EQ(wrap(-kPi), kPi);
  ASSERT_EQ(3.0 * kPi - 2.0 * kPi, kPi);  // 3 pi is exact, so 3 pi - 2 pi is pi itself
  EXPECT_EQ(wrap(3.0 * kPi), kPi);
  EXPECT_EQ(wrap(-3.0 * kPi), kPi);
  EXPECT_EQ(wrap(kTwoPi), 0.0);
  EXPECT_EQ(wrap(-kTwoPi), 0.0);
  EXPECT_TRUE(std::signbit(wrap(-kTwoPi)));
  // The neighbours of pi fall on either side of the jump.
  EXPECT_EQ(wrap(std::nextafter(kPi, 0.0)), std::nextafter(kPi, 0.0));
  EXPECT_LT(wrap(std::nextafter(kPi, 4.0)), -kPi + 1e-15);
  EXPECT_EQ(wrap(std::nextafter(-kPi, 0.0)), std::nextafter(-kPi, 0.0));
  EXPECT_GT(wrap(std::nextafter(-kPi, -4.0)), kPi - 1e-15);
}

// For every size of angle the result lies in (-pi, pi], equals the reduction done another way
// exactly, and wrapping again changes nothing.
TEST(Wrap, LiesInTheHalfOpenIntervalAndIsExact) {
  for (double x : angles()) {
    const double w = wrap(x);
    ASSERT_GT(w, -kPi) << x;
    ASSERT_LE(w, kPi) << x;
    ASSERT_EQ(w, reference_wrap(x)) << x;
    ASSERT_EQ(wrap(w), w) << x;
  }
}

// The period of twice the double pi is the true 2 pi to within 2.4e-16 a turn, so the wrapped
// angle points where x does (std::sin and std::cos reduce by the true pi) to within an ulp of x,
// the uncertainty x carries anyway (plus sin's and cos's own rounding).
TEST(Wrap, PointsWhereTheAngleDoesToWithinAnUlp) {
  for (double x : angles()) {
    if (std::fabs(x) > 1e15) continue;  // beyond, an ulp of x is a turn or more
    const double tolerance = std::nextafter(std::fabs(x), INFINITY) - std::fabs(x) + 4e-16;
    ASSERT_NEAR(std::sin(wrap(x)), std::sin(x), tolerance) << x;
    ASSERT_NEAR(std::cos(wrap(x)), std::cos(x), tolerance) << x;
  }
  // 1e9 is about 1.6e8 turns: the two periods differ there by 3.9e-8, a third of 1e9's ulp.
  const double far = 1e9, ulp = std::nextafter(far, INFINITY) - far;
  EXPECT_NEAR(std::sin(wrap(far)), std::sin(far), 0.5 * ulp);
  EXPECT_NEAR(std::cos(wrap(far)), std::cos(far), 0.5 * ulp);
}

// Tiny angles, subnormal ones and both zeros come back unchanged.
TEST(Wrap, KeepsTinyAngles) {
  for (double x : {1e-300, -1e-300, std::numeric_limits<double>::denorm_min(),
                   -std::numeric_limits<double>::denorm_min(), 1e-17, 0.0, -0.0}) {
    EXPECT_EQ(wrap(x), x) << x;
    EXPECT_EQ(std::signbit(wrap(x)), std::signbit(x)) << x;
  }
}

// NaN stays NaN; an infinite angle has no direction, so it is NaN too.
TEST(Wrap, NaNAndInfinityGiveNaN) {
  EXPECT_TRUE(std::isnan(wrap(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(wrap(INFINITY)));
  EXPECT_TRUE(std::isnan(wrap(-INFINITY)));
}

// The angles people write come out exact.
TEST(DegreesAndRadians, ExactAtTheCommonAngles) {
  EXPECT_EQ(deg(kPi), 180.0);
  EXPECT_EQ(deg(-kPi), -180.0);
  EXPECT_EQ(deg(kPi / 2), 90.0);
  EXPECT_EQ(deg(kPi / 4), 45.0);
  EXPECT_EQ(deg(kTwoPi), 360.0);
  EXPECT_EQ(rad(180.0), kPi);
  EXPECT_EQ(rad(90.0), kPi / 2);
  EXPECT_EQ(rad(45.0), kPi / 4);
  EXPECT_EQ(rad(360.0), kTwoPi);
  EXPECT_EQ(rad(-180.0), -kPi);
  EXPECT_EQ(deg(0.0), 0.0);
  EXPECT_EQ(rad(0.0), 0.0);
}

// Each is the exact product to within an ulp (long double holds 180/pi better than double), and
// a round trip comes back within an ulp, at every size.
TEST(DegreesAndRadians, RoundTripWithinAnUlp) {
  const long double degrees_per_radian = 180.0L / std::numbers::pi_v<long double>;
  for (double x : angles()) {
    if (std::fabs(x) > 1e300) continue;  // deg would overflow
    const double ulp = std::nextafter(std::fabs(x), INFINITY) - std::fabs(x);
    const double d = deg(x);
    const double exact_d = static_cast<double>(x * degrees_per_radian);
    ASSERT_LE(std::fabs(d - exact_d), std::nextafter(std::fabs(d), INFINITY) - std::fabs(d)) << x;
    ASSERT_LE(std::fabs(rad(deg(x)) - x), ulp) << x;
    ASSERT_LE(std::fabs(deg(rad(x)) - x), ulp) << x;
  }
  EXPECT_TRUE(std::isnan(deg(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(rad(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
