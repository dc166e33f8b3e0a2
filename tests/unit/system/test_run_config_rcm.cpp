// arm.kinematics (rcm) in the run configuration: the six-drive configs load,
// the axes' count and units follow the kinematics, and a period the bus
// cannot carry is refused naming the period that would work.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "run_config_errors.hpp"
#include "tissueq/system/run_config.hpp"

using tissueq::system::load_run_config;
using tissueq::system::parse_run_config;
using tissueq::system::RunConfigError;
namespace kin = tissueq::kinematics;

using tissueq::system::testing::edit;
using tissueq::system::testing::error_of;

namespace {

const std::string& kDir = tissueq::system::testing::kConfigsDir;

const char* kRcm = R"(scene: s.yaml
arm:
  backend: can
  iface: vcan0
  period_us: 2500
  kinematics:
    type: rcm
    instruments:
      - { port_m: [0.006, 0.048, 0.062], plane_z_m: 0.002, yaw_deg: [-60, 60] }
      - { port_m: [0.090, 0.048, 0.062], plane_z_m: 0.002 }
  axes:
    - { node: 1, counts_per_rad: 100000, min_rad: -1.0, max_rad: 1.0 }
    - { node: 2, counts_per_rad: 100000 }
    - { node: 3, counts_per_m: 1000000, min_m: 0.02, max_m: 0.2 }
    - { node: 4, counts_per_rad: 100000 }
    - { node: 5, counts_per_rad: 100000 }
    - { node: 6, counts_per_m: 1000000, min_m: 0.02, max_m: 0.2 }
camera: { backend: sim }
)";

}  // namespace

TEST(RunConfigRcm, RobotRcmVcanLoadsWithSixDrives) {
  const auto c = load_run_config(kDir + "robot-rcm-vcan.yaml");
  EXPECT_EQ(c.arm.can.axis_count, 6);
  EXPECT_EQ(c.arm.can.kinematics.mode, kin::Mode::kRcm);
  EXPECT_DOUBLE_EQ(c.arm.can.kinematics.graspers[1].instrument.port_m.x, 0.090);
  EXPECT_NEAR(c.arm.can.kinematics.graspers[0].instrument.limits.yaw_max_rad, M_PI / 3, 1e-12);
  EXPECT_EQ(c.arm.can.axes[5].node, 6);
  EXPECT_DOUBLE_EQ(c.arm.can.axes[3].counts_per_m, 1e5);  // counts per radian
  EXPECT_EQ(c.arm.can.axes[3].offset_counts, 46365);
}

TEST(RunConfigRcm, TheRavenClassExampleLoads) {
  const auto c = load_run_config(kDir + "robot-rcm-example.yaml");
  EXPECT_EQ(c.arm.can.axis_count, 6);
  EXPECT_EQ(c.arm.can.period_us, 2500u);
  EXPECT_NEAR(c.arm.can.kinematics.graspers[0].instrument.limits.pitch_min_rad, -M_PI / 4, 1e-12);
  EXPECT_DOUBLE_EQ(c.arm.can.kinematics.graspers[1].instrument.limits.near_port_m, 0.02);
  EXPECT_EQ(c.arm.can.axes[1].sign, -1);
  EXPECT_DOUBLE_EQ(c.arm.can.axes[2].counts_per_m, 8.192e6);
  EXPECT_TRUE(tissueq::hal_can::validate(c.arm.can));
}

TEST(RunConfigRcm, AxesCountAndUnitsFollowTheKinematics) {
  const auto c = parse_run_config(kRcm, "/cfg/ok.yaml");
  EXPECT_EQ(c.arm.can.axis_count, 6);
  EXPECT_DOUBLE_EQ(c.arm.can.axes[1].min_m, -1.0);  // angular default: +-1 rad
  EXPECT_DOUBLE_EQ(c.arm.can.axes[2].min_m, 0.02);
  EXPECT_EQ(error_of(edit(
                kRcm, "    - { node: 6, counts_per_m: 1000000, min_m: 0.02, max_m: 0.2 }\n", "")),
            "/cfg/bad.yaml:12: arm.axes: expected a list of 6 axes (grasper 1 yaw, pitch, "
            "insertion, grasper 2 yaw, pitch, insertion) for arm.kinematics rcm");
  EXPECT_EQ(error_of(edit(kRcm, "{ node: 2, counts_per_rad: 100000 }",
                          "{ node: 2, counts_per_m: 100000 }")),
            "/cfg/bad.yaml:13: arm.axes[1].counts_per_m: unknown field");
  EXPECT_NE(error_of(edit(kRcm, "min_m: 0.02, max_m: 0.2 }\n    - { node: 4",
                          "min_rad: 0.02, max_m: 0.2 }\n    - { node: 4"))
                .find("arm.axes[2].min_rad: unknown field"),
            std::string::npos);
}

TEST(RunConfigRcm, BadInstrumentsAreOneLineNamingTheField) {
  EXPECT_EQ(error_of(edit(kRcm, "type: rcm", "type: scara")),
            "/cfg/bad.yaml:7: arm.kinematics.type: expected cartesian or rcm, got 'scara'");
  EXPECT_EQ(error_of(edit(kRcm, "port_m: [0.090, 0.048, 0.062], plane_z_m: 0.002",
                          "port_m: [0.090, 0.048, 0.006], plane_z_m: 0.002")),
            "/cfg/bad.yaml:10: arm.kinematics.instruments[1].port_m: the port must be above its "
            "plane (plane_z_m) by more than near_port_m");
  EXPECT_EQ(error_of(edit(kRcm, "yaw_deg: [-60, 60]", "yaw_deg: [60, -60]")),
            "/cfg/bad.yaml:9: arm.kinematics.instruments[0]: yaw_deg: expected [min, max] with "
            "min < max");
  EXPECT_EQ(error_of(edit(kRcm, "yaw_deg: [-60, 60]", "pitch_deg: [-90, 60]")),
            "/cfg/bad.yaml:9: arm.kinematics.instruments[0]: pitch_deg: must lie inside (-90, 90) "
            "deg (at +-90 the yaw is undefined)");
  EXPECT_NE(error_of(edit(kRcm, "yaw_deg: [-60, 60]", "wrist: 1"))
                .find("arm.kinematics.instruments[0].wrist: unknown field"),
            std::string::npos);
}

TEST(RunConfigRcm, APeriodTheBusCannotCarryNamesThePeriodThatWould) {
  EXPECT_EQ(error_of(edit(kRcm, "period_us: 2500", "period_us: 2000")),
            "/cfg/bad.yaml:5: arm.period_us: bus load 71.8% (13 frames, 1435 bits worst case per "
            "cycle, 6 axes at 500 Hz on 1e+06 bit/s) exceeds 70%; 6 axes need period_us >= 2070 "
            "at 1000000 bit/s");
  // Within 70 % for the cycle alone, over it with the master heartbeat's frames.
  EXPECT_NE(error_of(edit(kRcm, "period_us: 2500", "period_us: 2060"))
                .find("(with the master heartbeat: over 70%); 6 axes need period_us >= 2070"),
            std::string::npos);
  EXPECT_EQ(error_of(edit(kRcm, "period_us: 2500", "period_us: 2070")), "");
}
