// simulation/time_events: where a fixed-step solver ends a step for a timer, and which timers it
// forces past their crossing at a step's end.
#include "runtime/simulation/time_events.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

using dyson::runtime::simulation::TimeEvents;
constexpr double kTol = TimeEvents::kTolerance;

// Crossing 0 is a state event (rate 0), 1 rises at rate 1 (a timer: g = t - entered - d),
// 2 falls at rate 2 (g = 2 (deadline - t)).
TimeEvents three_crossings() {
  TimeEvents events(3);
  events.rates()[0] = 0.0;
  events.rates()[1] = 1.0;
  events.rates()[2] = -2.0;
  return events;
}

// The earliest instant inside the step wins; a state event's g is not read as a time.
TEST(TimeEvents, TheEarliestInstantInsideTheStep) {
  TimeEvents events = three_crossings();
  const double g[] = {-1e-3, -0.004, 0.01};  // crossing 1 at 1.004, crossing 2 at 1.005
  ASSERT_TRUE(events.next(1.0, 1.01, g));
  EXPECT_DOUBLE_EQ(events.instant(), 1.004);
  EXPECT_EQ(events.directions()[0], 0);
  EXPECT_EQ(events.directions()[1], 1);
  EXPECT_EQ(events.directions()[2], 0);
  // From there, the falling one is next.
  const double later[] = {-1e-3, 0.0, 0.002};
  ASSERT_TRUE(events.next(1.004, 1.01, later));
  EXPECT_DOUBLE_EQ(events.instant(), 1.005);
  EXPECT_EQ(events.directions()[1], 0);  // it has just fired
  EXPECT_EQ(events.directions()[2], -1);
}

// Two timers within the tolerance of each other fire together.
TEST(TimeEvents, SimultaneousTimersFireTogether) {
  TimeEvents events = three_crossings();
  const double g[] = {0.0, -0.004, 0.008 + kTol / 4};
  ASSERT_TRUE(events.next(1.0, 1.01, g));
  EXPECT_EQ(events.directions()[1], 1);
  EXPECT_EQ(events.directions()[2], -1);
}

// None inside: a timer moving away, past the step, or at its end does not split it; one
// within the tolerance of the end is due there.
TEST(TimeEvents, TimersAtTheStepsEndAreDueThere) {
  TimeEvents events = three_crossings();
  const double away[] = {0.0, 0.5, -0.5};
  EXPECT_FALSE(events.next(1.0, 1.01, away));
  EXPECT_FALSE(events.due_at_end());
  const double past[] = {0.0, -0.02, 1.0};
  EXPECT_FALSE(events.next(1.0, 1.01, past));
  EXPECT_FALSE(events.due_at_end());
  // t - entered + 5e-10 >= d on a grid timer: its instant is half a nanosecond before t1.
  const double grid[] = {0.0, -0.01 + 5e-10, 1.0};
  EXPECT_FALSE(events.next(1.0, 1.01, grid));
  EXPECT_TRUE(events.due_at_end());
  // At t1 it has crossed as computed: nothing to force.
  const double crossed[] = {0.0, 5e-10, 1.0};
  EXPECT_FALSE(events.force_at_end(crossed));
  // Rounded a hair short (0.15 - 0.1 < 0.05): forced past its crossing.
  const double short_by_rounding[] = {0.0, -1.4e-17, 1.0};
  EXPECT_TRUE(events.force_at_end(short_by_rounding));
  EXPECT_EQ(events.directions()[1], 1);
  EXPECT_EQ(events.directions()[2], 0);
}

// A timer that has just fired (its instant within the tolerance of the step's start) is not
// found again, whatever the rounding of g there.
TEST(TimeEvents, AJustFiredTimerDoesNotFireAgain) {
  TimeEvents events = three_crossings();
  const double g[] = {0.0, -1e-17, 1.0};
  EXPECT_FALSE(events.next(1.0, 1.01, g));
  EXPECT_FALSE(events.due_at_end());
}

// A crossing whose rate is 0 for this step (a timer of a state the machine is not in) is no
// time event now, whatever its g.
TEST(TimeEvents, ARateOfZeroIsNoEventNow) {
  TimeEvents events = three_crossings();
  events.rates()[1] = 0.0;
  const double g[] = {-1e-3, -0.004, 1.0};
  EXPECT_FALSE(events.next(1.0, 1.01, g));
  EXPECT_FALSE(events.due_at_end());
  EXPECT_TRUE(TimeEvents().empty());
}

}  // namespace
