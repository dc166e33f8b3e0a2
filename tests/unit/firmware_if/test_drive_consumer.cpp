// The drive's heartbeat consumer (0x1016:1 = producer node << 16 | time ms), on
// simulated time: when it arms, exactly when it fires, what the drive does then
// (EMCY 0x8130, fault, the axis stopped), and what does not feed or fire it.
#include <gtest/gtest.h>

#include "loopback.hpp"
#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace fi = tissueq::firmware_if;
using fi::CanFrame;
using fi::Result;

namespace {

struct Consumer : ::testing::Test {
  fi::Drive drive{fi::DriveConfig{}};
  fi::test::Loopback bus;
  void SetUp() override {
    bus.drives = {&drive};
    fi::Outbox out;
    drive.power_on(0, out);
  }
  std::uint32_t write(std::uint16_t i, std::uint8_t s, std::uint8_t size, std::uint32_t v) {
    CanFrame f;
    EXPECT_EQ(fi::encode_sdo_request(1, {fi::SdoCommand::kDownloadRequest, i, s, size, v}, f),
              Result::kOk);
    bus.rx.clear();
    bus.send(f);
    fi::Sdo m;
    std::uint8_t node = 0;
    if (bus.rx.empty() || fi::decode_sdo_response(bus.rx.back(), node, m) != Result::kOk)
      return 0xFFFFFFFFu;
    return m.command == fi::SdoCommand::kAbort ? m.value : 0;
  }
  void heartbeat(std::uint8_t node = 0x7F) {
    CanFrame hb;
    ASSERT_EQ(fi::encode_heartbeat({node, fi::NmtState::kOperational}, hb), Result::kOk);
    bus.send(hb);
  }
  void rpdo_sync(std::uint16_t cw, std::int32_t target) {
    CanFrame f;
    ASSERT_EQ(fi::encode_rpdo1({1, cw, target}, f), Result::kOk);
    bus.send(f);
    ASSERT_EQ(fi::encode_sync({}, f), Result::kOk);
    bus.send(f);
  }
  // CSP, NMT start, enable (shutdown, switch on, enable operation).
  void enable() {
    ASSERT_EQ(write(0x6060, 0, 1, 8), 0u);
    CanFrame f;
    ASSERT_EQ(fi::encode_nmt({fi::NmtCommand::kStart, 0}, f), Result::kOk);
    bus.send(f);
    for (std::uint16_t cw : {0x06, 0x07, 0x0F}) {
      rpdo_sync(cw, 0);
      bus.tick(1000);
    }
    ASSERT_EQ(drive.state(), fi::DriveState::kOperationEnabled);
  }
  int emcy_8130() const {
    int n = 0;
    for (const CanFrame& r : bus.rx) {
      fi::Emcy e;
      n += fi::decode_emcy(r, e) == Result::kOk && e.code == fi::emcy_code::kHeartbeatError;
    }
    return n;
  }
};

}  // namespace

TEST_F(Consumer, FiresOnlyWhenMoreThanTheConsumerTimeHasPassed) {
  ASSERT_EQ(write(0x1016, 1, 4, (0x7Fu << 16) | 50u), 0u);
  enable();
  heartbeat();
  const std::uint64_t t0 = bus.now_us;
  bus.tick(50000);  // exactly 50 ms: not yet ("longer than the consumer time")
  EXPECT_EQ(drive.state(), fi::DriveState::kOperationEnabled);
  EXPECT_LE(drive.next_deadline_us(), t0 + 50001);  // the emulator wakes for it
  bus.rx.clear();
  bus.tick(1);
  EXPECT_EQ(drive.state(), fi::DriveState::kFault);
  EXPECT_EQ(emcy_8130(), 1);
  bus.rx.clear();
  bus.tick(100000);  // one event, one EMCY
  EXPECT_EQ(emcy_8130(), 0);
}

TEST_F(Consumer, StopsAMovingAxisAndHoldsIt) {
  ASSERT_EQ(write(0x1016, 1, 4, (0x7Fu << 16) | 30u), 0u);
  enable();
  for (int i = 0; i < 20; ++i) {  // a ramp; heartbeats every 10 ms
    if (i % 10 == 0) heartbeat();
    rpdo_sync(0x0F, 100 * (i + 1));
    bus.tick(1000);
  }
  ASSERT_NE(drive.velocity(), 0.0);
  for (int i = 0; i < 40; ++i) bus.tick(1000);  // the master is gone: no RPDO, SYNC, heartbeat
  EXPECT_EQ(drive.state(), fi::DriveState::kFault);
  EXPECT_EQ(drive.velocity(), 0.0);
  const std::int32_t p = drive.position();
  rpdo_sync(0x0F, 100000);  // a late setpoint must not move a faulted axis
  bus.tick(10000);
  EXPECT_EQ(drive.position(), p);
}

TEST_F(Consumer, ArmsWithTheFirstHeartbeatOnly) {
  // CiA 301: monitoring starts with the first heartbeat received.
  ASSERT_EQ(write(0x1016, 1, 4, (0x7Fu << 16) | 50u), 0u);
  enable();
  bus.rx.clear();
  for (int i = 0; i < 10; ++i) bus.tick(100000);  // 1 s, never a heartbeat
  EXPECT_EQ(drive.state(), fi::DriveState::kOperationEnabled);
  EXPECT_EQ(emcy_8130(), 0);
}

TEST_F(Consumer, OtherNodesHeartbeatsDoNotFeedIt) {
  ASSERT_EQ(write(0x1016, 1, 4, (0x7Fu << 16) | 50u), 0u);
  enable();
  heartbeat();
  for (int i = 0; i < 6; ++i) {
    heartbeat(0x7E);  // another node, every 20 ms
    bus.tick(20000);
  }
  EXPECT_EQ(drive.state(), fi::DriveState::kFault);
}

TEST_F(Consumer, ZeroEntryTurnsItOff) {
  ASSERT_EQ(write(0x1016, 1, 4, (0x7Fu << 16) | 50u), 0u);
  enable();
  heartbeat();
  bus.tick(20000);
  ASSERT_EQ(write(0x1016, 1, 4, 0u), 0u);  // what the master writes at shutdown
  bus.rx.clear();
  bus.tick(500000);
  EXPECT_EQ(drive.state(), fi::DriveState::kOperationEnabled);
  EXPECT_EQ(emcy_8130(), 0);
}

TEST_F(Consumer, AHeartbeatReArmsItAfterAFaultReset) {
  ASSERT_EQ(write(0x1016, 1, 4, (0x7Fu << 16) | 50u), 0u);
  enable();
  heartbeat();
  bus.tick(60000);
  ASSERT_EQ(drive.state(), fi::DriveState::kFault);
  heartbeat();         // the master is back
  rpdo_sync(0x80, 0);  // fault reset
  bus.tick(1000);
  EXPECT_EQ(drive.state(), fi::DriveState::kSwitchOnDisabled);
  bus.rx.clear();
  bus.tick(60000);  // silent again
  EXPECT_EQ(drive.state(), fi::DriveState::kFault);
  EXPECT_EQ(emcy_8130(), 1);
}
