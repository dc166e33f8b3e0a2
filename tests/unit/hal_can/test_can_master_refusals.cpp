// CanMaster start-up: what it refuses and how it says so (node, object as
// index:sub, abort code and meaning, phase, what to change), what it only
// reports (identity, absent optional objects), and a mixed bus.
#include <gtest/gtest.h>

#include <string>

#include "interop_rig.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace rt = tissueq::rt;
using tissueq::hal_can::CanMaster;
using tissueq::hal_can::test::all;
using tissueq::hal_can::test::make_rig;
using Phase = CanMaster::Phase;
using P = fi::Personality;

namespace {
void expect_in(const std::string& text, const char* part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}
}  // namespace

TEST(CanMasterRefusals, NoCspDriveIsRefusedNamingObjectAndWhatToChange) {
  auto r = make_rig({P::kFull, P::kNoCsp, P::kFull, P::kFull});
  ASSERT_EQ(r->startup(), Phase::kFailed);
  EXPECT_EQ(r->m.failure_reason(), rt::Reason::kProtocol);
  EXPECT_EQ(std::string(r->m.failure_text()),
            "start-up (identity): node 2 object 0x6502:0 (supported drive modes) = 0x00000065 has "
            "no CSP bit (bit 7): the drive cannot run cyclic synchronous position mode (0x6060 = "
            "8); change: a drive or firmware with CSP for arm.axes[1] (tissueq runs CiA 402 axes "
            "in CSP only): drive 2 state no_feedback statusword 0x0000 last EMCY 0x0000");
  for (const fi::Drive& d : r->drives) EXPECT_EQ(d.nmt_state(), fi::NmtState::kPreOperational);
}

TEST(CanMasterRefusals, MinimalDriveNeedsAllowSyncOnly) {
  auto r = make_rig(all(P::kMinimal));
  r->cfg.allow_sync_only = false;
  ASSERT_EQ(r->startup(), Phase::kFailed);
  const std::string t = r->m.failure_text();
  expect_in(t, "start-up (identity): node 1 object 0x60C2:2 (interpolation time period) absent");
  expect_in(t, "change: arm.allow_sync_only: true");
}

TEST(CanMasterRefusals, MinimalDriveIsRefusedWhenDriveSupervisionIsRequired) {
  auto r = make_rig(all(P::kMinimal));
  r->cfg.require_drive_supervision = true;
  ASSERT_EQ(r->startup(), Phase::kFailed);
  const std::string t = r->m.failure_text();
  expect_in(t, "node 1 object 0x1016:0 (consumer heartbeat time) absent");
  expect_in(t, "change: arm.require_drive_supervision: false");
}

TEST(CanMasterRefusals, MinimalDriveStartsAndReportsWhatItLacks) {
  auto r = make_rig(all(P::kMinimal));
  ASSERT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  const auto& id = r->m.identity(0);
  EXPECT_EQ(id.device_type & 0xFFFFu, 0x0192u);
  EXPECT_FALSE(id.has_product_code);
  EXPECT_FALSE(id.has_revision);
  EXPECT_FALSE(r->m.interop(0).consumer_heartbeat);
  EXPECT_FALSE(r->m.interop(0).interpolation_period);
  char line[300];
  r->m.describe_interop(0, line, sizeof line);
  EXPECT_EQ(std::string(line),
            "node 1: vendor 0x00000000 product - revision -; RPDO1 re-mapped, TPDO1 re-mapped; "
            "no 0x60C2: SYNC period only; no 0x1016: this drive does not supervise the master's "
            "heartbeat; no 0x6502 (CSP checked by 0x6060/0x6061)");
  // No consumer entry to clear: the shutdown skips it and is acknowledged.
  hal::ArmState st;
  ASSERT_TRUE(r->first(st));
  EXPECT_EQ(r->shutdown(), Phase::kOff) << r->m.failure_text();
}

