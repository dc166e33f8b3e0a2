#include <gtest/gtest.h>

#include <string>

#include "tissueq/firmware_if/bus_load.hpp"

namespace fi = tissueq::firmware_if;

TEST(BusLoad, FourAxesAtOneMegabit) {
  // Per cycle: SYNC 55 bits + 8 PDOs of 6 bytes at 115 bits = 975 bits.
  EXPECT_EQ(fi::worst_case_frame_bits(0), 55u);
  EXPECT_EQ(fi::worst_case_frame_bits(8), 135u);
  const fi::BusLoad ok = fi::bus_load(4, 500.0, 1e6);
  EXPECT_EQ(ok.frames_per_cycle, 9u);
  EXPECT_EQ(ok.bits_per_cycle, 975u);
  EXPECT_NEAR(ok.load, 0.4875, 1e-12);
  EXPECT_TRUE(ok.fits);
  const fi::BusLoad bad = fi::bus_load(4, 1000.0, 1e6);
  EXPECT_NEAR(bad.load, 0.975, 1e-12);
  EXPECT_FALSE(bad.fits);
  EXPECT_NE(std::string(bad.message).find("97.5%"), std::string::npos) << bad.message;
  EXPECT_NE(std::string(bad.message).find("exceeds 70%"), std::string::npos) << bad.message;
}

TEST(BusLoad, EdgeOfTheBudgetAndInvalidInput) {
  // 1 axis at 1 Mbit/s: 285 bits per cycle; 70% allows 2456 Hz.
  EXPECT_TRUE(fi::bus_load(1, 2456.0, 1e6).fits);
  EXPECT_FALSE(fi::bus_load(1, 2457.0, 1e6).fits);
  EXPECT_FALSE(fi::bus_load(0, 500.0, 1e6).fits);
  EXPECT_FALSE(fi::bus_load(4, 0.0, 1e6).fits);
  EXPECT_FALSE(fi::bus_load(4, 500.0, -1.0).fits);
  EXPECT_NE(std::string(fi::bus_load(0, 500.0, 1e6).message).find("invalid"), std::string::npos);
}

// Any axis count up to the arm's maximum: 6 (two RCM instruments) at 2 ms is
// over budget on 1 Mbit/s, and min_period_us names the period that fits.
TEST(BusLoad, SixAndEightAxesAndTheShortestPeriodThatFits) {
  const fi::BusLoad six = fi::bus_load(6, 500.0, 1e6);
  EXPECT_EQ(six.frames_per_cycle, 13u);
  EXPECT_EQ(six.bits_per_cycle, 1435u);  // 55 + 12 * 115
  EXPECT_NEAR(six.load, 0.7175, 1e-12);
  EXPECT_FALSE(six.fits);
  EXPECT_EQ(fi::bus_load(8, 500.0, 1e6).bits_per_cycle, 1895u);
  for (int axes = 1; axes <= 8; ++axes) {
    for (double other : {0.0, 0.0065}) {
      const std::uint32_t p = fi::min_period_us(axes, 1e6, other);
      ASSERT_GT(p, 0u);
      EXPECT_LE(fi::bus_load(axes, 1e6 / p, 1e6).load + other, fi::kMaxBusLoad) << axes;
      EXPECT_GT(fi::bus_load(axes, 1e6 / (p - 1), 1e6).load + other, fi::kMaxBusLoad) << axes;
    }
  }
  EXPECT_EQ(fi::min_period_us(4, 1e6), 1393u);
  EXPECT_EQ(fi::min_period_us(6, 1e6), 2050u);
  EXPECT_EQ(fi::min_period_us(6, 1e6, 65.0 / 10000.0), 2070u);  // + the 10 ms master heartbeat
  EXPECT_EQ(fi::min_period_us(8, 1e6, 65.0 / 10000.0), 2733u);
  EXPECT_EQ(fi::min_period_us(6, 500e3), 4100u);
  EXPECT_EQ(fi::min_period_us(0, 1e6), 0u);
  EXPECT_EQ(fi::min_period_us(4, 1e6, 0.7), 0u);
}
