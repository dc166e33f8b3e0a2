// The master's heartbeat producer and the drives' consumer of it (0x1016), on
// simulated time: the heartbeat's schedule, the consumer entry written and read
// back at start-up, every drive faulting with EMCY 0x8130 when the master goes
// silent (a killed controller), and a clean shutdown turning the consumer off
// so that the master's silence afterwards is no fault.
#include <gtest/gtest.h>

#include <string>

#include "rig.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace rt = tissueq::rt;
using tissueq::hal_can::CanMaster;
using tissueq::hal_can::test::Rig;

namespace {

constexpr std::uint32_t kMasterHb = 0x700 + 0x7F;

std::vector<std::uint64_t> heartbeat_times(const Rig& r) {
  std::vector<std::uint64_t> t;
  for (const Rig::Sent& s : r.sent) {
    if (s.frame.id != kMasterHb) continue;
    EXPECT_EQ(s.frame.len, 1);
    EXPECT_EQ(s.frame.data[0], 0x05);  // operational
    t.push_back(s.t_us);
  }
  return t;
}

std::size_t emcy_count(const Rig& r, std::uint16_t code) {
  std::size_t n = 0;
  for (const fi::CanFrame& f : r.bus.rx) {
    fi::Emcy e;
    if (fi::decode_emcy(f, e) == fi::Result::kOk && e.code == code) ++n;
  }
  return n;
}

struct Running {
  Rig r;
  hal::ArmState st;
  hal::ArmCommand hold;
  explicit Running(std::uint16_t hb_ms = 10, std::uint16_t timeout_ms = 50) {
    r.cfg.master_heartbeat_ms = hb_ms;
    r.cfg.master_heartbeat_timeout_ms = timeout_ms;
    r.record = true;
    EXPECT_EQ(r.startup(), CanMaster::Phase::kRunning) << r.m.failure_text();
    EXPECT_TRUE(r.first(st));
    hold = r.hold(st);
  }
};

}  // namespace

TEST(MasterHeartbeat, LeavesEveryPeriodFromStartUpOnInStepAndReadCycle) {
  Running t;  // 10 ms heartbeat, 2 ms cycle
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(t.r.cycle(t.hold, t.st)) << i;
  const std::vector<std::uint64_t> hb = heartbeat_times(t.r);
  // The first leaves with the first start-up step (bus time 0); the schedule is
  // kept to the microsecond because 10 ms is a whole number of 2 ms cycles.
  ASSERT_GT(hb.size(), 20u);
  EXPECT_EQ(hb.front(), 0u);
  for (std::size_t i = 1; i < hb.size(); ++i) EXPECT_EQ(hb[i] - hb[i - 1], 10000u) << i;
  EXPECT_EQ(t.r.m.counters().master_heartbeats, hb.size());
  EXPECT_EQ(emcy_count(t.r, fi::emcy_code::kHeartbeatError), 0u);
}

TEST(MasterHeartbeat, ScheduleCatchesUpAfterAStallWithoutABurst) {
  Running t;
  t.r.sent.clear();
  t.r.bus.tick(35000);  // the cycle stalls 35 ms (drives consume: 35 < 50 ms)
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(t.r.cycle(t.hold, t.st)) << i;
  const std::vector<std::uint64_t> hb = heartbeat_times(t.r);
  ASSERT_GE(hb.size(), 3u);
  // One heartbeat right after the stall, then 10 ms apart again: never two in a cycle.
  for (std::size_t i = 1; i < hb.size(); ++i) EXPECT_EQ(hb[i] - hb[i - 1], 10000u) << i;
  for (const auto& d : t.r.drives) EXPECT_EQ(d.state(), fi::DriveState::kOperationEnabled);
}

TEST(MasterHeartbeat, StartUpWritesTheConsumerEntryAndReadsItBack) {
  Running t(20, 80);
  for (const auto& d : t.r.drives)
    EXPECT_EQ(d.od().get(fi::od::kConsumerHeartbeat, 1), (0x7Fu << 16) | 80u);
  // The read-back is in the plan: a drive that keeps another value fails start-up.
  bool read_back = false;
  for (const Rig::Sent& s : t.r.sent) {
    fi::Sdo q;
    std::uint8_t node = 0;
    if (fi::decode_sdo_request(s.frame, node, q) == fi::Result::kOk &&
        q.command == fi::SdoCommand::kUploadRequest && q.index == fi::od::kConsumerHeartbeat)
      read_back = true;
  }
  EXPECT_TRUE(read_back);
}

