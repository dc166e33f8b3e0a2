// The `tissueq can scan --config` verdict, from scans of in-process drives.
#include <gtest/gtest.h>

#include <string>

#include "scan_rig.hpp"
#include "tissueq/hal_can/scan_verdict.hpp"

namespace tissueq::hal_can::test {
namespace {

ScanPlan plan_1_to_4() {
  ScanPlan p;  // CanArmConfig's defaults: nodes 1..4, heartbeat 20 ms, master 0x7F at 10 ms
  return p;
}

// Scans the rig's nodes 1..127 (booting while listening) and judges the plan.
ScanVerdict scan_and_judge(ScanRig& rig, const ScanPlan& plan) {
  ScanOptions o = nodes_1_to(127);
  o.listen_us = 200000;
  EXPECT_EQ(rig.run(o, 1000), BusScanner::Phase::kDone);
  ScanVerdict v;
  judge(*rig.scanner, plan, v);
  return v;
}

}  // namespace

TEST(ScanVerdict, FourFullDrivesWillStart) {
  ScanRig rig;
  for (std::uint8_t n = 1; n <= 4; ++n) rig.add(n, 100);
  const ScanVerdict v = scan_and_judge(rig, plan_1_to_4());
  ASSERT_EQ(v.count, 4u);
  EXPECT_TRUE(v.will_start);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(v.nodes[i].will_start) << v.nodes[i].reason;
    EXPECT_EQ(v.nodes[i].axis, static_cast<int>(i));
    EXPECT_STREQ(v.nodes[i].reason, "");
    const std::string notes = v.nodes[i].notes;
    EXPECT_NE(notes.find("no 0x6502 (abort 0x06020000: object does not exist in the object "
                         "dictionary): CSP support shows only when 0x6060 = 8 is written"),
              std::string::npos)
        << notes;
    EXPECT_NE(notes.find("0x1017 = 100 ms now (tissueq run writes 20 ms)"), std::string::npos);
    EXPECT_NE(notes.find("RPDO1 carries 6040+607A now"), std::string::npos) << notes;
    EXPECT_NE(notes.find("TPDO1 carries 6041+6064 now"), std::string::npos) << notes;
  }
}

TEST(ScanVerdict, EachRefusalInOneLine) {
  ScanRig rig;
  FakeNode& minimal = rig.add(1, 50);  // 0x1018:2..3 abort: optional, only notes
  minimal.aborts[FakeNode::key(0x1018, 2)] = 0x06090011;
  minimal.aborts[FakeNode::key(0x1018, 3)] = 0x06090011;
  minimal.aborts[FakeNode::key(0x1016, 1)] = 0x06020000;
  FakeNode& no_csp = rig.add(3, 50);
  no_csp.values[FakeNode::key(0x6502, 0)] = 0x0000002D;
  FakeNode& no_hb = rig.add(2, 0);  // no heartbeat object at all
  no_hb.aborts[FakeNode::key(0x1017, 0)] = 0x06020000;
  rig.add(12, 50);  // on the bus, not in the config
  // node 4 is configured but absent
  const ScanVerdict v = scan_and_judge(rig, plan_1_to_4());
  ASSERT_EQ(v.count, 5u);
  EXPECT_FALSE(v.will_start);
  EXPECT_TRUE(v.nodes[0].will_start) << v.nodes[0].reason;
  const std::string n1 = v.nodes[0].notes;
  EXPECT_NE(n1.find("0x1018 sub 2, 3 absent (abort 0x06090011: sub-index does not exist), "
                    "optional in CiA 301"),
            std::string::npos)
      << n1;
  EXPECT_NE(n1.find("no 0x1016:1 consumer heartbeat (abort 0x06020000"), std::string::npos);
  EXPECT_STREQ(v.nodes[1].reason,
               "node 2: 0x1017 producer heartbeat unreadable (abort 0x06020000: object does not "
               "exist in the object dictionary): tissueq run supervises each drive by its "
               "heartbeat (arm.heartbeat_ms 20)");
  EXPECT_STREQ(v.nodes[2].reason,
               "node 3: 0x6502 has no CSP bit (modes 0x0000002D): this drive cannot run tissueq "
               "(needs mode 8, cyclic synchronous position)");
  EXPECT_FALSE(v.nodes[3].will_start);
  EXPECT_STREQ(v.nodes[3].reason,
               "node 4 (arm.axes[3]): not found on the bus (no boot-up or heartbeat in 200 ms, no "
               "answer to an SDO read of 0x1000)");
  EXPECT_EQ(v.nodes[4].node, 12);
  EXPECT_EQ(v.nodes[4].axis, -1);
  EXPECT_STREQ(v.nodes[4].reason, "");
  EXPECT_STREQ(v.nodes[4].notes, "on the bus, not in the config: tissueq run leaves it alone");
}

TEST(ScanVerdict, IdentityIsComparedOnlyWhereTheConfigAsks) {
  ScanRig rig;
  FakeNode& a = rig.add(1, 50);
  a.aborts[FakeNode::key(0x1018, 2)] = 0x06090011;
  rig.add(2, 50);
  FakeNode& c = rig.add(3, 50);
  c.values[FakeNode::key(0x1000, 0)] = 0x000F0191;  // a CiA 401 device
  rig.add(4, 50);
  ScanPlan p = plan_1_to_4();
  p.arm.axes[0].expect.product_code = 0x54510402;  // node 1: required, but it has none
  p.arm.axes[1].expect.revision = 0x00020000;      // node 2: revision differs
  p.arm.axes[3].expect.vendor_id = 0;              // node 4: vendor matches
  const ScanVerdict v = scan_and_judge(rig, p);
  EXPECT_STREQ(v.nodes[0].reason,
               "node 1: 0x1018:2 product code unreadable (abort 0x06090011: sub-index does not "
               "exist) but arm.axes[0].expect.product_code is set");
  EXPECT_STREQ(v.nodes[1].reason,
               "node 2: 0x1018:3 revision number 0x00010000 differs from "
               "arm.axes[1].expect.revision 0x00020000");
  EXPECT_STREQ(v.nodes[2].reason,
               "node 3: 0x1000 device type 0x000F0191 is profile 401, not CiA 402 (0x0192): "
               "tissueq run drives CiA 402 servo drives only");
  EXPECT_TRUE(v.nodes[3].will_start) << v.nodes[3].reason;
}

