#include "runtime/fox/slots.hpp"

#include <gtest/gtest.h>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace dyson::runtime::fox {
namespace {

// A unit's slots, with random state and multiplicities 0, 1 and 2.
struct SlotArrays {
  std::vector<double> weight, xi, stage, multiplicity;
  explicit SlotArrays(std::size_t n, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      const int m = static_cast<int>(rng() % 3);
      multiplicity.push_back(m);
      weight.push_back(m == 0 ? 0.0 : value(rng));
      xi.push_back(m == 0 ? 0.0 : value(rng));
      stage.push_back(m == 0 ? 0.0 : value(rng));
    }
  }
  Slots slots() {
    return {weight.data(), xi.data(), stage.data(), multiplicity.data(), weight.size()};
  }
  bool operator==(const SlotArrays& other) const {
    auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
      return std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
    };
    return same(weight, other.weight) && same(xi, other.xi) && same(stage, other.stage);
  }
};

// The loop this CPU runs gives the portable loop's results bit for bit, in every case and for
// slot counts that are and are not a multiple of four, over many steps.
TEST(FoxSlots, EveryKernelGivesThePortableResultsBitForBit) {
  const SlotFilter filter = {0.001, 0.9975, 0.0024937, 3.1e-6, 0.0025};
  for (std::size_t n : {2u, 4u, 6u, 20u, 22u}) {
    for (int which = 0; which < 8; ++which) {
      const SlotCase slot_case = {(which & 1) != 0, (which & 2) != 0, (which & 4) != 0};
      SlotArrays portable(n, static_cast<std::uint32_t>(n * 8 + which)), chosen = portable;
      for (int step = 0; step < 200; ++step) {
        const double shrink = 1e-3 * step, rate = 0.01 - 1e-4 * step, drive = 1.0 + step % 3;
        const double a =
            train_slots_portable(portable.slots(), filter, shrink, rate, drive, slot_case);
        const double b = slot_kernel()(chosen.slots(), filter, shrink, rate, drive, slot_case);
        ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << n << " slots, case " << which;
        ASSERT_TRUE(portable == chosen) << n << " slots, case " << which << ", step " << step;
      }
    }
  }
#if defined(DYSON_FOX_AVX2)
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2 here: only the portable loop ran";
#endif
}

}  // namespace
}  // namespace dyson::runtime::fox