TEST(MasterHeartbeat, ASilentMasterFaultsEveryDriveWithEmcy8130WithinTheConsumerTime) {
  Running t;  // consumer time 50 ms
  // Move axis 0 so that there is motion to stop.
  hal::ArmCommand cmd = t.hold;
  cmd.position_m[0].x += 0.002;
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(t.r.cycle(cmd, t.st)) << i;
  ASSERT_NE(t.r.drives[0].velocity(), 0.0);
  const std::uint64_t last_hb = heartbeat_times(t.r).back();
  // The controller dies: no more master calls; the drives' time runs on, 1 ms at a time.
  t.r.bus.rx.clear();
  std::array<std::uint64_t, 4> fault_at{};
  for (int ms = 0; ms < 200; ++ms) {
    t.r.bus.tick(1000);
    for (std::size_t a = 0; a < 4; ++a)
      if (fault_at[a] == 0 && t.r.drives[a].state() == fi::DriveState::kFault)
        fault_at[a] = t.r.bus.now_us;
  }
  for (std::size_t a = 0; a < 4; ++a) {
    // Lost when more than 50 ms passed since the last heartbeat: the first 1 ms
    // tick after last + 50 ms.
    EXPECT_GT(fault_at[a], last_hb + 50000) << a;
    EXPECT_LE(fault_at[a], last_hb + 51000) << a;
    EXPECT_EQ(t.r.drives[a].velocity(), 0.0) << a;
  }
  EXPECT_EQ(emcy_count(t.r, fi::emcy_code::kHeartbeatError), 4u);
  // And the axis does not move on after the fault.
  const std::int32_t p = t.r.drives[0].position();
  t.r.bus.tick(100000);
  EXPECT_EQ(t.r.drives[0].position(), p);
}

TEST(MasterHeartbeat, FailSafeHoldKeepsTheHeartbeatSoOnlyTheFaultyDriveFaults) {
  Running t;
  fi::FaultPlan p;
  p.emcy_code = 0x5530;
  t.r.drives[1].set_faults(p);
  int fail_safe = 0;
  for (int i = 0; i < 100; ++i) fail_safe += t.r.cycle(t.hold, t.st).is_fail_safe() ? 1 : 0;
  EXPECT_GT(fail_safe, 90);
  EXPECT_EQ(t.r.m.phase(), CanMaster::Phase::kFailSafe);
  EXPECT_EQ(emcy_count(t.r, fi::emcy_code::kHeartbeatError), 0u);
  // The others were quick-stopped (and, stopped, fell to Switch on disabled),
  // not faulted by a consumer timeout.
  for (std::size_t a : {0u, 2u, 3u}) {
    const fi::DriveState s = t.r.drives[a].state();
    EXPECT_TRUE(s == fi::DriveState::kQuickStopActive || s == fi::DriveState::kSwitchOnDisabled)
        << a << " " << fi::to_string(s);
  }
  EXPECT_EQ(t.r.drives[1].state(), fi::DriveState::kFault);
}

TEST(MasterHeartbeat, CleanShutdownTurnsTheConsumerOffBeforeTheMasterFallsSilent) {
  Running t;
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(t.r.cycle(t.hold, t.st));
  ASSERT_EQ(t.r.shutdown(), CanMaster::Phase::kOff) << t.r.m.failure_text();
  for (const auto& d : t.r.drives) {
    EXPECT_EQ(d.od().get(fi::od::kConsumerHeartbeat, 1), 0u);
    EXPECT_EQ(d.nmt_state(), fi::NmtState::kPreOperational);
  }
  t.r.bus.rx.clear();
  t.r.bus.tick(500000);  // half a second of master silence
  for (const auto& d : t.r.drives) EXPECT_EQ(d.state(), fi::DriveState::kSwitchOnDisabled);
  EXPECT_EQ(emcy_count(t.r, fi::emcy_code::kHeartbeatError), 0u);
  // In kOff the master produces nothing more.
  const std::size_t n = heartbeat_times(t.r).size();
  fi::Outbox o;
  t.r.m.step(t.r.bus.now_us, o);
  t.r.send(o);
  EXPECT_EQ(heartbeat_times(t.r).size(), n);
}

TEST(MasterHeartbeat, ARefusedConsumerOffFailsTheShutdownNamingTheDrive) {
  Running t;
  fi::FaultPlan p;
  p.abort_sdo = true;
  p.abort_index = fi::od::kConsumerHeartbeat;
  t.r.drives[2].set_faults(p);
  EXPECT_EQ(t.r.shutdown(), CanMaster::Phase::kFailed);
  const std::string e = t.r.m.failure_text();
  EXPECT_NE(e.find("0x1016:1"), std::string::npos) << e;
  EXPECT_NE(e.find("drive 3"), std::string::npos) << e;
  EXPECT_EQ(t.r.m.failure_reason(), rt::Reason::kProtocol);
}

TEST(MasterHeartbeat, DefaultConsumerTimeIsTheMastersHeartbeatTimeout) {
  Running t(10, 0);  // consumer 0: heartbeat_timeout_us (60 ms) -> 60 ms
  for (const auto& d : t.r.drives)
    EXPECT_EQ(d.od().get(fi::od::kConsumerHeartbeat, 1), (0x7Fu << 16) | 60u);
}

TEST(MasterHeartbeat, OffMeansNoFramesAndNoConsumer) {
  Running t(0, 50);
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(t.r.cycle(t.hold, t.st));
  EXPECT_TRUE(heartbeat_times(t.r).empty());
  EXPECT_EQ(t.r.m.counters().master_heartbeats, 0u);
  for (const auto& d : t.r.drives) EXPECT_EQ(d.od().get(fi::od::kConsumerHeartbeat, 1), 0u);
  EXPECT_EQ(t.r.shutdown(), CanMaster::Phase::kOff) << t.r.m.failure_text();
  t.r.bus.tick(500000);
  EXPECT_EQ(emcy_count(t.r, fi::emcy_code::kHeartbeatError), 0u);
}