TEST(CanMasterRefusals, IdentityIsComparedOnlyWhereTheConfigAsks) {
  auto ok = make_rig(all(P::kFull));
  ok->cfg.axes[0].expect.product_code = 0x54510402;
  ok->cfg.axes[0].expect.revision = 0x00010000;
  EXPECT_EQ(ok->startup(), Phase::kRunning) << ok->m.failure_text();
  auto wrong = make_rig(all(P::kFull));
  wrong->cfg.axes[2].expect.vendor_id = 0x000000FB;
  ASSERT_EQ(wrong->startup(), Phase::kFailed);
  expect_in(wrong->m.failure_text(),
            "node 3 object 0x1018:1 (identity: vendor id) = 0x00000000, expected 0x000000FB; "
            "change: arm.axes[2].expect.vendor_id (or the drive on node 3)");
  auto absent = make_rig(all(P::kMinimal));
  absent->cfg.axes[1].expect.product_code = 0x54510402;
  ASSERT_EQ(absent->startup(), Phase::kFailed);
  expect_in(absent->m.failure_text(), "node 2 object 0x1018:2 (identity: product code) absent");
  expect_in(absent->m.failure_text(), "change: arm.axes[1].expect.product_code");
}

TEST(CanMasterRefusals, AMissingMandatoryIdentityNamesObjectAndAbortCode) {
  auto r = make_rig(all(P::kFull));
  fi::FaultPlan p;  // node 4 answers every 0x1018 access "object does not exist"
  p.abort_sdo = true;
  p.abort_index = 0x1018;
  p.abort_code = 0x06020000;
  r->drives[3].set_faults(p);
  ASSERT_EQ(r->startup(), Phase::kFailed);
  EXPECT_EQ(std::string(r->m.failure_text()),
            "start-up (identity): node 4 object 0x1018:1 (identity: vendor id) SDO read failed: "
            "abort 0x06020000 (object does not exist in the object dictionary); change: the drive "
            "lacks the CiA 301 mandatory identity; check arm.axes[].node: drive 4 state "
            "no_feedback statusword 0x0000 last EMCY 0x0000");
}

TEST(CanMasterRefusals, AMissingModesOfOperationNamesObjectAndAbortCode) {
  auto r = make_rig(all(P::kFull));
  fi::FaultPlan p;
  p.abort_sdo = true;
  p.abort_index = 0x6060;
  p.abort_code = 0x06020000;
  r->drives[0].set_faults(p);
  ASSERT_EQ(r->startup(), Phase::kFailed);
  const std::string t = r->m.failure_text();
  expect_in(t,
            "start-up (configure): node 1 object 0x6060:0 (modes of operation) SDO write "
            "failed: abort 0x06020000 (object does not exist in the object dictionary)");
  expect_in(t, "change: a drive that runs CSP (0x6060 = 8) on this axis");
}

TEST(CanMasterRefusals, FixedMappingIsUsedAsMappedInPdo3) {
  auto r = make_rig(all(P::kFixedMapping));
  r->record = true;
  ASSERT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  for (std::size_t a = 0; a < 4; ++a) {
    const auto& io = r->m.interop(a);
    EXPECT_EQ(io.rpdo, 3);
    EXPECT_EQ(io.tpdo, 3);
    EXPECT_FALSE(io.rpdo_remapped);
    EXPECT_EQ(io.remap_refusal, 0x06010002u);  // the COB-ID is read-only
    EXPECT_EQ(r->m.command_layout(a).cob_id, 0x401 + a);
    EXPECT_EQ(r->m.feedback_layout(a).cob_id, 0x381 + a);  // bit 30 set in 0x1802:1
    EXPECT_EQ(r->drives[a].od().get(0x1802, 2), 1u);       // type 1 written
  }
  hal::ArmState st;
  ASSERT_TRUE(r->first(st));
  std::int32_t lag = 0;
  ASSERT_TRUE(tissueq::hal_can::test::ramp(*r, st, 50, 40, lag));
  // Every setpoint went in RPDO3 (0x400 + node), none in RPDO1.
  int rpdo3 = 0;
  for (const auto& s : r->sent) {
    EXPECT_FALSE(s.frame.id >= 0x201 && s.frame.id <= 0x204) << std::hex << s.frame.id;
    rpdo3 += s.frame.id >= 0x401 && s.frame.id <= 0x404 ? 1 : 0;
  }
  EXPECT_GT(rpdo3, 4 * 80);
}

