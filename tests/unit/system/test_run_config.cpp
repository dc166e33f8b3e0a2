// The run configuration loader: every shipped config loads (so they never
// rot) and bad files give one line "file:line: field: what".
#include <gtest/gtest.h>

#include <string>

#include "run_config_errors.hpp"
#include "tissueq/system/run_config.hpp"

using tissueq::system::ArmBackend;
using tissueq::system::CameraBackend;
using tissueq::system::load_run_config;
using tissueq::system::parse_run_config;
using tissueq::system::PolicyMode;
using tissueq::system::RunConfigError;

using tissueq::system::testing::error_of;

namespace {

const std::string& kDir = tissueq::system::testing::kConfigsDir;

const char* kCanArm = R"(scene: s.yaml
arm:
  backend: can
  iface: vcan0
  period_us: 2000
  axes:
    - { node: 1 }
    - { node: 2 }
    - { node: 3 }
    - { node: 4 }
camera: { backend: sim }
)";

}  // namespace

TEST(RunConfig, RobotVcanLoads) {
  const auto c = load_run_config(kDir + "robot-vcan.yaml");
  EXPECT_EQ(c.arm.backend, ArmBackend::kCan);
  EXPECT_EQ(c.arm.iface, "vcan0");
  EXPECT_EQ(c.arm.can.period_us, 10000u);
  EXPECT_EQ(c.realtime.period_us, 10000u);  // the SYNC period
  for (std::size_t a = 0; a < 4; ++a) EXPECT_EQ(c.arm.can.axes[a].node, a + 1);
  // 0 counts at the rest points (36, 48) and (60, 48) mm.
  EXPECT_EQ(c.arm.can.axes[0].offset_counts, -36000);
  EXPECT_EQ(c.arm.can.axes[2].offset_counts, -60000);
  EXPECT_EQ(c.camera.backend, CameraBackend::kSim);
  EXPECT_EQ(c.policy.mode, PolicyMode::kGreedy);
  EXPECT_EQ(c.scene, std::string(TISSUEQ_SOURCE_DIR) + "/scenes/c1.yaml");
}

TEST(RunConfig, RobotExampleLoads) {
  const auto c = load_run_config(kDir + "robot-example.yaml");
  EXPECT_EQ(c.arm.iface, "can0");
  EXPECT_EQ(c.arm.can.period_us, 2000u);
  EXPECT_EQ(c.arm.can.axes[2].sign, -1);
  EXPECT_EQ(c.camera.backend, CameraBackend::kV4l2);
  EXPECT_EQ(c.camera.source, "/dev/video0");
  ASSERT_TRUE(c.camera.initial_ttp_px.has_value());
  EXPECT_EQ((*c.camera.initial_ttp_px)[1][0], 350.0);
  EXPECT_EQ(c.realtime.cpu, 2);
  EXPECT_TRUE(c.realtime.require_realtime);
  EXPECT_EQ(c.policy.actions, 200);
  EXPECT_EQ(c.policy.file, std::string(TISSUEQ_SOURCE_DIR) + "/policy.json");
  EXPECT_EQ(c.arm.can.master_node, 127u);
  EXPECT_EQ(c.arm.can.master_heartbeat_ms, 10u);
  EXPECT_EQ(c.arm.can.master_heartbeat_timeout_ms, 0u);
}

TEST(RunConfig, MasterHeartbeatFields) {
  std::string t = kCanArm;
  t.replace(t.find("  axes:"), 7,
            "  master_node: 100\n  master_heartbeat_ms: 5\n  master_heartbeat_timeout_ms: 80\n"
            "  axes:");
  const auto c = parse_run_config(t, "/cfg/ok.yaml");
  EXPECT_EQ(c.arm.can.master_node, 100u);
  EXPECT_EQ(c.arm.can.master_heartbeat_ms, 5u);
  EXPECT_EQ(c.arm.can.master_heartbeat_timeout_ms, 80u);
  t = kCanArm;
  t.replace(t.find("  axes:"), 7, "  master_node: 3\n  axes:");
  EXPECT_EQ(error_of(t),
            "/cfg/bad.yaml:6: arm.master_node: node 3 is arm.axes[2]'s id: the master's heartbeat "
            "needs its own");
  t = kCanArm;
  t.replace(t.find("  axes:"), 7, "  master_node: 200\n  axes:");
  EXPECT_EQ(error_of(t), "/cfg/bad.yaml:6: arm.master_node: expected 1..127, got 200");
}

