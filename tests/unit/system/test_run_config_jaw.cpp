// arm.jaw in the run configuration (issue 16): required with a jaw axis,
// refused without one, every field range-checked with one line naming it.
#include <gtest/gtest.h>

#include <string>

#include "run_config_errors.hpp"
#include "tissueq/system/run_config.hpp"

using tissueq::system::parse_run_config;
using tissueq::system::testing::edit;
using tissueq::system::testing::error_of;

namespace {

const char* kJaws = R"(scene: s.yaml
arm:
  backend: can
  iface: vcan0
  period_us: 3000
  kinematics:
    type: rcm
    instruments:
      - { port_m: [0.006, 0.048, 0.062], plane_z_m: 0.002, jaw: true }
      - { port_m: [0.090, 0.048, 0.062], plane_z_m: 0.002, jaw: true }
  axes:
    - { node: 1, counts_per_rad: 100000 }
    - { node: 2, counts_per_rad: 100000 }
    - { node: 3, counts_per_m: 1000000, min_m: 0.02, max_m: 0.2 }
    - { node: 4, counts_per_m: 100000, min_m: 0.0, max_m: 1.0 }
    - { node: 5, counts_per_rad: 100000 }
    - { node: 6, counts_per_rad: 100000 }
    - { node: 7, counts_per_m: 1000000, min_m: 0.02, max_m: 0.2 }
    - { node: 8, counts_per_m: 100000, min_m: 0.0, max_m: 1.0 }
  jaw: { closed: 0.05, open: 0.6, speed: 1.0, tolerance: 0.002, close_timeout_s: 3,
         open_at_end: true }
camera: { backend: sim }
)";

}  // namespace

TEST(RunConfigJaw, EightAxesWithTheJawSettings) {
  const auto c = parse_run_config(kJaws, "/cfg/ok.yaml");
  EXPECT_EQ(c.arm.can.axis_count, 8);
  EXPECT_DOUBLE_EQ(c.arm.can.jaw.closed, 0.05);
  EXPECT_DOUBLE_EQ(c.arm.can.jaw.open, 0.6);
  EXPECT_DOUBLE_EQ(c.arm.can.jaw.speed, 1.0);
  EXPECT_DOUBLE_EQ(c.arm.can.jaw.tolerance, 0.002);
  EXPECT_EQ(c.arm.can.jaw.close_timeout_us, 3000000u);
  EXPECT_TRUE(c.arm.can.jaw.open_at_end);
  // Only closed and open are required.
  const auto d = parse_run_config(edit(kJaws, R"(speed: 1.0, tolerance: 0.002, close_timeout_s: 3,
         open_at_end: true })",
                                       "}"),
                                  "/cfg/ok.yaml");
  EXPECT_FALSE(d.arm.can.jaw.open_at_end);
  EXPECT_DOUBLE_EQ(d.arm.can.jaw.speed, 0.5);
  EXPECT_EQ(d.arm.can.jaw.close_timeout_us, 5000000u);
}

TEST(RunConfigJaw, EveryFieldIsCheckedWithOneLineNamingIt) {
  EXPECT_EQ(error_of(edit(kJaws, "closed: 0.05", "closed: 1.2")),
            "/cfg/bad.yaml:20: arm.jaw.closed: 1.2 outside arm.axes[3]'s travel [0, 1] (its "
            "min_m, max_m)");
  EXPECT_EQ(error_of(edit(kJaws, "open: 0.6", "open: -0.1")),
            "/cfg/bad.yaml:20: arm.jaw.open: -0.1 outside arm.axes[3]'s travel [0, 1] (its "
            "min_m, max_m)");
  EXPECT_EQ(error_of(edit(kJaws, "speed: 1.0", "speed: 0")),
            "/cfg/bad.yaml:20: arm.jaw.speed: expected > 0 and <= 1000000, got 0");
  EXPECT_EQ(error_of(edit(kJaws, "tolerance: 0.002", "tolerance: -1")),
            "/cfg/bad.yaml:20: arm.jaw.tolerance: expected > 0 and <= 1000000, got -1");
  EXPECT_EQ(error_of(edit(kJaws, "close_timeout_s: 3", "close_timeout_s: 601")),
            "/cfg/bad.yaml:20: arm.jaw.close_timeout_s: expected > 0 and <= 600, got 601");
  const std::string maybe = error_of(edit(kJaws, "open_at_end: true", "open_at_end: maybe"));
  EXPECT_EQ(maybe.find("/cfg/bad.yaml:21: arm.jaw.open_at_end: "), 0u) << maybe;
  EXPECT_EQ(error_of(edit(kJaws, "open_at_end: true", "grip_n: 3")),
            "/cfg/bad.yaml:21: arm.jaw.grip_n: unknown field");
  EXPECT_EQ(error_of(edit(kJaws, "closed: 0.05, ", "")),
            "/cfg/bad.yaml:20: arm.jaw.closed: missing");
}

TEST(RunConfigJaw, RequiredWithAJawAxisAndRefusedWithout) {
  const std::string no_section = edit(
      kJaws, R"(  jaw: { closed: 0.05, open: 0.6, speed: 1.0, tolerance: 0.002, close_timeout_s: 3,
         open_at_end: true }
)",
      "");
  EXPECT_EQ(error_of(no_section).find("arm.jaw: required with a jaw axis"), 17u)
      << error_of(no_section);
  std::string six = edit(kJaws, ", jaw: true }", " }");
  six = edit(six, ", jaw: true }", " }");
  six = edit(six, "    - { node: 4, counts_per_m: 100000, min_m: 0.0, max_m: 1.0 }\n", "");
  six = edit(six, "    - { node: 8, counts_per_m: 100000, min_m: 0.0, max_m: 1.0 }\n", "");
  EXPECT_EQ(error_of(six),
            "/cfg/bad.yaml:18: arm.jaw: only with a jaw axis "
            "(arm.kinematics.instruments[].jaw: true)");
}
