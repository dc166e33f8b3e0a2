#include <gtest/gtest.h>

#include <map>
#include <string>

#include "options.hpp"

namespace fi = tissueq::firmware_if;
using tissueq::cli::UsageError;
using tissueq::drive_emu::apply_fault;
using tissueq::drive_emu::parse_nodes;

TEST(DriveEmuOptions, NodeLists) {
  EXPECT_EQ(parse_nodes("1-4"), (std::vector<std::uint8_t>{1, 2, 3, 4}));
  EXPECT_EQ(parse_nodes("5,1,3-4"), (std::vector<std::uint8_t>{1, 3, 4, 5}));
  EXPECT_EQ(parse_nodes("127"), (std::vector<std::uint8_t>{127}));
  EXPECT_THROW(parse_nodes("0"), UsageError);
  EXPECT_THROW(parse_nodes("128"), UsageError);
  EXPECT_THROW(parse_nodes("4-1"), UsageError);
  EXPECT_THROW(parse_nodes("a"), UsageError);
  EXPECT_THROW(parse_nodes(""), UsageError);
  EXPECT_THROW(parse_nodes("1,"), UsageError);
  // A node given twice is refused, not merged (issue 15: `--nodes 1,1` passed).
  EXPECT_THROW(parse_nodes("1,1"), UsageError);
  EXPECT_THROW(parse_nodes("1-3,2"), UsageError);
  EXPECT_THROW(parse_nodes("5,1,3-4,1"), UsageError);
}

TEST(DriveEmuOptions, FaultSpecs) {
  std::map<std::uint8_t, fi::FaultPlan> p{{1, {}}, {2, {}}};
  apply_fault("heartbeat-stop:2", p);
  EXPECT_TRUE(p[2].stop_heartbeat);
  EXPECT_FALSE(p[1].stop_heartbeat);
  EXPECT_EQ(p[2].stop_heartbeat_after_syncs, 0u);
  apply_fault("heartbeat-stop:1:150", p);
  EXPECT_TRUE(p[1].stop_heartbeat);
  EXPECT_EQ(p[1].stop_heartbeat_after_syncs, 150u);
  apply_fault("emcy:1:0x8611:7", p);
  EXPECT_EQ(p[1].emcy_code, 0x8611);
  EXPECT_EQ(p[1].emcy_after_syncs, 7u);
  apply_fault("sdo-abort:1:0x6060:0x08000022", p);
  EXPECT_TRUE(p[1].abort_sdo);
  EXPECT_EQ(p[1].abort_index, 0x6060);
  EXPECT_EQ(p[1].abort_code, 0x08000022u);
  apply_fault("drop-tpdo:2:3", p);
  EXPECT_EQ(p[2].drop_tpdo_every, 3u);
  apply_fault("delay-tpdo:2:1500", p);
  EXPECT_EQ(p[2].delay_tpdo_us, 1500u);
  apply_fault("malformed:1", p);
  EXPECT_TRUE(p[1].malformed);
  EXPECT_THROW(apply_fault("malformed:3", p), UsageError);  // not in --nodes
  EXPECT_THROW(apply_fault("emcy:1:0", p), UsageError);
  EXPECT_THROW(apply_fault("emcy:1", p), UsageError);
  EXPECT_THROW(apply_fault("drop-tpdo:1:0", p), UsageError);
  EXPECT_THROW(apply_fault("explode:1", p), UsageError);
  EXPECT_THROW(apply_fault("heartbeat-stop:1:2:3", p), UsageError);  // N[:SYNCS] only
  try {
    apply_fault("emcy:1:zz", p);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'zz'"), std::string::npos) << e.what();
  }
}

TEST(DriveEmuOptions, RunTimeTpdoLossAndFaultAtStart) {
  std::map<std::uint8_t, fi::FaultPlan> p{{1, {}}, {4, {}}};
  apply_fault("drop-tpdo:4:1:200", p);
  EXPECT_EQ(p[4].drop_tpdo_every, 1u);
  EXPECT_EQ(p[4].drop_tpdo_after_syncs, 200u);
  apply_fault("drop-tpdo:1:2", p);
  EXPECT_EQ(p[1].drop_tpdo_after_syncs, 0u);
  apply_fault("fault-at-start:1:0x7500", p);
  EXPECT_EQ(p[1].fault_at_start, 0x7500);
  EXPECT_THROW(apply_fault("fault-at-start:1", p), UsageError);
  EXPECT_THROW(apply_fault("fault-at-start:1:0", p), UsageError);
  EXPECT_THROW(apply_fault("drop-tpdo:1:1:2:3", p), UsageError);
}

TEST(DriveEmuOptions, ProfileSpecs) {
  using fi::Personality;
  using tissueq::drive_emu::apply_profile;
  std::map<std::uint8_t, Personality> p{
      {1, Personality::kFull}, {2, Personality::kFull}, {3, Personality::kFull}};
  apply_profile("minimal", p);
  for (const auto& [n, q] : p) EXPECT_EQ(q, Personality::kMinimal) << int(n);
  apply_profile("1:strict-remap,3:no-csp", p);
  EXPECT_EQ(p[1], Personality::kStrictRemap);
  EXPECT_EQ(p[2], Personality::kMinimal);
  EXPECT_EQ(p[3], Personality::kNoCsp);
  apply_profile("2:fixed-mapping", p);
  EXPECT_EQ(p[2], Personality::kFixedMapping);
  EXPECT_THROW(apply_profile("epos4", p), UsageError);
  EXPECT_THROW(apply_profile("4:minimal", p), UsageError);  // not in --nodes
  EXPECT_THROW(apply_profile("1:bogus", p), UsageError);
  EXPECT_THROW(apply_profile("1:minimal,2", p), UsageError);
  try {
    apply_profile("x", p);
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("ms-period"), std::string::npos) << e.what();
  }
}
