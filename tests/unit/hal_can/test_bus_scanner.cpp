// BusScanner (the `tissueq can scan` core) against in-process drives.
#include <gtest/gtest.h>

#include "scan_rig.hpp"

namespace tissueq::hal_can::test {
namespace {

std::uint32_t value_of(const NodeReport& r, std::uint16_t i, std::uint8_t s) {
  std::uint32_t v = 0;
  EXPECT_TRUE(r.value(i, s, v)) << std::hex << i << ":" << int(s);
  return v;
}

void expect_abort(const NodeReport& r, std::uint16_t i, std::uint8_t s, std::uint32_t code) {
  const ObjectRead* o = r.find(i, s);
  ASSERT_NE(o, nullptr) << std::hex << i << ":" << int(s);
  EXPECT_EQ(o->status, ReadStatus::kAborted) << std::hex << i << ":" << int(s);
  EXPECT_EQ(o->abort_code, code) << std::hex << i << ":" << int(s);
}

}  // namespace

TEST(BusScanner, ReadsEveryObjectOfFourDrivesThatBootWhileListening) {
  ScanRig rig;
  for (std::uint8_t n = 1; n <= 4; ++n) rig.add(n, 100);
  ASSERT_EQ(rig.run(nodes_1_to(127), 10000), BusScanner::Phase::kDone);
  const BusScanner& s = *rig.scanner;
  ASSERT_EQ(s.found(), 4u);
  EXPECT_EQ(s.silent(), 123u);  // heard ones are not probed; 5..127 are, and are silent
  for (std::size_t i = 0; i < 4; ++i) {
    const NodeReport& r = s.report(i);
    EXPECT_EQ(r.node, i + 1);
    EXPECT_TRUE(r.heard_bootup);
    EXPECT_TRUE(r.heard_heartbeat);
    EXPECT_EQ(r.heartbeat_interval_us, 100000u);
    EXPECT_EQ(value_of(r, 0x1000, 0), 0x00020192u);
    EXPECT_EQ(value_of(r, 0x1018, 0), 4u);
    EXPECT_EQ(value_of(r, 0x1018, 2), 0x54510402u);
    EXPECT_EQ(value_of(r, 0x1018, 4), r.node);  // serial = node id
    expect_abort(r, 0x1008, 0, 0x06020000);     // the emulator has no device name
    expect_abort(r, 0x6502, 0, 0x06020000);
    EXPECT_EQ(value_of(r, 0x1017, 0), 100u);
    EXPECT_EQ(value_of(r, 0x1016, 0), 1u);
    EXPECT_EQ(static_cast<std::int8_t>(value_of(r, 0x60C2, 2)), -3);
    EXPECT_EQ(value_of(r, 0x1400, 1), 0x200u + r.node);
    EXPECT_EQ(value_of(r, 0x1801, 1), 0x80000280u + r.node);
    expect_abort(r, 0x1800, 5, 0x06090011);  // no event timer sub
    EXPECT_EQ(value_of(r, 0x1600, 0), 2u);
    EXPECT_EQ(value_of(r, 0x1600, 2), 0x607A0020u);
    EXPECT_EQ(value_of(r, 0x1A00, 1), 0x60410010u);
    EXPECT_EQ(r.find(0x1600, 3), nullptr);  // sub 0 = 2: entries 1, 2 only
    EXPECT_EQ(value_of(r, 0x1601, 0), 0u);
    EXPECT_EQ(r.find(0x1601, 1), nullptr);
    EXPECT_FALSE(r.gave_up);
    // 16 + 24 + 8 sub 0 + 2 + 2 mapped entries.
    EXPECT_EQ(r.read_count, 16u + 24u + 8u + 4u);
  }
  EXPECT_EQ(rig.allocations, 0u);
}

TEST(BusScanner, ProbeFindsSilentNodesAndIgnoresAbsentOnes) {
  ScanRig rig;
  rig.add(2);  // heartbeat 0, booted before the scan: only the probe finds it
  rig.add(9);
  ScanOptions opt = nodes_1_to(10);
  opt.listen_us = 50000;
  ASSERT_EQ(rig.run(opt, -1), BusScanner::Phase::kDone);
  const BusScanner& s = *rig.scanner;
  ASSERT_EQ(s.found(), 2u);
  EXPECT_EQ(s.silent(), 8u);
  EXPECT_EQ(s.node(1), nullptr);
  const NodeReport* r = s.node(9);
  ASSERT_NE(r, nullptr);
  EXPECT_FALSE(r->heard_bootup || r->heard_heartbeat);
  EXPECT_TRUE(r->answered_sdo);
  EXPECT_EQ(value_of(*r, 0x1000, 0), 0x00020192u);  // the probe's answer, read once
  int reads_1000 = 0;
  for (std::size_t i = 0; i < r->read_count; ++i) reads_1000 += r->reads[i].index == 0x1000;
  EXPECT_EQ(reads_1000, 1);
  // Whole scan: 50 ms listening, 50 ms probe timeout, then the reads.
  EXPECT_LT(rig.now_us, 1000000u);
  // The probes of absent nodes end without an abort frame (nobody would hear it).
  for (const fi::CanFrame& f : rig.sent) EXPECT_NE(f.data[0], 0x80) << std::hex << f.id;
  EXPECT_EQ(rig.allocations, 0u);
}

TEST(BusScanner, AbortsAreFactsAndTheDeviceNameIsSegmented) {
  ScanRig rig;
  FakeNode& a = rig.add(1, 50);
  a.aborts[FakeNode::key(0x1018, 2)] = 0x06090011;  // identity without product code
  a.aborts[FakeNode::key(0x1018, 3)] = 0x06090011;
  FakeNode& b = rig.add(3, 50);
  b.name = "tissueq-emu CiA402 servo with a long name";  // 41 bytes: 6 segments
  b.values[FakeNode::key(0x6502, 0)] = 0x0000002D;       // pp, hm, ip... no CSP
  ASSERT_EQ(rig.run(nodes_1_to(4), 0), BusScanner::Phase::kDone);
  const NodeReport* r1 = rig.scanner->node(1);
  ASSERT_NE(r1, nullptr);
  expect_abort(*r1, 0x1018, 2, 0x06090011);
  expect_abort(*r1, 0x1018, 3, 0x06090011);
  EXPECT_EQ(value_of(*r1, 0x1018, 4), 1u);  // later subs are still read
  const NodeReport* r3 = rig.scanner->node(3);
  ASSERT_NE(r3, nullptr);
  EXPECT_STREQ(r3->device_name, "tissueq-emu CiA402 servo with a long name");
  EXPECT_FALSE(r3->device_name_truncated);
  EXPECT_EQ(r3->find(0x1008, 0)->size, 41u);
  EXPECT_EQ(value_of(*r3, 0x6502, 0), 0x2Du);
  EXPECT_EQ(rig.allocations, 0u);
}

TEST(BusScanner, LongNamesAreKeptTruncated) {
  ScanRig rig;
  FakeNode& a = rig.add(5, 50);
  a.name = std::string(100, 'x');
  ASSERT_EQ(rig.run(nodes_1_to(5), 0), BusScanner::Phase::kDone);
  const NodeReport* r = rig.scanner->node(5);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(std::string(r->device_name), std::string(64, 'x'));
  EXPECT_TRUE(r->device_name_truncated);
  EXPECT_EQ(r->find(0x1008, 0)->size, 100u);
}

TEST(BusScanner, GivesUpOnANodeThatStopsAnswering) {
  ScanRig rig;
  FakeNode& a = rig.add(2, 50);
  a.answer_requests = 5;  // the probe is not needed (heard); 5 reads answered, then silence
  ScanOptions opt = nodes_1_to(2);
  opt.sdo_timeout_us = 20000;
  ASSERT_EQ(rig.run(opt, 0), BusScanner::Phase::kDone);
  const NodeReport* r = rig.scanner->node(2);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->gave_up);
  EXPECT_EQ(r->read_count, 5u + 3u);  // 5 answers, then 3 timeouts in a row
  EXPECT_EQ(r->reads[5].status, ReadStatus::kTimedOut);
  EXPECT_EQ(r->reads[5].abort_code, 0x05040000u);
  // Each timed-out read was aborted on the bus (0x80 ... 0x05040000).
  int aborts = 0;
  for (const fi::CanFrame& f : rig.sent)
    aborts += f.id == 0x602 && f.data[0] == 0x80 && fi::get_u32(f.data + 4) == 0x05040000u;
  EXPECT_EQ(aborts, 3);
  EXPECT_LT(rig.now_us, 2000000u);
}

TEST(BusScanner, RejectsBadOptions) {
  BusScanner s;
  ScanOptions o;
  o.max_parallel = 0;
  EXPECT_FALSE(s.configure(o));
  o.max_parallel = 17;
  EXPECT_FALSE(s.configure(o));
  o = ScanOptions{};
  o.nodes[0] = true;
  EXPECT_FALSE(s.configure(o));
  o = ScanOptions{};
  o.sdo_timeout_us = 0;
  EXPECT_FALSE(s.configure(o));
  EXPECT_TRUE(s.configure(ScanOptions{}));
  EXPECT_TRUE(s.options().nodes[127]);  // none chosen: 1..127
}

}  // namespace tissueq::hal_can::test
