// The emulator's run-time injections added for the `tissueq run` fault tests:
// TPDOs that stop after N SYNCs in operation enabled, and a drive that powers
// on in fault and stays there whatever reset it gets.
#include <gtest/gtest.h>

#include "loopback.hpp"
#include "tissueq/firmware_if/drive.hpp"

namespace fi = tissueq::firmware_if;
using fi::CanFrame;
using fi::Result;

namespace {

struct Injection : ::testing::Test {
  fi::Drive drive{fi::DriveConfig{}};
  fi::test::Loopback bus;
  void power_on(const fi::FaultPlan& p) {
    bus.drives = {&drive};
    drive.set_faults(p);
    fi::Outbox out;
    drive.power_on(0, out);
    for (std::size_t i = 0; i < out.size(); ++i) bus.rx.push_back(out[i]);
  }
  // RPDO1 + SYNC; whether a TPDO1 came back (its statusword in `sw`).
  bool cycle(std::uint16_t cw, std::uint16_t& sw) {
    CanFrame f;
    EXPECT_EQ(fi::encode_rpdo1({1, cw, 0}, f), Result::kOk);
    bus.send(f);
    bus.rx.clear();
    EXPECT_EQ(fi::encode_sync({}, f), Result::kOk);
    bus.tick(1000);
    bus.send(f);
    for (const CanFrame& r : bus.rx) {
      fi::CspFeedback fb;
      if (fi::decode_tpdo1(r, fb) == Result::kOk) {
        sw = fb.statusword;
        return true;
      }
    }
    return false;
  }
  void start() {
    CanFrame f;
    ASSERT_EQ(fi::encode_nmt({fi::NmtCommand::kStart, 0}, f), Result::kOk);
    bus.send(f);
  }
};

}  // namespace

TEST_F(Injection, TpdosStopAfterTheGivenSyncsInOperationEnabled) {
  fi::FaultPlan p;
  p.drop_tpdo_every = 1;
  p.drop_tpdo_after_syncs = 5;
  power_on(p);
  start();
  std::uint16_t sw = 0;
  // The enable walk (not in operation enabled yet) is not counted: TPDOs flow.
  EXPECT_TRUE(cycle(0x06, sw));
  EXPECT_TRUE(cycle(0x07, sw));
  EXPECT_TRUE(cycle(0x0F, sw));  // enabled at this SYNC's RPDO: the first SYNC in op
  EXPECT_EQ(fi::decode_state(sw), fi::DriveState::kOperationEnabled);
  int got = 0;
  for (int i = 0; i < 10; ++i) got += cycle(0x0F, sw) ? 1 : 0;
  EXPECT_EQ(got, 4);  // SYNCs 2..5 in op answered, from the 6th on silence
  EXPECT_FALSE(cycle(0x0F, sw));
}

TEST_F(Injection, FaultAtStartSendsItsEmcyAndNoResetClearsIt) {
  fi::FaultPlan p;
  p.fault_at_start = 0x7500;
  power_on(p);
  ASSERT_GE(bus.rx.size(), 2u);
  EXPECT_EQ(bus.rx[0].id, 0x701u);  // boot-up first
  fi::Emcy e;
  ASSERT_EQ(fi::decode_emcy(bus.rx[1], e), Result::kOk);
  EXPECT_EQ(e.code, 0x7500);
  EXPECT_EQ(drive.state(), fi::DriveState::kFault);
  start();
  std::uint16_t sw = 0;
  for (std::uint16_t cw : {0x00, 0x80, 0x00, 0x80, 0x06}) {  // two reset edges
    EXPECT_TRUE(cycle(cw, sw));
    EXPECT_EQ(fi::decode_state(sw), fi::DriveState::kFault) << cw;
  }
}

// heartbeat-stop:N:SYNCS: heartbeats as usual (1 ms producer here) until the
// SYNCs in operation enabled reach SYNCS, then none; the TPDOs go on.
struct InjectionHeartbeat : Injection {
  InjectionHeartbeat() { drive = fi::Drive{with_heartbeat()}; }
  static fi::DriveConfig with_heartbeat() {
    fi::DriveConfig c;
    c.heartbeat_ms = 1;
    return c;
  }
  int heartbeats() const {
    int n = 0;
    for (const CanFrame& r : bus.rx) n += r.id == 0x701u && r.len == 1 && r.data[0] != 0 ? 1 : 0;
    return n;
  }
};

TEST_F(InjectionHeartbeat, StopsAfterTheGivenSyncsInOperationEnabled) {
  fi::FaultPlan p;
  p.stop_heartbeat = true;
  p.stop_heartbeat_after_syncs = 3;
  power_on(p);
  start();
  std::uint16_t sw = 0;
  EXPECT_TRUE(cycle(0x06, sw));
  EXPECT_EQ(heartbeats(), 1);  // the walk to operation enabled: heartbeats as usual
  EXPECT_TRUE(cycle(0x07, sw));
  EXPECT_TRUE(cycle(0x0F, sw));  // the first SYNC in op
  EXPECT_EQ(fi::decode_state(sw), fi::DriveState::kOperationEnabled);
  EXPECT_TRUE(cycle(0x0F, sw));
  EXPECT_EQ(heartbeats(), 1);  // 1 SYNC counted in op (< 3): still producing
  EXPECT_TRUE(cycle(0x0F, sw));
  EXPECT_TRUE(cycle(0x0F, sw));  // 3 SYNCs counted: silent from here on
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(cycle(0x0F, sw)) << i;  // TPDOs go on
    EXPECT_EQ(heartbeats(), 0) << i;
  }
}
