#include "runtime/output/number_text.hpp"

#include <gtest/gtest.h>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace dyson::runtime::output {
namespace {

// Formatting then parsing gives back the same bits, for awkward values included.
TEST(NumberText, FormatParseRoundTripsBitExactly) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           -0.0,
                           1e-3,
                           5e-324,
                           2.2250738585072014e-308,
                           std::numeric_limits<double>::max(),
                           -123456.789e100,
                           M_PI};
  for (double value : values) {
    const auto parsed = parse_finite_double(format_double(value));
    ASSERT_TRUE(parsed.has_value()) << format_double(value);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*parsed), std::bit_cast<std::uint64_t>(value));
  }
}

// Only a whole finite number parses; a leading '+' is accepted.
TEST(NumberText, ParsesOnlyWholeFiniteNumbers) {
  EXPECT_EQ(parse_finite_double("+4"), 4.0);
  EXPECT_EQ(parse_finite_double("-2.5e-3"), -2.5e-3);
  for (const char* bad :
       {"", "+", "1x", " 1", "1 ", "abc", "nan", "inf", "-inf", "1e999", "0x10"}) {
    EXPECT_FALSE(parse_finite_double(bad).has_value()) << bad;
  }
}

}  // namespace
}  // namespace dyson::runtime::output
