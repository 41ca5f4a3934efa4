#include "runtime/fox/trace_table.hpp"

#include <gtest/gtest.h>
#include <cmath>
#include <cstdint>
#include <vector>

namespace dyson::runtime::fox {
namespace {

// A trace caught up lazily equals its weight trained step by step with the freely decaying
// eligibility (sum of dt r_m xi_m), before and after the accumulators' base moves, both profiles.
TEST(FoxTraceTable, CatchUpEqualsStepByStepTraining) {
  for (const auto profile : {EligibilityProfile::second_order, EligibilityProfile::first_order}) {
    const double dt = 0.001;
    const EligibilityFilter filter(profile, 0.2, dt);  // rebase period: 1842 steps
    FoxTraceTable table(filter, dt, 8);
    std::vector<double> weights(8, 0.0), eager(8, 0.0);
    std::vector<double> slot_xi(2, 0.0), slot_stage(2, 0.0);
    std::vector<std::int32_t> slot_trace(2, -1);
    const std::int32_t t = table.add(3, 0);
    EligibilityState e{profile == EligibilityProfile::second_order ? 0.7 : 0.0, 0.4};
    table.release(t, e);
    int rebases = 0;
    for (int m = 0; m < 2000; ++m) {
      const double r = std::sin(0.01 * m) + 0.5;
      eager[3] += dt * r * e.xi;
      filter.advance(e, 0.0);
      if (table.end_step(r)) {
        EXPECT_EQ(
            table.rebase(weights.data(), {slot_xi.data(), slot_stage.data(), slot_trace.data()}),
            0);
        ++rebases;
      }
    }
    ASSERT_EQ(table.size(), 1u);
    FoxTraceTable::Trace& trace = table[table.find(3)];
    table.catch_up(trace, weights.data());
    EXPECT_GT(rebases, 0);
    EXPECT_NEAR(weights[3], eager[3], 1e-12 * std::abs(eager[3]));
    EXPECT_NEAR(trace.state.xi, e.xi, 1e-12 * std::abs(e.xi) + 1e-300);
    EXPECT_NEAR(trace.state.stage, e.stage, 1e-12 * std::abs(e.stage) + 1e-300);
  }
}

// Every added trace is found at its position while the index grows; other weights have none.
TEST(FoxTraceTable, FindsEveryAddedTrace) {
  const EligibilityFilter filter(EligibilityProfile::second_order, 0.4, 0.001);
  FoxTraceTable table(filter, 0.001, 5000);
  for (std::uint32_t w = 0; w < 5000; w += 2) {
    EXPECT_EQ(table.add(w, -1), static_cast<std::int32_t>(w / 2));
  }
  for (std::uint32_t w = 0; w < 5000; ++w) {
    EXPECT_EQ(table.find(w), w % 2 == 0 ? static_cast<std::int32_t>(w / 2) : -1) << w;
  }
}

// A rebase drops traces below the threshold, also from the slot that holds one, and tells the
// slots where the kept traces moved.
TEST(FoxTraceTable, RebaseDropsNegligibleTraces) {
  const EligibilityFilter filter(EligibilityProfile::second_order, 0.4, 0.001);
  FoxTraceTable table(filter, 0.001, 8);
  std::vector<double> weights(8, 0.0);
  std::vector<double> slot_xi{1e-9, 0.5}, slot_stage{1e-9, 0.2};
  std::vector<std::int32_t> slot_trace{table.add(5, 0), -1};
  table.add(6, -1);  // never driven: state 0, dropped
  slot_trace[1] = table.add(7, 1);
  EXPECT_EQ(table.rebase(weights.data(), {slot_xi.data(), slot_stage.data(), slot_trace.data()}),
            1);
  EXPECT_EQ(table.size(), 1u);
  EXPECT_EQ(slot_trace[0], -1);
  EXPECT_EQ(slot_xi[0], 0.0);
  EXPECT_EQ(slot_trace[1], 0);
  EXPECT_EQ(table.find(7), 0);
  EXPECT_EQ(table.find(5), -1);
  EXPECT_EQ(table.find(6), -1);
}

}  // namespace
}  // namespace dyson::runtime::fox
