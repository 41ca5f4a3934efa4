#include "runtime/fox/cmac.hpp"

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <vector>

namespace dyson::runtime::fox {
namespace {

std::set<std::uint32_t> addressed(const CmacAddressing& cmac, const std::vector<double>& y) {
  std::vector<int> q(y.size());
  for (std::size_t j = 0; j < y.size(); ++j) q[j] = cmac.quantise(j, y[j]);
  std::vector<std::uint32_t> indices(cmac.num_association_units());
  cmac.weight_indices(q.data(), indices.data());
  return {indices.begin(), indices.end()};
}

// Chapter 3's worked example: n_a = 5, 15 steps on [0, 1], y = (0.43, 0.23) -> q = (6, 3), and
// the displacements (3,1,4,2,0), (2,3,4,0,1) give the cells (1,1), (1,1), (2,1), (1,0), (1,0).
TEST(CmacAddressing, ReproducesTheChapter3WorkedExample) {
  const CmacAddressing cmac({{0.0, 1.0, 15}, {0.0, 1.0, 15}}, 5, 1000, 1,
                            {{3, 1, 4, 2, 0}, {2, 3, 4, 0, 1}});
  const int q[2] = {cmac.quantise(0, 0.43), cmac.quantise(1, 0.23)};
  EXPECT_EQ(q[0], 6);
  EXPECT_EQ(q[1], 3);
  const int expected[5][2] = {{1, 1}, {1, 1}, {2, 1}, {1, 0}, {1, 0}};
  for (int i = 0; i < 5; ++i) {
    int p[2];
    cmac.cell(i, q, p);
    EXPECT_EQ(p[0], expected[i][0]) << "association unit " << i + 1;
    EXPECT_EQ(p[1], expected[i][1]) << "association unit " << i + 1;
  }
}

// Inputs are clipped to their range, and the top of the range falls in the last step.
TEST(CmacAddressing, QuantisationClipsToTheRange) {
  const CmacAddressing cmac({{-2.0, 2.0, 80}}, 20, 1000, 1);
  EXPECT_EQ(cmac.quantise(0, -5.0), 0);
  EXPECT_EQ(cmac.quantise(0, -2.0), 0);
  EXPECT_EQ(cmac.quantise(0, 2.0), 79);
  EXPECT_EQ(cmac.quantise(0, 7.0), 79);
  EXPECT_EQ(cmac.quantise(0, 0.0), 40);
}

// quantise() multiplies by the reciprocal of the range where that gives the division's floor
// exactly: it equals the definition's floor(res (y - min) / (max - min)) at and around every
// step boundary (a few ulps either side), at the ends, outside the range and for awkward ranges.
TEST(CmacAddressing, QuantisationEqualsTheDivisionAtEveryBoundary) {
  const std::vector<FoxInput> inputs = {
      {-1.0, 1.0, 120},    {0.0, 1.0, 80},   {-0.3, 0.7, 200},
      {0.1, 0.2, 3},       {-3.7, 11.3, 97}, {1e-300, 2e-300, 50},
      {-1e300, 1e300, 64}, {0.0, 1.0, 1},    {-5e-324, 5e-324, 7}};
  const CmacAddressing cmac(inputs, 5, 1000, 1);
  auto by_division = [](const FoxInput& in, double y) {
    const double r = in.resolution * (y - in.min) / (in.max - in.min);
    if (!(r >= 0.0)) return 0;
    if (r >= in.resolution) return in.resolution - 1;
    return static_cast<int>(r);
  };
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    const FoxInput& in = inputs[j];
    const double range = in.max - in.min;
    for (int k = -1; k <= in.resolution + 1; ++k) {
      double y = in.min + k * (range / in.resolution);
      for (int n = 0; n < 8; ++n) y = std::nextafter(y, -1e308);
      for (int n = 0; n < 17; ++n, y = std::nextafter(y, 1e308))
        ASSERT_EQ(cmac.quantise(j, y), by_division(in, y)) << "input " << j << ", y = " << y;
    }
    constexpr double inf = std::numeric_limits<double>::infinity();
    for (double y : {in.min, in.max, -inf, inf, std::nan(""), -0.0, 1e308, -1e308})
      EXPECT_EQ(cmac.quantise(j, y), by_division(in, y)) << "input " << j << ", y = " << y;
  }
}

// Drawn displacements are a permutation of 0..n_a-1 per input, and the seed fixes them.
TEST(CmacAddressing, DrawnDisplacementsArePermutations) {
  const CmacAddressing a({{0, 1, 100}, {0, 1, 100}, {0, 1, 100}}, 20, 1000, 7);
  const CmacAddressing b({{0, 1, 100}, {0, 1, 100}, {0, 1, 100}}, 20, 1000, 7);
  for (std::size_t j = 0; j < 3; ++j) {
    std::vector<int> d;
    for (int i = 0; i < 20; ++i) {
      d.push_back(a.displacement(i, j));
      EXPECT_EQ(a.displacement(i, j), b.displacement(i, j));
    }
    std::sort(d.begin(), d.end());
    for (int i = 0; i < 20; ++i) EXPECT_EQ(d[i], i);
  }
}

// Exactly n_a weights are active for any input (n_w large enough that hashing rarely collides).
TEST(CmacAddressing, AddressesNaWeights) {
  const CmacAddressing cmac({{0, 1, 200}, {-1, 1, 150}}, 20, 1000000, 3);
  for (double y0 : {0.0, 0.13, 0.5, 0.99, 1.0})
    for (double y1 : {-1.0, -0.3, 0.77}) EXPECT_EQ(addressed(cmac, {y0, y1}).size(), 20u);
}

// Local generalisation: one quantisation step apart, n_a - 1 weights are shared (exactly one
// association unit changes cell); n_a steps apart or more along every input, none are.
TEST(CmacAddressing, NearbyInputsShareWeightsAndFarOnesDoNot) {
  const CmacAddressing cmac({{0, 1, 200}, {0, 1, 200}}, 20, 1000000, 5);
  auto shared = [&](const std::vector<double>& a, const std::vector<double>& b) {
    const auto sa = addressed(cmac, a), sb = addressed(cmac, b);
    std::vector<std::uint32_t> common;
    std::set_intersection(sa.begin(), sa.end(), sb.begin(), sb.end(), std::back_inserter(common));
    return common.size();
  };
  const double step = 1.0 / 200;
  EXPECT_EQ(shared({0.3025, 0.5025}, {0.3025 + step, 0.5025}), 19u);
  EXPECT_EQ(shared({0.3025, 0.5025}, {0.3025 + 5 * step, 0.5025}), 15u);
  EXPECT_EQ(shared({0.3025, 0.5025}, {0.3025 + 20 * step, 0.5025 + 20 * step}), 0u);
  EXPECT_EQ(shared({0.1, 0.1}, {0.9, 0.8}), 0u);
}

// The documented addressing, written out plainly: floor() quantisation, splitmix64 draws for the
// permutations and the hash seed, the hash with `% n_w` (docs/fox.md, "Addressing").
struct ReferenceAddressing {
  std::vector<FoxInput> inputs;
  int na;
  std::uint64_t nw, hash_seed;
  std::vector<std::vector<int>> d;  // [j][i]

