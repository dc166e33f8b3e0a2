// `tissueq can scan --config` with arm.axes[].eds: the verdict follows the
// EDS-driven plan of `tissueq run`. Each case scans in-process drives
// (ScanRig) and starts CanMaster on the same drives with the same files
// (Rig): the verdict says "will start" exactly when the run starts, and an
// EDS refusal is the run's own line.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "interop_rig.hpp"
#include "scan_rig.hpp"
#include "tissueq/firmware_if/eds.hpp"
#include "tissueq/hal_can/scan_verdict.hpp"

namespace tissueq::hal_can::test {
namespace {

namespace eds = tissueq::firmware_if::eds;
using P = fi::Personality;
using Files = std::array<std::string, 4>;  // "" = no EDS for that axis

std::string path(const std::string& name) {
  return std::string(TISSUEQ_SOURCE_DIR) + "/firmware_if/eds/" + name + ".eds";
}

std::string read_text(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Axis a gets `text` parsed for node a + 1, named `source`.
void give(CanArmConfig& cfg, std::size_t a, const std::string& text, const std::string& source) {
  const eds::EdsLoad l = eds::parse_eds(text, source, static_cast<std::uint8_t>(a + 1));
  ASSERT_TRUE(l.ok) << l.error;
  set_axis_eds(cfg.axes[a].eds, eds::make_drive_facts(l.eds), source.c_str());
}

void give_files(CanArmConfig& cfg, const Files& files) {
  for (std::size_t a = 0; a < 4; ++a)
    if (!files[a].empty()) give(cfg, a, read_text(path(files[a])), path(files[a]));
}

struct Outcome {
  std::unique_ptr<ScanVerdict> verdict = std::make_unique<ScanVerdict>();
  CanMaster::Phase run = CanMaster::Phase::kIdle;
  std::string failure;  // CanMaster's line when the run failed
};

// Scans drives of `ps` judged against `cfg`, and starts CanMaster with `cfg`
// on fresh drives of the same personalities.
Outcome scan_and_run(const Personalities& ps, const CanArmConfig& cfg) {
  Outcome o;
  ScanRig rig;
  for (std::uint8_t n = 1; n <= 4; ++n) {
    fi::DriveConfig c;
    c.node = n;
    c.personality = ps[n - 1u];
    rig.add(c);
  }
  ScanOptions opt = nodes_1_to(8);
  opt.listen_us = 100000;
  EXPECT_EQ(rig.run(opt, 1000), BusScanner::Phase::kDone);
  ScanPlan plan;
  plan.arm = cfg;
  judge(*rig.scanner, plan, *o.verdict);
  auto r = make_rig(ps);
  r->cfg = cfg;
  o.run = r->startup();
  o.failure = r->m.failure_text();
  return o;
}

bool has(const char* text, const std::string& part) {
  return std::string(text).find(part) != std::string::npos;
}

}  // namespace

TEST(ScanVerdictEds, EveryPersonalityWithItsOwnFileIsJudgedAsTheRunEndsUp) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(P::kCount); ++i) {
    const auto p = static_cast<P>(i);
    for (bool sync_only : {true, false}) {
      SCOPED_TRACE(std::string(fi::to_string(p)) + (sync_only ? " sync-only" : ""));
      CanArmConfig cfg;
      cfg.allow_sync_only = sync_only;
      give_files(cfg, {fi::to_string(p), "full", "full", "full"});
      const Personalities ps = {p, P::kFull, P::kFull, P::kFull};
      const Outcome o = scan_and_run(ps, cfg);
      const NodeVerdict& v = o.verdict->nodes[0];
      std::printf("[scan-eds] %s%s: verdict %s, run %s\n", fi::to_string(p),
                  sync_only ? " (allow_sync_only)" : "", v.will_start ? "will start" : "refused",
                  o.run == CanMaster::Phase::kRunning ? "running" : "failed");
      EXPECT_EQ(v.will_start, o.run == CanMaster::Phase::kRunning)
          << v.reason << " | " << o.failure;
      EXPECT_EQ(o.verdict->will_start, o.run == CanMaster::Phase::kRunning);
      EXPECT_STREQ(v.eds, path(fi::to_string(p)).c_str());
      for (std::size_t a = 1; a < 4; ++a) EXPECT_TRUE(o.verdict->nodes[a].will_start);
      if (o.failure.rfind("start-up (eds): ", 0) == 0) {  // refused by the file: the same line
        EXPECT_EQ("start-up (eds): " + std::string(v.reason), o.failure);
      }
    }
  }
}

TEST(ScanVerdictEds, NoCspFileRefusesWithTheRunsLineEvenWhenTheDriveIsAbsent) {
  CanArmConfig cfg;
  give_files(cfg, {"", "no-csp", "", ""});
  const Outcome o = scan_and_run({P::kFull, P::kFull, P::kFull, P::kFull}, cfg);
  ASSERT_EQ(o.run, CanMaster::Phase::kFailed);
  EXPECT_EQ("start-up (eds): " + std::string(o.verdict->nodes[1].reason), o.failure);
  EXPECT_TRUE(has(o.verdict->nodes[1].reason, "0x6502 has no CSP bit (modes 0x00000065) in EDS "));
  // The file also disagrees with this (full) drive, which has no 0x6502.
  EXPECT_TRUE(has(o.verdict->nodes[1].notes, "declared in EDS " + path("no-csp") +
                                                 " but the node aborts reading them: 0x6502:0"))
      << o.verdict->nodes[1].notes;
  // Not on the bus at all: the file's refusal still comes first, as in the run.
  ScanRig rig;
  rig.add(1);
  ASSERT_EQ(rig.run(nodes_1_to(2), 1000), BusScanner::Phase::kDone);
  ScanPlan plan;
  plan.arm = cfg;
  auto v = std::make_unique<ScanVerdict>();
  judge(*rig.scanner, plan, *v);
  EXPECT_STREQ(v->nodes[1].reason, o.verdict->nodes[1].reason);
  EXPECT_TRUE(has(v->nodes[2].reason, "node 3 (arm.axes[2]): not scanned"));
}