TEST(RunConfig, SimC1Loads) {
  const auto c = load_run_config(kDir + "sim-c1.yaml");
  EXPECT_EQ(c.arm.backend, ArmBackend::kSim);
  EXPECT_EQ(c.camera.backend, CameraBackend::kSim);
  EXPECT_EQ(c.realtime.period_us, 1000u);
  EXPECT_DOUBLE_EQ(c.camera.fps, 30.0);
}

TEST(RunConfig, MinimalCanConfigTakesTheDefaults) {
  const auto c = parse_run_config(kCanArm, "/cfg/ok.yaml");
  EXPECT_EQ(c.scene, "/cfg/s.yaml");  // relative to the config's folder
  EXPECT_EQ(c.arm.can.heartbeat_ms, 20u);
  EXPECT_EQ(c.arm.can.max_missed_tpdo, 2u);
  EXPECT_DOUBLE_EQ(c.arm.can.axes[3].counts_per_m, 1.0e6);
  EXPECT_EQ(c.realtime.priority, 80);
  EXPECT_TRUE(c.realtime.lock_memory);
}

TEST(RunConfig, ErrorLinesNameFileLineAndField) {
  EXPECT_EQ(error_of("scene: s.yaml\narm: { backend: sim }\n"),
            "/cfg/bad.yaml:1: camera: missing");  // the mapping it is missing from
  EXPECT_EQ(error_of("scene: s.yaml\narm: { backend: sim }\ncamera: { backend: webcam }\n"),
            "/cfg/bad.yaml:3: camera.backend: expected sim, v4l2, video or images, got 'webcam'");
  EXPECT_EQ(error_of("scene: s.yaml\narm: { backend: sim }\ncamera: { backend: sim }\nfoo: 1\n"),
            "/cfg/bad.yaml:4: foo: unknown field");
  // Found by fuzz_run_config: a key holding a newline or a NUL stays one line.
  EXPECT_EQ(
      error_of(
          "scene: s.yaml\narm: { backend: sim }\ncamera: { backend: sim, \"ba\\nck\\0\": 1 }\n"),
      "/cfg/bad.yaml:3: camera.ba\\nck\\x00: unknown field");
  std::string t = kCanArm;
  t.replace(t.find("{ node: 3 }"), 11, "{ node: 3, sign: 2 }");
  EXPECT_EQ(error_of(t), "/cfg/bad.yaml:9: arm.axes[2].sign: expected -1..1, got 2");
  t = kCanArm;
  t.replace(t.find("{ node: 4 }"), 11, "{ node: 2 }");
  EXPECT_EQ(error_of(t), "/cfg/bad.yaml:10: arm.axes[3].node: node 2 already used by arm.axes[1]");
  t = kCanArm;
  t.replace(t.find("    - { node: 4 }\n"), 18, "");
  EXPECT_EQ(
      error_of(t),
      "/cfg/bad.yaml:7: arm.axes: expected a list of 4 axes (grasper 1 x, y, grasper 2 x, y)");
  t = kCanArm;
  t.replace(t.find("{ node: 1 }"), 11, "{ node: 1, min_m: 0.1, max_m: 0.05 }");
  EXPECT_EQ(error_of(t), "/cfg/bad.yaml:7: arm.axes[0]: min_m must be below max_m");
  EXPECT_EQ(error_of("scene: s.yaml\narm: { backend: sim }\ncamera: { backend: v4l2, device: "
                     "/dev/video0 }\n"),
            "/cfg/bad.yaml:3: camera.initial_ttp_px: missing: a real camera needs the TTPs' "
            "pixels in the first frame");
  EXPECT_EQ(
      error_of("scene: s.yaml\narm: { backend: sim, iface: can0 }\ncamera: { backend: sim }\n"),
      "/cfg/bad.yaml:2: arm.iface: only for backend can");
  EXPECT_EQ(error_of("scene: [1\n"), error_of("scene: [1\n"));  // deterministic
  EXPECT_EQ(error_of("scene: [1\n").rfind("/cfg/bad.yaml:", 0), 0u);
  EXPECT_NE(error_of("scene: [1\n").find("(yaml)"), std::string::npos);
}