  ReferenceAddressing(std::vector<FoxInput> in, int n_a, std::uint64_t n_w, std::uint64_t seed)
      : inputs(std::move(in)), na(n_a), nw(n_w), d(inputs.size()) {
    std::uint64_t state = seed;
    auto next = [&] { return splitmix64_mix(state += 0x9e3779b97f4a7c15ULL); };
    for (auto& dj : d) {
      for (int i = 0; i < na; ++i) dj.push_back(i);
      for (int i = na - 1; i > 0; --i) std::swap(dj[i], dj[next() % (i + 1)]);
    }
    hash_seed = next();
  }
  int quantise(std::size_t j, double y) const {
    const FoxInput& in = inputs[j];
    const double r = std::floor(in.resolution * (y - in.min) / (in.max - in.min));
    if (!(r >= 0.0)) return 0;
    if (r >= in.resolution) return in.resolution - 1;
    return static_cast<int>(r);
  }
  std::uint64_t index(int i, const std::vector<int>& q) const {
    std::uint64_t h = splitmix64_mix(hash_seed ^ static_cast<std::uint64_t>(i));
    for (std::size_t j = 0; j < q.size(); ++j) {
      const int p = (q[j] + d[j][i]) / na;
      h = splitmix64_mix(h ^ (static_cast<std::uint64_t>(p) + 0x9e3779b97f4a7c15ULL * (j + 1)));
    }
    return h % nw;
  }
};

// The addressing (quantisation without floor(), the hash's remainder without a division) is
// the documented one exactly, for table sizes from 1 to 2^32 - 1 and inputs over, at the edges
// of and between the quantisation steps.
TEST(CmacAddressing, EqualsTheDocumentedAddressing) {
  const std::vector<FoxInput> inputs{{-1.0, 1.0, 120}, {0.0, 1.0, 80}, {-0.21, 0.21, 7}};
  for (std::uint64_t nw : {1ull, 2ull, 3ull, 1000ull, 100003ull, 1ull << 31, (1ull << 32) - 1}) {
    const CmacAddressing cmac(inputs, 20, nw, 11);
    const ReferenceAddressing reference(inputs, 20, nw, 11);
    std::uint64_t lcg = 5;
    for (int k = 0; k < 2000; ++k) {
      std::vector<int> q(inputs.size());
      for (std::size_t j = 0; j < inputs.size(); ++j) {
        lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
        const double u = static_cast<double>(lcg >> 11) / 9007199254740992.0;  // [0, 1)
        const FoxInput& in = inputs[j];
        // Uniform over 1.2 times the range, or exactly on a step boundary.
        const double y =
            k % 3 == 0 ? in.min + (in.max - in.min) * std::floor(u * in.resolution) / in.resolution
                       : in.min + (in.max - in.min) * (1.2 * u - 0.1);
        q[j] = cmac.quantise(j, y);
        ASSERT_EQ(q[j], reference.quantise(j, y)) << "input " << j << ", y = " << y;
      }
      std::vector<std::uint32_t> indices(20);
      cmac.weight_indices(q.data(), indices.data());
      for (int i = 0; i < 20; ++i) ASSERT_EQ(indices[i], reference.index(i, q)) << "n_w = " << nw;
    }
    EXPECT_EQ(cmac.quantise(0, std::nan("")), 0);
    EXPECT_EQ(cmac.quantise(0, -0.0 - 1.0), 0);
  }
}

// Injected displacements that are not permutations are refused.
TEST(CmacAddressing, RefusesBadDisplacements) {
  EXPECT_THROW(CmacAddressing({{0, 1, 15}}, 5, 100, 1, {{0, 1, 2, 2, 4}}), std::invalid_argument);
  EXPECT_THROW(CmacAddressing({{0, 1, 15}}, 5, 100, 1, {{0, 1, 2}}), std::invalid_argument);
  EXPECT_THROW(CmacAddressing({{1, 1, 15}}, 5, 100, 1), std::invalid_argument);
}

}  // namespace
}  // namespace dyson::runtime::fox
