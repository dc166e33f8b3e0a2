#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tissueq/hal_can/axis_config.hpp"

namespace rt = tissueq::rt;
using tissueq::hal_can::AxisConfig;
using tissueq::hal_can::CanArmConfig;
using tissueq::rt::Reason;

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

TEST(AxisConfig, MasterHeartbeatFieldsAreChecked) {
  CanArmConfig c;  // defaults: node 0x7F, 10 ms, consumer = heartbeat_timeout_us, 2 ms cycle
  EXPECT_EQ(c.master_node, 0x7F);
  EXPECT_EQ(c.master_heartbeat_ms, 10);
  EXPECT_EQ(c.master_heartbeat_timeout_ms, 0);
  EXPECT_EQ(tissueq::hal_can::consumer_time_ms(c), 60);  // 60000 us
  EXPECT_TRUE(tissueq::hal_can::validate(c));
  CanArmConfig e = c;
  e.heartbeat_timeout_us = 500001;  // rounded up
  EXPECT_EQ(tissueq::hal_can::consumer_time_ms(e), 501);
  e.heartbeat_timeout_us = 100000000;  // 100 s: at most 65535 ms
  EXPECT_EQ(tissueq::hal_can::consumer_time_ms(e), 65535);
  e.master_heartbeat_timeout_ms = 50;  // explicit wins
  EXPECT_EQ(tissueq::hal_can::consumer_time_ms(e), 50);
  auto bad = [](CanArmConfig x) {
    return tissueq::hal_can::validate(x).reason == Reason::kInvalidArgument;
  };
  CanArmConfig d = c;
  d.master_node = 0;
  EXPECT_TRUE(bad(d));
  d.master_node = 128;
  EXPECT_TRUE(bad(d));
  d.master_node = 3;  // a drive's node: its heartbeat id would collide
  EXPECT_TRUE(bad(d));
  d = c;
  d.master_heartbeat_timeout_ms = 12;  // 12 ms == 10 ms + one 2 ms cycle: no margin
  EXPECT_TRUE(bad(d));
  d.master_heartbeat_timeout_ms = 13;
  EXPECT_TRUE(tissueq::hal_can::validate(d));
  d = c;
  d.master_heartbeat_ms = 0;  // off: node and consumer time are not used
  d.master_node = 0;
  d.master_heartbeat_timeout_ms = 0;
  EXPECT_TRUE(tissueq::hal_can::validate(d));
  // The heartbeat's frames count in the bus-load budget: at 250 kbit/s an 8 ms
  // cycle is 975 bits x 125 Hz = 48.75 %; a 20 ms master heartbeat adds 65 bits
  // x 50 Hz = 1.3 %, a 1 ms one 26 % (74.75 % in all, over 70 %).
  d = c;
  d.bitrate = 250000.0;
  d.period_us = 8000;
  d.master_heartbeat_ms = 20;
  d.master_heartbeat_timeout_ms = 100;
  EXPECT_TRUE(tissueq::hal_can::validate(d));
  d.master_heartbeat_ms = 1;
  d.master_heartbeat_timeout_ms = 10;
  EXPECT_TRUE(bad(d));
}
