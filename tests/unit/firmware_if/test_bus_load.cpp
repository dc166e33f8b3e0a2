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
