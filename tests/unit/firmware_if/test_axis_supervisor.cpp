#include <gtest/gtest.h>

#include "tissueq/firmware_if/axis_supervisor.hpp"

namespace fi = tissueq::firmware_if;
using fi::AxisHealth;
using fi::CanFrame;

namespace {
CanFrame tpdo(std::uint8_t node, std::uint16_t sw, std::int32_t pos) {
  CanFrame f;
  EXPECT_EQ(fi::encode_tpdo1({node, sw, pos}, f), fi::Result::kOk);
  return f;
}
CanFrame heartbeat(std::uint8_t node) {
  CanFrame f;
  EXPECT_EQ(fi::encode_heartbeat({node, fi::NmtState::kOperational}, f), fi::Result::kOk);
  return f;
}
}  // namespace

TEST(AxisSupervisor, FeedbackAndMissedCycles) {
  fi::AxisSupervisor s;
  s.configure(2, 100000, 1);
  s.on_frame(heartbeat(2), 0);
  s.on_frame(tpdo(2, 0x1637, 42), 0);
  s.on_frame(tpdo(3, 0x0008, 7), 0);  // another node: ignored
  EXPECT_EQ(s.end_cycle(1000), AxisHealth::kOk);
  EXPECT_EQ(s.feedback().position_actual, 42);
  EXPECT_EQ(s.state(), fi::DriveState::kOperationEnabled);
  EXPECT_EQ(s.end_cycle(2000), AxisHealth::kOk);  // one miss tolerated
  EXPECT_EQ(s.missed_in_a_row(), 1u);
  EXPECT_EQ(s.end_cycle(3000), AxisHealth::kMissingFeedback);
  CanFrame bad = tpdo(2, 0x1637, 43);
  bad.len = 3;
  s.on_frame(bad, 3500);
  EXPECT_EQ(s.end_cycle(4000), AxisHealth::kMissingFeedback);  // malformed is no feedback
  EXPECT_EQ(s.malformed(), 1u);
  s.on_frame(tpdo(2, 0x1637, 44), 4500);
  EXPECT_EQ(s.end_cycle(5000), AxisHealth::kOk);
}

TEST(AxisSupervisor, HeartbeatEmcyAndFault) {
  fi::AxisSupervisor s;
  s.configure(1, 50000, 5);
  s.on_frame(heartbeat(1), 0);
  s.on_frame(tpdo(1, 0x1637, 0), 0);
  EXPECT_EQ(s.end_cycle(40000), AxisHealth::kOk);
  EXPECT_EQ(s.end_cycle(60000), AxisHealth::kHeartbeatLost);
  s.on_frame(heartbeat(1), 61000);
  s.on_frame(tpdo(1, 0x1637, 0), 61000);
  EXPECT_EQ(s.end_cycle(62000), AxisHealth::kOk);
  CanFrame e;
  fi::Emcy em;
  em.node = 1;
  em.code = fi::emcy_code::kFollowingError;
  ASSERT_EQ(fi::encode_emcy(em, e), fi::Result::kOk);
  s.on_frame(e, 62500);
  s.on_frame(tpdo(1, 0x2218, 0), 62500);  // fault + following error bits
  EXPECT_EQ(s.end_cycle(63000), AxisHealth::kEmcy);
  EXPECT_EQ(s.emcy_code(), 0x8611);
  em.code = 0;  // "error reset" does not clear the latch
  ASSERT_EQ(fi::encode_emcy(em, e), fi::Result::kOk);
  s.on_frame(e, 63500);
  s.on_frame(heartbeat(1), 63500);
  s.on_frame(tpdo(1, 0x2218, 0), 63500);
  EXPECT_EQ(s.end_cycle(64000), AxisHealth::kEmcy);
  s.clear();
  s.on_frame(tpdo(1, 0x2218, 0), 64500);
  EXPECT_EQ(s.end_cycle(65000), AxisHealth::kDriveFault);
  s.on_frame(tpdo(1, 0x0250, 0), 65500);
  EXPECT_EQ(s.end_cycle(66000), AxisHealth::kOk);
  EXPECT_STREQ(fi::to_string(AxisHealth::kHeartbeatLost), "heartbeat_lost");
}
