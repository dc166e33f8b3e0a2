// CanMaster against in-process drives of every personality (firmware_if
// personality.hpp): start-up, enable, a CSP ramp, heartbeat loss, a fault mid-
// run, shutdown, and no allocation in the cycle. Figures are printed as
// "[interop] ..." lines (docs/hal_can.md "Drive personalities and interop").
#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "interop_rig.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace rt = tissueq::rt;
using tissueq::hal_can::CanMaster;
using tissueq::hal_can::test::all;
using tissueq::hal_can::test::make_rig;
using tissueq::hal_can::test::Rig;
using Phase = CanMaster::Phase;

namespace {

class Interop : public ::testing::TestWithParam<fi::Personality> {};

std::string name(const ::testing::TestParamInfo<fi::Personality>& i) {
  std::string s = fi::to_string(i.param);
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

// Started and enabled, the first cycle done.
std::unique_ptr<Rig> running(fi::Personality p, hal::ArmState& st) {
  auto r = make_rig(all(p));
  EXPECT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  EXPECT_TRUE(r->first(st));
  return r;
}

}  // namespace

TEST_P(Interop, StartsEnablesFollowsARampAndShutsDown) {
  auto r = make_rig(all(GetParam()));
  r->record = true;
  ASSERT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  const int startup = r->periods;
  int sdo = 0;  // SDO requests to node 1 during the start-up
  for (const auto& s : r->sent) sdo += s.frame.id == 0x601 ? 1 : 0;
  r->record = false;
  for (std::size_t a = 0; a < 4; ++a) {
    EXPECT_EQ(r->drives[a].state(), fi::DriveState::kOperationEnabled) << a;
    EXPECT_EQ(r->drives[a].nmt_state(), fi::NmtState::kOperational) << a;
    // The feedback TPDO: valid, no RTR (bit 30), sent on every SYNC.
    const std::uint16_t comm = static_cast<std::uint16_t>(0x1800 + r->m.interop(a).tpdo - 1);
    EXPECT_EQ(r->drives[a].od().get(comm, 1) & 0xC00007FFu,
              0x40000000u | r->m.feedback_layout(a).cob_id);
    EXPECT_EQ(r->drives[a].od().get(comm, 2), 1u);
  }
  // Enabling moved nothing (the boots-in-fault reset included).
  EXPECT_EQ(r->drives[0].position(), 1000);
  EXPECT_EQ(r->drives[1].position(), -2000);
  hal::ArmState st;
  ASSERT_TRUE(r->first(st));
  std::int32_t lag = 0;
  EXPECT_TRUE(tissueq::hal_can::test::ramp(*r, st, 100, 100, lag)) << r->m.failure_text();
  EXPECT_EQ(r->drives[0].position(), 11000);
  EXPECT_EQ(r->drives[3].position(), 10000);
  EXPECT_LT(lag, 2000);  // inside the following-error window
  ASSERT_EQ(r->shutdown(), Phase::kOff) << r->m.failure_text();
  for (const fi::Drive& d : r->drives) {
    EXPECT_EQ(d.state(), fi::DriveState::kSwitchOnDisabled);
    EXPECT_EQ(d.nmt_state(), fi::NmtState::kPreOperational);
  }
  char line[300];
  r->m.describe_interop(0, line, sizeof line);
  std::printf(
      "[interop] %s: start-up %d periods (%.1f ms at %u us, %d SDO requests to node 1), "
      "ramp lag max %d counts, shutdown %d periods; %s\n",
      fi::to_string(GetParam()), startup, startup * r->cfg.period_us / 1000.0,
      static_cast<unsigned>(r->cfg.period_us), sdo, static_cast<int>(lag), r->periods, line);
}

TEST_P(Interop, HeartbeatLossOfOneDriveFailsSafeWithinTheBound) {
  hal::ArmState st;
  auto r = running(GetParam(), st);
  fi::FaultPlan p;
  p.stop_heartbeat = true;
  r->drives[2].set_faults(p);
  // Last heartbeat at most 20 ms ago, timeout 60 ms: cycle 20..31 of 2 ms.
  const int n = tissueq::hal_can::test::until_fail_safe(*r, st, 200);
  EXPECT_GE(n, 20);
  EXPECT_LE(n, 31);
  EXPECT_EQ(r->m.fault().reason, rt::Reason::kHeartbeatLost);
  EXPECT_EQ(r->m.fault().node, 3);
  std::printf("[interop] %s: heartbeat loss -> fail-safe in %d cycles\n", fi::to_string(GetParam()),
              n);
}

TEST_P(Interop, DriveFaultMidRunFailsSafeInTheNextCycle) {
  hal::ArmState st;
  auto r = running(GetParam(), st);
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(r->cycle(r->hold(st), st)) << i;
  fi::FaultPlan p;
  p.emcy_code = 0x5530;
  r->drives[1].set_faults(p);  // faults at the next SYNC in operation enabled
  const int n = tissueq::hal_can::test::until_fail_safe(*r, st, 20);
  EXPECT_LE(n, 2);
  EXPECT_EQ(r->m.fault().reason, rt::Reason::kDeviceFault);
  EXPECT_EQ(r->m.fault().node, 2);
  EXPECT_EQ(r->m.fault().emcy_code, 0x5530);
  std::printf("[interop] %s: EMCY mid-run -> fail-safe in %d cycles\n", fi::to_string(GetParam()),
              n);
}

TEST_P(Interop, SteadyCyclesDoNotAllocate) {
  hal::ArmState st;
  auto r = running(GetParam(), st);
  const hal::ArmCommand c = r->hold(st);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(r->cycle(c, st));
  r->bus.rx.reserve(8192);
  tissueq::test::AllocGuard g;
  // The master's part only: read_cycle + write_cycle on the frames of the bus.
  int ok = 0;
  for (int i = 0; i < 200; ++i) {
    r->bus.tick(r->cfg.period_us);
    for (const fi::CanFrame& f : r->bus.rx) r->m.on_frame(f, r->bus.now_us);
    r->bus.rx.clear();
    fi::Outbox tx;
    ok += r->m.read_cycle(r->bus.now_us, st, tx).is_ok() ? 1 : 0;
    for (std::size_t k = 0; k < tx.size(); ++k) r->bus.send(tx[k]);
    fi::Outbox o;
    ok += r->m.write_cycle(c, o).is_ok() ? 1 : 0;
    for (std::size_t k = 0; k < o.size(); ++k) r->bus.send(o[k]);
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_EQ(ok, 400);
}

INSTANTIATE_TEST_SUITE_P(
    Personalities, Interop,
    ::testing::Values(fi::Personality::kFull, fi::Personality::kMinimal,
                      fi::Personality::kFixedMapping, fi::Personality::kStrictRemap,
                      fi::Personality::kBootsInFault, fi::Personality::kHeartbeatAtBoot,
                      fi::Personality::kWriteOnlyMode, fi::Personality::kMsPeriod),
    name);