TEST(RunConfig, BusLoadAboveTheBudgetIsRefused) {
  std::string t = kCanArm;
  t.replace(t.find("period_us: 2000"), 15, "period_us: 1000");
  // Four CSP axes at 1 kHz on 1 Mbit/s: 97.5 % worst case, above 70 %.
  const std::string e = error_of(t);
  EXPECT_EQ(e.rfind("/cfg/bad.yaml:5: arm.period_us: ", 0), 0u) << e;
  EXPECT_NE(e.find("97.5"), std::string::npos) << e;
}

TEST(RunConfig, RealtimePeriodMustBeTheSyncPeriod) {
  std::string t = std::string(kCanArm) + "realtime: { period_us: 1000 }\n";
  EXPECT_EQ(error_of(t),
            "/cfg/bad.yaml:12: realtime.period_us: must equal arm.period_us (2000 us): the servo "
            "cycle is the SYNC period");
}

TEST(RunConfig, PolicySection) {
  const std::string base = "scene: s.yaml\narm: { backend: sim }\ncamera: { backend: sim }\n";
  const auto c =
      parse_run_config(base + "policy: { mode: train, seed: 3, episodes: 2, actions: 50 }\n", "x");
  EXPECT_EQ(c.policy.mode, PolicyMode::kTrain);
  EXPECT_EQ(c.policy.seed, 3u);
  EXPECT_EQ(c.policy.episodes, 2);
  EXPECT_EQ(c.policy.actions, 50);
  EXPECT_EQ(error_of(base + "policy: { mode: greedy, episodes: 2 }\n"),
            "/cfg/bad.yaml:4: policy.episodes: only for mode train (greedy runs one episode)");
  EXPECT_EQ(error_of(base + "policy: { mode: explore }\n"),
            "/cfg/bad.yaml:4: policy.mode: expected greedy or train, got 'explore'");
  EXPECT_EQ(error_of(base + "realtime: { lock_memory: maybe }\n"),
            "/cfg/bad.yaml:4: realtime.lock_memory: expected true or false, got 'maybe'");
}

TEST(RunConfig, MissingFileIsOneLine) {
  try {
    (void)load_run_config("/nonexistent/run.yaml");
    FAIL();
  } catch (const RunConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/run.yaml:0: (file): cannot be read: No such file or directory");
  }
}

TEST(RunConfig, InteropFields) {
  std::string t = kCanArm;
  t.replace(t.find("{ node: 2 }"), 11,
            "{ node: 2, expect: { vendor_id: 0x000000FB, product_code: 1234 } }");
  t.replace(t.find("  axes:"), 7,
            "  allow_sync_only: true\n  require_drive_supervision: true\n"
            "  axes:");
  const auto c = parse_run_config(t, "/cfg/ok.yaml");
  EXPECT_TRUE(c.arm.can.allow_sync_only);
  EXPECT_TRUE(c.arm.can.require_drive_supervision);
  EXPECT_EQ(c.arm.can.axes[1].expect.vendor_id, 0xFBu);
  EXPECT_EQ(c.arm.can.axes[1].expect.product_code, 1234u);
  EXPECT_FALSE(c.arm.can.axes[1].expect.revision.has_value());
  EXPECT_FALSE(c.arm.can.axes[0].expect.vendor_id.has_value());  // never by default
  const auto d = parse_run_config(kCanArm, "/cfg/ok.yaml");
  EXPECT_FALSE(d.arm.can.allow_sync_only);
  EXPECT_FALSE(d.arm.can.require_drive_supervision);
  t = kCanArm;
  t.replace(t.find("{ node: 3 }"), 11, "{ node: 3, expect: { serial: 1 } }");
  EXPECT_EQ(error_of(t), "/cfg/bad.yaml:9: arm.axes[2].expect.serial: unknown field");
  t = kCanArm;
  t.replace(t.find("{ node: 3 }"), 11, "{ node: 3, expect: { revision: 0x1FFFFFFFF } }");
  EXPECT_EQ(error_of(t),
            "/cfg/bad.yaml:9: arm.axes[2].expect.revision: expected a 32-bit unsigned number "
            "(decimal or 0x hex), got '0x1FFFFFFFF'");
}
