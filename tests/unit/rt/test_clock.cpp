#include <gtest/gtest.h>

#include "tissueq/rt/clock.hpp"

namespace rt = tissueq::rt;
using tissueq::rt::MonotonicClock;
using tissueq::rt::SimClock;

TEST(SimClock, AdvancesOnlyWhenTold) {
  SimClock c;
  EXPECT_EQ(c.now_ns(), 0);
  c.advance(1'000'000);
  EXPECT_EQ(c.now_ns(), 1'000'000);
  EXPECT_TRUE(c.sleep_until(5'000'000).is_ok());
  EXPECT_EQ(c.now_ns(), 5'000'000);
  // Sleeping to a past instant returns at once and does not go back.
  EXPECT_TRUE(c.sleep_until(1).is_ok());
  EXPECT_EQ(c.now_ns(), 5'000'000);
}

TEST(MonotonicClock, SleepUntilReachesTheDeadline) {
  MonotonicClock c;
  const auto t0 = c.now_ns();
  const auto deadline = t0 + 2'000'000;
  ASSERT_TRUE(c.sleep_until(deadline).is_ok());
  EXPECT_GE(c.now_ns(), deadline);
  // A deadline in the past returns at once.
  EXPECT_TRUE(c.sleep_until(t0).is_ok());
}