TEST(CanMasterRefusals, MsPeriodDriveGetsItsUnitAndTheSyncPeriod) {
  auto r = make_rig(all(P::kMsPeriod));
  ASSERT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  EXPECT_EQ(r->m.interop(0).period_exponent, -3);
  EXPECT_EQ(r->drives[0].od().get(0x60C2, 1), 2u);  // 2 ms
  EXPECT_EQ(r->drives[0].od().get(0x1006, 0), 2000u);
  auto odd = make_rig(all(P::kMsPeriod));
  odd->cfg.period_us = 2500;  // not whole ms
  ASSERT_EQ(odd->startup(), Phase::kFailed);
  expect_in(odd->m.failure_text(),
            "node 1 object 0x60C2:2 (interpolation time period) = -3 is "
            "fixed: a period of 2500 us is no whole value x 10^-3 s");
  expect_in(odd->m.failure_text(), "change: arm.period_us");
}

TEST(CanMasterRefusals, MixedBusOfFourPersonalitiesRunsAndShutsDown) {
  auto r = make_rig({P::kMinimal, P::kFixedMapping, P::kStrictRemap, P::kBootsInFault});
  ASSERT_EQ(r->startup(), Phase::kRunning) << r->m.failure_text();
  const int startup = r->periods;
  EXPECT_EQ(r->m.interop(0).rpdo, 1);
  EXPECT_EQ(r->m.interop(1).rpdo, 3);
  EXPECT_TRUE(r->m.interop(2).rpdo_remapped);
  hal::ArmState st;
  ASSERT_TRUE(r->first(st));
  std::int32_t lag = 0;
  EXPECT_TRUE(tissueq::hal_can::test::ramp(*r, st, 100, 100, lag));
  EXPECT_EQ(r->shutdown(), Phase::kOff) << r->m.failure_text();
  std::printf(
      "[interop] mixed minimal/fixed-mapping/strict-remap/boots-in-fault: start-up %d "
      "periods (%.1f ms), ramp lag max %d counts\n",
      startup, startup * r->cfg.period_us / 1000.0, static_cast<int>(lag));
}

TEST(CanMasterRefusals, AFixedMappingWithoutTheFeedbackIsRefusedNamingThePdo) {
  auto r = make_rig(all(P::kFixedMapping));
  fi::FaultPlan p;  // node 2 has no TPDO3: TPDO1 6041, TPDO2 6041+6061, TPDO4 6041+606C
  p.abort_sdo = true;
  p.abort_index = 0x1802;
  p.abort_code = 0x06020000;
  r->drives[1].set_faults(p);
  ASSERT_EQ(r->startup(), Phase::kFailed);
  EXPECT_EQ(std::string(r->m.failure_text()),
            "start-up (mapping): node 2 object 0x1A00:0 (TPDO mapping) no TPDO carries "
            "statusword 0x6041 + position actual 0x6064 (re-mapping of TPDO1 refused: abort "
            "0x06010002 (attempt to write a read only object)); the drive maps: TPDO1 [6041] "
            "TPDO2 off [6041 6061] TPDO4 off [6041 606C]; change: map 0x6041 and 0x6064 into one "
            "TPDO on the drive (its tool or DCF), or allow re-mapping of TPDO1: drive 2 state "
            "no_feedback statusword 0x0000 last EMCY 0x0000");
}
