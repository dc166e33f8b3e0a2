// Schedules at chosen points, and the PRNG against an independent implementation.
#include <gtest/gtest.h>

#include "tissueq/learning/rng.hpp"
#include "tissueq/learning/schedules.hpp"

using namespace tissueq::learning;

TEST(Epsilon, PaperFormulaAtChosenPoints) {
  const EpsilonSchedule e{10, 200, 0.1};
  EXPECT_DOUBLE_EQ(e.at({0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(e.at({0, 100}), 0.95);
  EXPECT_DOUBLE_EQ(e.at({2, 100}), 0.75);  // 1 - 500 / 2000
  EXPECT_DOUBLE_EQ(e.at({8, 100}), 0.15);
  EXPECT_DOUBLE_EQ(e.at({9, 0}), 0.1);    // 1 - 1800 / 2000 = 0.1
  EXPECT_DOUBLE_EQ(e.at({9, 199}), 0.1);  // floored
  EXPECT_TRUE(e.valid());
  EXPECT_FALSE((EpsilonSchedule{0, 200, 0.1}.valid()));
}

TEST(LearningRate, PaperFormIsKOverKPlusN) {
  const LearningRateSchedule lr = LearningRateSchedule::paper(1000.0, 200);
  EXPECT_DOUBLE_EQ(lr.at({0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(lr.at({2, 100}), 1000.0 / 1500.0);
  EXPECT_DOUBLE_EQ(lr.at({9, 199}), 1000.0 / 2999.0);
}

TEST(LearningRate, CyclicalTriangleUnderTheDecayingBound) {
  LearningRateSchedule lr;  // defaults: K 3000, gain 0.7, cycle 200, low 0.5
  lr.k = 3000;
  lr.gain = 0.7;
  lr.cycle_actions = 200;
  lr.low_ratio = 0.5;
  EXPECT_DOUBLE_EQ(lr.at({0, 0}), 0.35);                            // cycle start: low
  EXPECT_DOUBLE_EQ(lr.at({0, 50}), 0.7 * 3000.0 / 3050.0 * 0.75);   // rising
  EXPECT_DOUBLE_EQ(lr.at({0, 100}), 0.7 * 3000.0 / 3100.0);         // mid-cycle: upper
  EXPECT_DOUBLE_EQ(lr.at({0, 150}), 0.7 * 3000.0 / 3150.0 * 0.75);  // falling
  EXPECT_DOUBLE_EQ(lr.at({2, 100}), 0.6);                           // 0.7 * 3000 / 3500
  EXPECT_DOUBLE_EQ(lr.at({3, 0}), 0.5 * 0.7 * 3000.0 / 3600.0);     // next cycle: low again
  // A cycle that is not an episode long: 100 actions, peak at 50.
  lr.cycle_actions = 100;
  EXPECT_DOUBLE_EQ(lr.at({1, 50}), 0.7 * 3000.0 / 3250.0);  // n = 250: mid-cycle
  EXPECT_DOUBLE_EQ(lr.at({1, 0}), 0.7 * 3000.0 / 3200.0 * 0.5);
  // Not cyclical: the envelope itself.
  lr.cycle_actions = 0;
  EXPECT_DOUBLE_EQ(lr.at({0, 0}), 0.7);
  EXPECT_FALSE((LearningRateSchedule{200, -1.0, 0.7, 200, 0.5}.valid()));
  EXPECT_FALSE((LearningRateSchedule{200, 1000.0, 0.7, 200, 1.5}.valid()));
}

TEST(Rng, MatchesAnIndependentXoshiro256StarStar) {
  // Reference values from a separate Python implementation of SplitMix64 seeding
  // + xoshiro256** (Vigna's reference code transcribed).
  Rng r0(0);
  EXPECT_EQ(r0.next(), 0x99ec5f36cb75f2b4ULL);
  EXPECT_EQ(r0.next(), 0xbf6e1f784956452aULL);
  EXPECT_EQ(r0.next(), 0x1a5f849d4933e6e0ULL);
  Rng r42(42);
  EXPECT_EQ(r42.next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(r42.next(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(r42.next(), 0xae17533239e499a1ULL);
  Rng r7(7);
  EXPECT_DOUBLE_EQ(r7.uniform(), 0.7005764821796896);
  EXPECT_EQ(r7.below(25), 6);
}

TEST(Rng, UniformAndBelowStayInRangeAndCoverIt) {
  Rng r(123);
  int counts[25] = {};
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const int k = r.below(25);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 25);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 4000, 300);  // ~5 sigma
  EXPECT_EQ(r.below(0), 0);
  Rng a(5), b(5);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
}
