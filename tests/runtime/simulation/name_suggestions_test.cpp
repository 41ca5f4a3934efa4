#include "runtime/simulation/name_suggestions.hpp"

#include <gtest/gtest.h>
#include <string_view>
#include <vector>

namespace dyson::runtime::simulation {
namespace {

// The distance is a metric on these words: zero only for equal words, and symmetric.
TEST(EditDistance, IsZeroOnlyForEqualWordsAndSymmetric) {
  const std::vector<std::string_view> words = {"", "gain", "gian", "gains", "offset", "pid.gain"};
  for (std::string_view a : words) {
    for (std::string_view b : words) {
      EXPECT_EQ(edit_distance(a, b), edit_distance(b, a)) << a << " " << b;
      EXPECT_EQ(edit_distance(a, b) == 0, a == b) << a << " " << b;
    }
  }
}

// An adjacent transposition, an insertion, a deletion and a substitution each cost one.
TEST(EditDistance, SingleEditsCostOne) {
  EXPECT_EQ(edit_distance("gian", "gain"), 1u);
  EXPECT_EQ(edit_distance("gain", "gains"), 1u);
  EXPECT_EQ(edit_distance("gain", "gin"), 1u);
  EXPECT_EQ(edit_distance("gain", "rain"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
}

// The nearest names are suggested; a bare name finds its qualified form; far names are not.
TEST(DidYouMean, SuggestsNearestAndQualifiedNames) {
  const std::vector<std::string_view> known = {"gain", "offset", "pid.kp"};
  EXPECT_EQ(did_you_mean("gian", known), "; did you mean 'gain'?");
  EXPECT_EQ(did_you_mean("kp", known), "; did you mean 'pid.kp'?");
  EXPECT_EQ(did_you_mean("offest", known), "; did you mean 'offset'?");
  EXPECT_EQ(did_you_mean("kpp", known), "; did you mean 'pid.kp'?");
  EXPECT_EQ(did_you_mean("velocity", known), "");
  const std::vector<std::string_view> two = {"a.x", "b.x"};
  EXPECT_EQ(did_you_mean("x", two), "; did you mean 'a.x' or 'b.x'?");
}

}  // namespace
}  // namespace dyson::runtime::simulation
