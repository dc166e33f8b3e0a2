// `tissueq can scan` output (table, verdict text, JSON) from a scan of in-process drives.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "../hal_can/scan_rig.hpp"
#include "can_scan_output.hpp"

namespace hc = tissueq::hal_can;
using tissueq::hal_can::test::FakeNode;
using tissueq::hal_can::test::ScanRig;

namespace {
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST(CanScanOutput, TableVerdictAndJson) {
  ScanRig rig;
  rig.add(1, 100);
  FakeNode& b = rig.add(3, 100);
  b.values[FakeNode::key(0x6502, 0)] = 0x2D;
  b.name = "servo 3 of four";
  hc::ScanOptions o = hc::test::nodes_1_to(4);
  ASSERT_EQ(rig.run(o, 1000), hc::BusScanner::Phase::kDone);
  const hc::BusScanner& s = *rig.scanner;

  const std::string t1 = tissueq::cli::scan_table(*s.node(1));
  EXPECT_TRUE(contains(t1, "node 1: boot-up heard, heartbeat every 100 ms, NMT pre-operational"))
      << t1;
  EXPECT_TRUE(contains(t1, "  0x1000:0  device type            0x00020192")) << t1;
  EXPECT_TRUE(
      contains(t1,
               "  0x6502:0  supported drive modes  abort 0x06020000 (object does not exist in the "
               "object dictionary)"))
      << t1;
  EXPECT_TRUE(contains(t1,
                       "  RPDO1  0x00000201   1               abort 0x06090011 6040:0/16 "
                       "607A:0/32"))
      << t1;
  const std::string t3 = tissueq::cli::scan_table(*s.node(3));
  EXPECT_TRUE(contains(t3, "device name            \"servo 3 of four\"")) << t3;

  hc::ScanPlan plan;  // nodes 1..4
  hc::ScanVerdict v;
  hc::judge(s, plan, v);
  const std::string text = tissueq::cli::verdict_text(v, "arm.yaml");
  EXPECT_TRUE(contains(text, "with arm.yaml: tissueq run will NOT start\n")) << text;
  EXPECT_TRUE(contains(text, "  node 1 (arm.axes[0]): will start\n")) << text;
  EXPECT_TRUE(contains(text, "  node 3: 0x6502 has no CSP bit (modes 0x0000002D)")) << text;
  EXPECT_TRUE(contains(text, "  node 2 (arm.axes[1]): not found on the bus")) << text;

  const nlohmann::json j = tissueq::cli::scan_json(s, "vcan0", &v, "arm.yaml");
  EXPECT_EQ(j["iface"], "vcan0");
  EXPECT_EQ(j["found"], 2);
  EXPECT_EQ(j["silent"], 2);
  EXPECT_EQ(j["nodes_probed"].size(), 4u);
  ASSERT_EQ(j["nodes"].size(), 2u);
  const nlohmann::json& n3 = j["nodes"][1];
  EXPECT_EQ(n3["node"], 3);
  EXPECT_EQ(n3["device_name"], "servo 3 of four");
  EXPECT_EQ(n3["heartbeat_interval_ms"], 100.0);
  EXPECT_EQ(n3["nmt_state"], "pre-operational");
  bool saw_abort = false;
  for (const auto& obj : j["nodes"][0]["objects"]) {
    if (obj["index"] == "0x6502") {
      EXPECT_EQ(obj["status"], "aborted");
      EXPECT_EQ(obj["abort_code"], "0x06020000");
      saw_abort = true;
    }
  }
  EXPECT_TRUE(saw_abort);
  EXPECT_EQ(j["verdict"]["will_start"], false);
  EXPECT_EQ(j["verdict"]["nodes"][2]["node"], 3);
  EXPECT_EQ(j["verdict"]["nodes"][2]["axis"], 2);
  EXPECT_TRUE(j["verdict"]["nodes"][0]["notes"].is_array());
  EXPECT_TRUE(tissueq::cli::scan_json(s, "vcan0", nullptr, "")["verdict"].is_null());
}

TEST(CanScanOutput, TheEdsEachNodesPlanFollowsIsPrinted) {
  auto v = std::make_unique<hc::ScanVerdict>();
  v->count = 2;
  v->will_start = true;
  v->nodes[0].node = 1;
  v->nodes[0].axis = 0;
  v->nodes[0].will_start = true;
  std::snprintf(v->nodes[0].eds, sizeof v->nodes[0].eds, "drives/x.eds");
  std::snprintf(v->nodes[0].notes, sizeof v->nodes[0].notes, "EDS drives/x.eds: a note");
  v->nodes[1].node = 2;
  v->nodes[1].axis = 1;
  v->nodes[1].will_start = true;
  const std::string text = tissueq::cli::verdict_text(*v, "arm.yaml");
  EXPECT_TRUE(contains(text,
                       "  node 1 (arm.axes[0]): will start\n"
                       "      plan from EDS drives/x.eds\n"
                       "      EDS drives/x.eds: a note\n"
                       "  node 2 (arm.axes[1]): will start\n"))
      << text;
  ScanRig rig;
  ASSERT_EQ(rig.run(hc::test::nodes_1_to(2), 1000), hc::BusScanner::Phase::kDone);
  const nlohmann::json j = tissueq::cli::scan_json(*rig.scanner, "vcan0", v.get(), "arm.yaml");
  EXPECT_EQ(j["verdict"]["nodes"][0]["eds"], "drives/x.eds");
  EXPECT_TRUE(j["verdict"]["nodes"][1]["eds"].is_null());
}

#if __has_include("tissueq/firmware_if/personality.hpp")
// With dev/interop's personalities: a four-personality bus, scanned and judged
// (the output docs/hal_can.md shows; run with --gtest_filter=*FourPersonality*).
#include <cstdio>

#include "tissueq/firmware_if/personality.hpp"
TEST(CanScanOutput, FourPersonalityBus) {
  namespace fi = tissueq::firmware_if;
  ScanRig rig;
  const char* names[] = {"full", "minimal", "no-csp", "boots-in-fault"};
  for (std::uint8_t n = 1; n <= 4; ++n) {
    fi::DriveConfig c;
    c.node = n;
    c.heartbeat_ms = 100;
    ASSERT_TRUE(fi::parse_personality(names[n - 1], c.personality));
    rig.add(c);
  }
  ASSERT_EQ(rig.run(hc::test::nodes_1_to(127), 1000), hc::BusScanner::Phase::kDone);
  const hc::BusScanner& s = *rig.scanner;
  hc::ScanPlan plan;
  hc::ScanVerdict v;
  hc::judge(s, plan, v);  // CanArmConfig's default: no SYNC-only drive allowed
  EXPECT_EQ(std::string(v.nodes[1].reason).rfind("node 2: no 0x60C2 interpolation time period", 0),
            0u)
      << v.nodes[1].reason;
  plan.arm.allow_sync_only = true;  // as configs/robot-vcan.yaml
  hc::judge(s, plan, v);
  for (std::size_t i = 0; i < s.found(); ++i)
    std::printf("%s\n", tissueq::cli::scan_table(s.report(i)).c_str());
  const std::string text =
      tissueq::cli::verdict_text(v, "a config with nodes 1-4 and allow_sync_only");
  std::printf("%s", text.c_str());
  EXPECT_FALSE(v.will_start);
  EXPECT_TRUE(v.nodes[0].will_start && v.nodes[1].will_start && v.nodes[3].will_start) << text;
  EXPECT_STREQ(v.nodes[2].reason,
               "node 3: 0x6502 has no CSP bit (modes 0x00000065): this drive cannot run tissueq "
               "(needs mode 8, cyclic synchronous position)");
  EXPECT_TRUE(contains(v.nodes[1].notes, "0x1018 sub 2, 3, 4 absent")) << v.nodes[1].notes;
  EXPECT_TRUE(contains(v.nodes[3].notes, "statusword 0x0218: in fault now")) << v.nodes[3].notes;
  EXPECT_STREQ(s.node(4)->device_name, fi::kDeviceName);  // segmented upload
  EXPECT_EQ(rig.allocations, 0u);
}
#endif
