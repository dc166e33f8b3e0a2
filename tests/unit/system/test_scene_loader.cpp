// Scene files (system::load_scene): the contract's example loads, and every
// error names file, line, field (the run-config loader's reader and wordings).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include "tissueq/system/scene_loader.hpp"

namespace tissueq::system {
namespace {

using sim::default_scene;
using sim::Scene;
using sim::shaft_azimuth_deg;

const char* kExample = R"(name: c1
tissue:
  nodes: [25, 25, 1]
  spacing_m: 0.004
  node_mass_kg: 0.001
  stiffness_n_per_m: 40
  damping: 2.0
  fixed: lateral
graspers:
  - { node: [8, 12],  spring_n_per_m: 5 }
  - { node: [16, 12], spring_n_per_m: 5 }
targets:
  - { node: [10, 6],  radius_m: 0.002 }
  - { node: [14, 18], radius_m: 0.002 }
desired:
  from_grasper_offsets_m: [[0.006, -0.004], [-0.005, 0.006]]
camera:
  position_m: [0.048, -0.06, 0.16]
  look_at_m: [0.048, 0.048, 0.0]
  up: [0, 0, 1]
  fov_y_deg: 45
  resolution: [640, 480]
actions: { step_m: 0.001, move_s: 0.05, settle_s: 0.15 }
training: { episodes: 10, actions_per_episode: 200, gamma: 0.9, success_reward: 0.08 }
)";

// Replaces the first occurrence of `from` in the example by `to`.
std::string edit(const std::string& from, const std::string& to) {
  std::string s = kExample;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// Parsing `text` fails with "t.yaml:<line>: <field>: ..." containing `what`.
void expect_error(const std::string& text, int line, const std::string& field,
                  const std::string& what) {
  try {
    parse_scene(text, "t.yaml");
    ADD_FAILURE() << "no error for " << field;
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    const std::string head = "t.yaml:" + std::to_string(line) + ": " + field + ": ";
    EXPECT_EQ(msg.rfind(head, 0), 0u) << "got: " << msg << "\nwant prefix: " << head;
    EXPECT_NE(msg.find(what), std::string::npos) << "got: " << msg << "\nwant: " << what;
  }
}

TEST(SceneLoader, ParsesTheDesignExample) {
  const Scene s = parse_scene(kExample, "t.yaml");
  EXPECT_EQ(s.name, "c1");
  EXPECT_EQ(s.tissue.nodes, (std::array<int, 3>{25, 25, 1}));
  EXPECT_DOUBLE_EQ(s.tissue.spacing_m, 0.004);
  EXPECT_DOUBLE_EQ(s.tissue.shear_stiffness_n_per_m, 40);  // defaults to stiffness
  EXPECT_DOUBLE_EQ(s.tissue.time_step_s, 0.001);
  EXPECT_EQ(s.graspers[1].node, (std::array<int, 2>{16, 12}));
  EXPECT_DOUBLE_EQ(s.graspers[1].spring_n_per_m, 5);
  EXPECT_DOUBLE_EQ(s.targets[0].radius_m, 0.002);
  EXPECT_TRUE(s.desired.from_offsets);
  EXPECT_DOUBLE_EQ(s.desired.from_grasper_offsets_m[1][1], 0.006);
  EXPECT_DOUBLE_EQ(s.camera.position_m[1], -0.06);
  EXPECT_EQ(s.camera.resolution, (std::array<int, 2>{640, 480}));
  EXPECT_DOUBLE_EQ(s.actions.settle_s, 0.15);
  EXPECT_EQ(s.training.actions_per_episode, 200);
  EXPECT_DOUBLE_EQ(s.workspace.max_m[0], 0.092);
}

TEST(SceneLoader, InstrumentShaftDirection) {
  // Absent: unset (NaN), resolved per grasper to C1's layout (-x, +x), 0.5 rad lean.
  const Scene a = parse_scene(kExample, "t.yaml");
  EXPECT_TRUE(std::isnan(a.graspers[0].shaft_azimuth_deg));
  EXPECT_DOUBLE_EQ(shaft_azimuth_deg(a.graspers[0], 0), 180.0);
  EXPECT_DOUBLE_EQ(shaft_azimuth_deg(a.graspers[1], 1), 0.0);
  EXPECT_NEAR(a.graspers[1].shaft_lean_deg * M_PI / 180.0, 0.5, 1e-12);
  const Scene b =
      parse_scene(edit("spring_n_per_m: 5 }",
                       "spring_n_per_m: 5, shaft_azimuth_deg: -90, shaft_lean_deg: 40 }"),
                  "t.yaml");
  EXPECT_DOUBLE_EQ(shaft_azimuth_deg(b.graspers[0], 0), -90.0);
  EXPECT_DOUBLE_EQ(b.graspers[0].shaft_lean_deg, 40.0);
  EXPECT_DOUBLE_EQ(shaft_azimuth_deg(b.graspers[1], 1), 0.0);  // the other keeps its default
  expect_error(edit("spring_n_per_m: 5 }", "spring_n_per_m: 5, shaft_lean_deg: 85 }"), 10,
               "graspers[0].shaft_lean_deg", "outside [0, 80] deg");
  expect_error(edit("spring_n_per_m: 5 }", "spring_n_per_m: 5, shaft_azimuth_deg: 400 }"), 10,
               "graspers[0].shaft_azimuth_deg", "outside [-360, 360] deg");
  expect_error(edit("spring_n_per_m: 5 }", "spring_n_per_m: 5, shaft_azimuth_deg: up }"), 10,
               "graspers[0].shaft_azimuth_deg", "expected a finite number");
  expect_error(edit("spring_n_per_m: 5 }", "spring_n_per_m: 5, shaft: 1 }"), 10,
               "graspers[0].shaft", "unknown field");
}

TEST(SceneLoader, PixelsInsteadOfOffsets) {
  const Scene s = parse_scene(edit("from_grasper_offsets_m: [[0.006, -0.004], [-0.005, 0.006]]",
                                   "pixels: [[300, 200], [340, 260]]"),
                              "t.yaml");
  EXPECT_FALSE(s.desired.from_offsets);
  EXPECT_DOUBLE_EQ(s.desired.pixels[1][0], 340);
}

TEST(SceneLoader, TypeAndShapeErrors) {
  expect_error(edit("spacing_m: 0.004", "spacing_m: four"), 4, "tissue.spacing_m",
               "expected a finite number");
  expect_error(edit("nodes: [25, 25, 1]", "nodes: [25, 25]"), 3, "tissue.nodes", "list of 3");
  expect_error(edit("nodes: [25, 25, 1]", "nodes: [25, 25.5, 1]"), 3, "tissue.nodes[1]", "integer");
  expect_error(edit("  damping: 2.0\n", ""), 3, "tissue.damping", "missing");
  expect_error(edit("fixed: lateral", "fixed: lateral\n  stifness: 3"), 9, "tissue.stifness",
               "unknown field");
  expect_error(edit("  - { node: [16, 12], spring_n_per_m: 5 }\n", ""), 10, "graspers",
               "list of 2");
  expect_error(edit("resolution: [640, 480]", "resolution: 640"), 22, "camera.resolution",
               "list of 2");
  expect_error(edit("name: c1", "name: [c1]"), 1, "name", "expected a non-empty string");
  // (vision: holds the old camera block: a known section load_scene does not read.)
  expect_error(edit("camera:", "camera: 3\nvision:"), 17, "camera", "expected a mapping");
  expect_error("name: x\ntissue: {nodes: [3, 3\n", 3, "(yaml)", "");
}

TEST(SceneLoader, RangeErrors) {
  expect_error(edit("spacing_m: 0.004", "spacing_m: -0.004"), 4, "tissue.spacing_m", "(0, 0.05] m");
  expect_error(edit("node_mass_kg: 0.001", "node_mass_kg: 0"), 5, "tissue.node_mass_kg",
               "must be in");
  expect_error(edit("damping: 2.0", "damping: -1"), 7, "tissue.damping", "outside");
  expect_error(edit("fixed: lateral", "fixed: top"), 8, "tissue.fixed", "not one of");
  expect_error(edit("nodes: [25, 25, 1]", "nodes: [2, 25, 1]"), 3, "tissue.nodes", "3 <= nx");
  expect_error(edit("fixed: lateral", "fixed: lateral\n  substeps: 0"), 9, "tissue.substeps",
               "[1, 100]");
  expect_error(edit("radius_m: 0.002 }", "radius_m: 0.02 }"), 13, "targets[0].radius_m",
               "must be in");
  expect_error(edit("fov_y_deg: 45", "fov_y_deg: 170"), 21, "camera.fov_y_deg", "outside");
  expect_error(edit("resolution: [640, 480]", "resolution: [640, 8]"), 22, "camera.resolution",
               "16 <=");
  expect_error(edit("gamma: 0.9", "gamma: 1.5"), 24, "training.gamma", "[0, 1)");
  expect_error(edit("step_m: 0.001", "step_m: 0"), 23, "actions.step_m", "must be in");
}

TEST(SceneLoader, NodeErrors) {
  expect_error(edit("node: [16, 12]", "node: [30, 12]"), 11, "graspers[1].node",
               "outside the 25 x 25 grid");
  expect_error(edit("node: [16, 12]", "node: [24, 12]"), 11, "graspers[1].node",
               "fixed lateral face");
  expect_error(edit("node: [14, 18]", "node: [14, -1]"), 14, "targets[1].node", "outside");
  expect_error(edit("node: [16, 12]", "node: [8, 12]"), 11, "graspers[1].node",
               "same node as graspers[0]");
  expect_error(edit("node: [14, 18]", "node: [10, 6]"), 14, "targets[1].node",
               "same node as targets[0]");
  expect_error(edit("node: [14, 18]", "node: [16, 12]"), 14, "targets[1].node",
               "same node as graspers[1]");
}

TEST(SceneLoader, DesiredErrors) {
  expect_error(edit("desired:\n", "desired:\n  pixels: [[1, 2], [3, 4]]\n"), 16, "desired",
               "exactly one of");
  expect_error(edit("[[0.006, -0.004], [-0.005, 0.006]]", "[[0.006, -0.004], [-0.09, 0.006]]"), 16,
               "desired.from_grasper_offsets_m[1]", "outside the workspace");
  expect_error(edit("from_grasper_offsets_m: [[0.006, -0.004], [-0.005, 0.006]]",
                    "pixels: [[300, 200], [700, 260]]"),
               16, "desired.pixels[1]", "outside the 640 x 480 image");
  expect_error(edit("[[0.006, -0.004], [-0.005, 0.006]]", "[[0.006, -0.004]]"), 16,
               "desired.from_grasper_offsets_m", "two [x, y] pairs");
}

TEST(SceneLoader, CameraErrors) {
  expect_error(edit("position_m: [0.048, -0.06, 0.16]", "position_m: [0.048, -0.06, 0.002]"), 18,
               "camera.position_m", "above the tissue");
  expect_error(edit("position_m: [0.048, -0.06, 0.16]", "position_m: [0.048, -0.06, -0.1]"), 18,
               "camera.position_m", "above the tissue");
  expect_error(edit("look_at_m: [0.048, 0.048, 0.0]", "look_at_m: [0.048, 0.048, 0.3]"), 19,
               "camera.look_at_m", "look down");
  expect_error(edit("look_at_m: [0.048, 0.048, 0.0]", "look_at_m: [0.048, -0.06, 0.16]"), 19,
               "camera.look_at_m", "coincides");
  expect_error(edit("up: [0, 0, 1]", "up: [0, 0, 0]"), 20, "camera.up", "zero");
  expect_error(edit("position_m: [0.048, -0.06, 0.16]", "position_m: [0.048, 0.048, 0.16]"), 20,
               "camera.up", "parallel");
}

TEST(SceneLoader, StabilityAndWorkspaceErrors) {
  expect_error(edit("stiffness_n_per_m: 40", "stiffness_n_per_m: 400"), 6,
               "tissue.stiffness_n_per_m", "unstable");
  EXPECT_NO_THROW(parse_scene(edit("fixed: lateral", "fixed: lateral\n  substeps: 4")
                                  .replace(std::string(kExample).find("stiffness_n_per_m: 40"), 21,
                                           "stiffness_n_per_m: 400"),
                              "t.yaml"));
  expect_error(
      edit("actions:", "workspace: { min_m: [0.05, 0.004], max_m: [0.04, 0.09] }\nactions:"), 23,
      "workspace.min_m", "min < max");
  expect_error(
      edit("actions:", "workspace: { min_m: [0.04, 0.004], max_m: [0.09, 0.09] }\nactions:"), 10,
      "graspers[0].node", "outside the workspace");
}

TEST(SceneLoader, MissingFile) {
  try {
    load_scene("/nonexistent/x.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/x.yaml:0: (file): cannot be read: No such file or directory");
  }
}

TEST(SceneLoader, CodeBuiltSceneErrorsNameTheScene) {
  Scene s = default_scene();
  s.graspers[0].node = {40, 3};
  try {
    validate_scene(s);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("default:0: graspers[0].node: ", 0), 0u) << e.what();
  }
}

// Found by fuzz_scene: yaml-cpp quotes the input in its message ("unknown
// escape character: \x01"), which broke the one-line rule.
TEST(SceneLoader, ErrorsStayOneLineWhateverTheInputHolds) {
  try {
    (void)parse_scene("name: \"\\\x01\"\n", "s.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "s.yaml:1: (yaml): unknown escape character: \\x01");
  }
  try {
    (void)parse_scene("name: \"\\\n\\\x7f\"\n", "s.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).find_first_of("\n\r"), std::string::npos) << e.what();
  }
  EXPECT_EQ(one_line(std::string("a\nb\tc\0d\x1b", 8)), "a\\nb\\tc\\x00d\\x1b");
}

}  // namespace
}  // namespace tissueq::system
