// The sim arm in joint space (issue 16): with a scene's ports (scenes/c1-rcm.yaml)
// every command goes through the kinematics layer (inverse, then forward) as
// on the CAN arm; cartesian (no ports) is the identity bit for bit; a pose the
// instruments cannot take is refused and nothing moves; the cycle allocates
// nothing. Also the scene loader's port fields.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "alloc_guard.hpp"
#include "tissueq/hal_sim/sim_arm.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/system/scene_setup.hpp"

namespace tissueq::hal_sim {
namespace {

sim::Scene scene(const char* name) {
  return system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/" + name);
}

std::string error_of(const std::string& text) {
  try {
    (void)system::parse_scene(text, "/s/bad.yaml");
  } catch (const system::SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(SimArmRcm, PortScenesMakeAnRcmArmThatMovesThroughTheJoints) {
  const sim::Scene s = scene("c1-rcm.yaml");
  ASSERT_TRUE(s.graspers[0].has_port);
  EXPECT_DOUBLE_EQ(s.graspers[1].instrument.port_m.x, 0.0928);
  SimPlant plant(s);
  rt::SimClock clock;
  DirectPlantPort port(plant, clock);
  SimArm arm(port, 100'000'000, sim::scene_kinematics(s));
  ASSERT_TRUE(arm.configured());
  EXPECT_EQ(arm.kinematics().axes(), 6);
  ASSERT_TRUE(arm.enable());
  hal::ArmCommand c;
  c.position_m = {hal::Vec2{0.041, 0.052}, hal::Vec2{0.057, 0.044}};
  ASSERT_TRUE(arm.write(c));
  for (int g = 0; g < 2; ++g) {
    const hal::Vec2 p = plant.tissue().grasper_positions()[static_cast<std::size_t>(g)];
    EXPECT_NEAR(p.x, c.position_m[static_cast<std::size_t>(g)].x, 1e-15);
    EXPECT_NEAR(p.y, c.position_m[static_cast<std::size_t>(g)].y, 1e-15);
  }
  hal::ArmState st;
  ASSERT_TRUE(arm.read(st));
  EXPECT_EQ(st.axis_count, 6);
  ASSERT_TRUE(st.has_joints);
  // Grasper 1: 37.8 mm in x, 4 mm in y from its port, 6 cm below it.
  EXPECT_NEAR(st.joints[0], std::atan2(0.041 - 0.0032, 0.06), 1e-12);
  EXPECT_NEAR(st.joints[2], std::sqrt(0.0378 * 0.0378 + 0.004 * 0.004 + 0.0036), 1e-12);
  EXPECT_GT(st.joints[1], 0.0);  // pitched toward +y
  // The other graspers' c1 arm is cartesian: the identity, bit for bit.
  const sim::Scene s1 = scene("c1.yaml");
  SimPlant plant1(s1);
  DirectPlantPort port1(plant1, clock);
  SimArm arm1(port1, 100'000'000, sim::scene_kinematics(s1));
  EXPECT_EQ(arm1.kinematics().mode(), kinematics::Mode::kCartesian);
  ASSERT_TRUE(arm1.enable());
  ASSERT_TRUE(arm1.write(c));
  EXPECT_EQ(plant1.tissue().grasper_positions(), c.position_m);
  ASSERT_TRUE(arm1.read(st));
  EXPECT_FALSE(st.has_joints);
  EXPECT_EQ(st.axis_count, 4);
}

TEST(SimArmRcm, RefusesWhatTheInstrumentsCannotReachAndMovesNothing) {
  sim::Scene s = scene("c1-rcm.yaml");
  s.graspers[1].instrument.limits.yaw_min_rad = -0.3;  // 60 mm * tan(0.3) = 18.6 mm
  SimPlant plant(s);
  rt::SimClock clock;
  DirectPlantPort port(plant, clock);
  SimArm arm(port, 100'000'000, sim::scene_kinematics(s));
  ASSERT_TRUE(arm.enable());
  const auto before = plant.tissue().grasper_positions();
  hal::ArmCommand c;
  c.position_m = {hal::Vec2{0.036, 0.048}, hal::Vec2{0.060, 0.048}};  // 32.8 mm from port 2
  EXPECT_EQ(arm.write(c), rt::Status::error(rt::Reason::kJointLimit));
  EXPECT_EQ(arm.last_refusal().grasper, 1);
  EXPECT_EQ(arm.last_refusal().refusal, kinematics::Refusal::kYawLimit);
  EXPECT_EQ(plant.tissue().grasper_positions(), before);
  // The supervisor the scene sets up refuses the same limits at configure.
  control::SafetySupervisor sup;
  const auto geo = system::scene_geometry(s);
  const auto lim = system::safety_limits(s, geo, control::limits_for_move(0.001, 0.05, 0.001));
  EXPECT_EQ(sup.configure(lim), rt::Status::error(rt::Reason::kJointLimit));
}

TEST(SimArmRcm, TheJointSpaceCycleAllocatesNothing) {
  const sim::Scene s = scene("c2-rcm.yaml");
  SimPlant plant(s);
  rt::SimClock clock;
  DirectPlantPort port(plant, clock);
  SimArm arm(port, 100'000'000, sim::scene_kinematics(s));
  ASSERT_TRUE(arm.enable());
  hal::ArmState st;
  ASSERT_TRUE(arm.read(st));
  hal::ArmCommand c;
  c.position_m = st.position_m;
  test::AllocGuard g;
  for (int i = 0; i < 500; ++i) {
    c.position_m[0].x += 1e-6;
    (void)arm.write(c);
    (void)arm.read(st);
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_TRUE(st.has_joints);
}

// Jaw axes (an arm whose kinematics have jaw: true, as the CAN arm's may):
// counted and enabled with the others, their joint reported 0 (the plant's
// grasp is the TGP spring, always held: no jaw opening, no grip force), and
// the tips move exactly as without them.
TEST(SimArmRcm, JawAxesAreCountedAndTheTipsMoveAsWithoutThem) {
  const sim::Scene s = scene("c1-rcm.yaml");
  kinematics::ArmKinematicsConfig k = sim::scene_kinematics(s);
  k.graspers[0].jaw = k.graspers[1].jaw = true;
  SimPlant plant(s), plant6(s);
  rt::SimClock clock;
  DirectPlantPort port(plant, clock), port6(plant6, clock);
  SimArm arm(port, 100'000'000, k);
  SimArm arm6(port6, 100'000'000, sim::scene_kinematics(s));
  ASSERT_TRUE(arm.configured());
  EXPECT_EQ(arm.kinematics().axes(), 8);
  EXPECT_EQ(arm.kinematics().jaw_axis(1), 7);
  ASSERT_TRUE(arm.enable());
  ASSERT_TRUE(arm6.enable());
  hal::ArmCommand c;
  c.position_m = {hal::Vec2{0.041, 0.052}, hal::Vec2{0.057, 0.044}};
  ASSERT_TRUE(arm.write(c));
  ASSERT_TRUE(arm6.write(c));
  EXPECT_EQ(plant.tissue().grasper_positions(), plant6.tissue().grasper_positions());
  hal::ArmState st, st6;
  test::AllocGuard g;
  ASSERT_TRUE(arm.read(st));
  EXPECT_EQ(g.count(), 0u);
  ASSERT_TRUE(arm6.read(st6));
  EXPECT_EQ(st.axis_count, 8);
  ASSERT_TRUE(st.has_joints);
  for (int a : {3, 7}) {
    EXPECT_EQ(st.joints[static_cast<std::size_t>(a)], 0.0) << a;
    EXPECT_TRUE(st.axes[static_cast<std::size_t>(a)].enabled) << a;
  }
  EXPECT_EQ(st.joints[4], st6.joints[3]);  // grasper 2's yaw, after grasper 1's jaw
  EXPECT_EQ(st.position_m, st6.position_m);
}

TEST(SimArmRcm, SceneLoaderTakesPortsAndRefusesWhatCannotWork) {
  for (const char* n : {"c1-rcm.yaml", "c2-rcm.yaml", "c3-rcm.yaml", "c4-rcm.yaml"})
    EXPECT_EQ(sim::scene_kinematics(scene(n)).mode, kinematics::Mode::kRcm) << n;
  std::ifstream in(std::string(TISSUEQ_SCENES_DIR) + "/c1-rcm.yaml");
  const std::string t((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string u = t;
    const auto at = u.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? u : u.replace(at, from.size(), to);
  };
  EXPECT_EQ(error_of(t), "");
  EXPECT_NE(error_of(edit("port_m: [0.0032, 0.048, 0.062] }",
                          "port_m: [0.0032, 0.048, 0.062], shaft_lean_deg: 20 }"))
                .find("graspers[0].shaft_lean_deg: not with port_m"),
            std::string::npos);
  EXPECT_NE(error_of(edit(",\n      port_m: [0.0928, 0.048, 0.062] }", " }"))
                .find("graspers[1]: port_m: give both graspers a port or neither"),
            std::string::npos);
  EXPECT_NE(error_of(edit("port_m: [0.0928, 0.048, 0.062] }",
                          "port_m: [0.0928, 0.048, 0.062], yaw_deg: [-20, 20] }"))
                .find("graspers[1].port_m: the instrument cannot reach the workspace point"),
            std::string::npos);
  EXPECT_NE(error_of(edit("port_m: [0.0928, 0.048, 0.062] }", "port_m: [0.0928, 0.048, 0.008] }"))
                .find("graspers[1].port_m: z = 0.008 m: the port must be above the grasper plane"),
            std::string::npos);
}

}  // namespace
}  // namespace tissueq::hal_sim