TEST(ScanVerdictEds, AFileWithoutAnObjectTheDriveHasChangesTheVerdictAsItChangesTheRun) {
  // Full drives; axis 2 is given write-only-mode.eds (no 0x60C2, 0x1018 sub
  // 0-1): the run leaves 0x60C2 unused, so without arm.allow_sync_only it
  // refuses; without the file both start.
  CanArmConfig cfg;
  cfg.allow_sync_only = false;
  const Personalities full = {P::kFull, P::kFull, P::kFull, P::kFull};
  const Outcome plain = scan_and_run(full, cfg);
  EXPECT_EQ(plain.run, CanMaster::Phase::kRunning) << plain.failure;
  EXPECT_TRUE(plain.verdict->will_start) << plain.verdict->nodes[1].reason;
  give_files(cfg, {"", "write-only-mode", "", ""});
  const Outcome o = scan_and_run(full, cfg);
  EXPECT_EQ(o.run, CanMaster::Phase::kFailed);
  EXPECT_TRUE(has(o.failure.c_str(), "0x60C2:2")) << o.failure;
  const NodeVerdict& v = o.verdict->nodes[1];
  EXPECT_FALSE(v.will_start);
  EXPECT_EQ(std::string(v.reason),
            "node 2: no 0x60C2 interpolation time period (0x60C2:2 answers on the bus, but EDS " +
                path("write-only-mode") +
                ": 0x60C2:2 is not in the EDS): set arm.allow_sync_only: true (the drive then "
                "interpolates over the SYNC period) or use a drive with 0x60C2");
  EXPECT_TRUE(has(v.notes, "answered on the bus but not in EDS " + path("write-only-mode") +
                               " (tissueq run leaves them unused): 0x1018:2, 0x1018:3, 0x1018:4, "
                               "0x60C2:1, 0x60C2:2"))
      << v.notes;
  // An identity pin on an entry the file lacks: refused by both.
  cfg.allow_sync_only = true;
  cfg.axes[1].expect.product_code = 0x54510402;
  const Outcome pin = scan_and_run(full, cfg);
  EXPECT_EQ(pin.run, CanMaster::Phase::kFailed);
  EXPECT_EQ(std::string(pin.verdict->nodes[1].reason),
            "node 2: 0x1018:2 product code is not in EDS " + path("write-only-mode") +
                " but arm.axes[1].expect.product_code is set (tissueq run reads only what the EDS "
                "declares)");
}

TEST(ScanVerdictEds, FixedMappingIsJudgedOnTheDeclaredPdos) {
  CanArmConfig cfg;
  give_files(cfg, {"fixed-mapping", "fixed-mapping", "", ""});
  // Node 1 is the fixed-mapping drive its file describes; node 2 a full drive
  // given that file: the run reads back only the declared RPDO3, which this
  // drive leaves empty, and refuses; so does the verdict.
  const Outcome o = scan_and_run({P::kFixedMapping, P::kFull, P::kFull, P::kFull}, cfg);
  EXPECT_EQ(o.run, CanMaster::Phase::kFailed);
  const NodeVerdict& good = o.verdict->nodes[0];
  EXPECT_TRUE(good.will_start) << good.reason;
  EXPECT_TRUE(has(good.notes, "EDS " + path("fixed-mapping") +
                                  ": RPDO1 not re-mapped (0x1400:1 is read-only (ro) in the EDS): "
                                  "RPDO3 used as the drive has it"))
      << good.notes;
  EXPECT_TRUE(has(good.notes, "TPDO3 used as the drive has it")) << good.notes;
  const NodeVerdict& bad = o.verdict->nodes[1];
  EXPECT_FALSE(bad.will_start);
  EXPECT_EQ(std::string(bad.reason),
            "node 2: EDS " + path("fixed-mapping") +
                " rules out re-mapping RPDO1 (0x1400:1 is read-only (ro) in the EDS) and no RPDO3 "
                "(the one the EDS declares with them) carries 6040+607A now: the cycle needs them "
                "in one RPDO; change: the drive's PDO set (its tool or DCF), or arm.axes[].eds if "
                "the file is not this drive's");
  EXPECT_TRUE(has(o.failure.c_str(), "drive 2")) << o.failure;
}

TEST(ScanVerdictEds, AReadOnlyHeartbeatInTheFileIsTheRunsRefusal) {
  std::string text = read_text(path("full"));
  const std::size_t at = text.find("[1017]");
  ASSERT_NE(at, std::string::npos);
  text.replace(text.find("AccessType=rw", at), 13, "AccessType=ro");
  CanArmConfig cfg;
  give(cfg, 3, text, "ro-heartbeat.eds");
  const Outcome o = scan_and_run({P::kFull, P::kFull, P::kFull, P::kFull}, cfg);
  ASSERT_EQ(o.run, CanMaster::Phase::kFailed);
  EXPECT_EQ("start-up (eds): " + std::string(o.verdict->nodes[3].reason), o.failure);
  EXPECT_FALSE(o.verdict->will_start);
  EXPECT_TRUE(o.verdict->nodes[0].will_start);
}

}  // namespace tissueq::hal_can::test
