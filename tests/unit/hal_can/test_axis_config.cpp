#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tissueq/hal_can/axis_config.hpp"

using tissueq::hal::Reason;
using tissueq::hal_can::AxisConfig;
using tissueq::hal_can::CanArmConfig;

TEST(AxisConfig, CountsFollowScaleSignAndOffset) {
  AxisConfig a{5, 2.0e5, -1, 1000, -0.01, 0.02};
  std::int32_t c = 0;
  ASSERT_TRUE(tissueq::hal_can::to_counts(a, 0.005, c));
  EXPECT_EQ(c, 1000 - 1000);  // 0.005 m x 2e5 = 1000 counts, negated, + offset
  ASSERT_TRUE(tissueq::hal_can::to_counts(a, -0.01, c));
  EXPECT_EQ(c, 3000);
  EXPECT_DOUBLE_EQ(tissueq::hal_can::to_metres(a, 3000), -0.01);
  EXPECT_DOUBLE_EQ(tissueq::hal_can::to_metres(a, 0), 0.005);
  std::int32_t lo = 0, hi = 0;
  tissueq::hal_can::limit_counts(a, lo, hi);
  EXPECT_EQ(lo, 1000 - 4000);  // max_m = 0.02 -> -4000 + 1000
  EXPECT_EQ(hi, 3000);
}

TEST(AxisConfig, RefusesOutOfTravelAndNonFinite) {
  AxisConfig a{1, 1.0e6, 1, 0, -0.05, 0.05};
  std::int32_t c = 77;
  EXPECT_EQ(tissueq::hal_can::to_counts(a, 0.0500001, c).reason, Reason::kOutOfRange);
  EXPECT_EQ(tissueq::hal_can::to_counts(a, std::nan(""), c).reason, Reason::kInvalidArgument);
  EXPECT_EQ(c, 77);
}

TEST(AxisConfig, ValidateNamesBadConfigurations) {
  CanArmConfig c;
  EXPECT_TRUE(tissueq::hal_can::validate(c));
  auto bad = [](CanArmConfig x) {
    return tissueq::hal_can::validate(x).reason == Reason::kInvalidArgument;
  };
  CanArmConfig d = c;
  d.axes[3].node = 1;  // repeated
  EXPECT_TRUE(bad(d));
  d = c;
  d.axes[0].node = 0;
  EXPECT_TRUE(bad(d));
  d = c;
  d.axes[1].sign = 0;
  EXPECT_TRUE(bad(d));
  d = c;
  d.axes[2].min_m = d.axes[2].max_m;
  EXPECT_TRUE(bad(d));
  d = c;
  d.axes[2].counts_per_m = 1e12;  // 0.05 m -> 5e10 counts: beyond int32
  EXPECT_TRUE(bad(d));
  d = c;
  d.heartbeat_timeout_us = 20000;  // not longer than the 20 ms heartbeat period
  EXPECT_TRUE(bad(d));
  d = c;
  d.period_us = 0;
  EXPECT_TRUE(bad(d));
  d = c;
  d.period_us = 1000;  // 975 bits per 1 ms cycle: 97.5 % of 1 Mbit/s
  EXPECT_TRUE(bad(d));
  d.bitrate = 2.0e6;  // 48.75 %
  EXPECT_TRUE(tissueq::hal_can::validate(d));
}