TEST(ScanVerdict, ANodeWithTheMastersHeartbeatIdRefusesTheConfig) {
  ScanRig rig;
  for (std::uint8_t n = 1; n <= 4; ++n) rig.add(n, 50);
  rig.add(127, 50);
  ScanVerdict v = scan_and_judge(rig, plan_1_to_4());
  EXPECT_FALSE(v.will_start);
  ASSERT_EQ(v.count, 5u);
  EXPECT_STREQ(v.nodes[4].reason,
               "node 127: on the bus with the id of tissueq's master heartbeat (0x77F, "
               "arm.master_node): set arm.master_node to a free node id");
  ScanPlan quiet = plan_1_to_4();
  quiet.arm.master_heartbeat_ms = 0;  // no master heartbeat: no clash
  judge(*rig.scanner, quiet, v);
  EXPECT_TRUE(v.will_start);
}

TEST(ScanVerdict, MissingMappingObjectsAndSilentNodes) {
  ScanRig rig;
  FakeNode& a = rig.add(1, 50);
  for (std::uint16_t i = 0x1A00; i <= 0x1A03; ++i) a.aborts[FakeNode::key(i, 0)] = 0x06020000;
  FakeNode& b = rig.add(2, 50);
  b.answer_requests = 3;  // then silent: 0x1017 never read
  rig.add(3, 50);
  rig.add(4, 50);
  ScanPlan p = plan_1_to_4();
  ScanOptions o = nodes_1_to(4);
  o.sdo_timeout_us = 20000;
  ASSERT_EQ(rig.run(o, 0), BusScanner::Phase::kDone);
  ScanVerdict v;
  judge(*rig.scanner, p, v);
  EXPECT_STREQ(v.nodes[0].reason,
               "node 1: no TPDO mapping object 0x1A00..0x1A03 readable (0x1A00:0 abort "
               "0x06020000: object does not exist in the object dictionary): the cycle needs "
               "statusword + position in a TPDO");
  EXPECT_STREQ(v.nodes[1].reason,
               "node 2: stopped answering SDOs at 0x1018:2 (no answer to 3 reads in a row after 3 "
               "answered): check the node and the bus");
  EXPECT_STREQ(v.nodes[1].notes, "");
  EXPECT_TRUE(v.nodes[2].will_start);
}

TEST(ScanVerdict, SyncOnlyAndDriveSupervisionFollowTheConfig) {
  ScanRig rig;
  FakeNode& a = rig.add(1, 50);  // no 0x60C2
  a.aborts[FakeNode::key(0x60C2, 1)] = 0x06020000;
  a.aborts[FakeNode::key(0x60C2, 2)] = 0x06020000;
  FakeNode& b = rig.add(2, 50);  // no 0x1016
  b.aborts[FakeNode::key(0x1016, 0)] = 0x06020000;
  b.aborts[FakeNode::key(0x1016, 1)] = 0x06020000;
  rig.add(3, 50);
  rig.add(4, 50);
  ScanVerdict v = scan_and_judge(rig, plan_1_to_4());
  EXPECT_STREQ(v.nodes[0].reason,
               "node 1: no 0x60C2 interpolation time period (0x60C2:2 abort 0x06020000: object "
               "does not exist in the object dictionary): set arm.allow_sync_only: true (the "
               "drive then interpolates over the SYNC period) or use a drive with 0x60C2");
  EXPECT_TRUE(v.nodes[1].will_start) << v.nodes[1].reason;  // unsupervised: a note
  ScanPlan p = plan_1_to_4();
  p.arm.allow_sync_only = true;
  p.arm.require_drive_supervision = true;
  judge(*rig.scanner, p, v);
  EXPECT_TRUE(v.nodes[0].will_start) << v.nodes[0].reason;
  EXPECT_NE(std::string(v.nodes[0].notes).find("(arm.allow_sync_only)"), std::string::npos);
  EXPECT_STREQ(v.nodes[1].reason,
               "node 2: no 0x1016 consumer heartbeat (abort 0x06020000: object does not exist in "
               "the object dictionary) and arm.require_drive_supervision is true: set it false "
               "(the drive then runs unsupervised) or use a drive with 0x1016");
}

TEST(ScanVerdict, ConfiguredNodesOutsideTheScannedSetAreSaidSo) {
  ScanRig rig;
  for (std::uint8_t n = 1; n <= 4; ++n) rig.add(n, 50);
  ASSERT_EQ(rig.run(nodes_1_to(2), 0), BusScanner::Phase::kDone);
  ScanVerdict v;
  judge(*rig.scanner, plan_1_to_4(), v);
  EXPECT_FALSE(v.will_start);
  EXPECT_TRUE(v.nodes[1].will_start) << v.nodes[1].reason;
  EXPECT_STREQ(v.nodes[2].reason, "node 3 (arm.axes[2]): not scanned (outside --nodes)");
  EXPECT_STREQ(v.nodes[3].reason, "node 4 (arm.axes[3]): not scanned (outside --nodes)");
}

}  // namespace tissueq::hal_can::test
