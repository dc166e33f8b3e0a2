// The arm-level layer (arm_kinematics.hpp): the cartesian default is the
// identity (today's mapping, bit for bit), rcm lays out 6 or 8 axes, refuses
// whole (never half a command), and the cycle calls allocate nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "alloc_guard.hpp"
#include "tissueq/kinematics/arm_kinematics.hpp"

namespace tissueq::kinematics {
namespace {

ArmKinematicsConfig rcm_config(bool jaws) {
  ArmKinematicsConfig c;
  c.mode = Mode::kRcm;
  for (int g = 0; g < rt::kGraspers; ++g) {
    GrasperKinematics& k = c.graspers[static_cast<std::size_t>(g)];
    k.instrument.port_m = Vec3{g == 0 ? -0.01 : 0.106, 0.048, 0.062};
    k.plane_z_m = 0.002;
    k.jaw = jaws;
  }
  return c;
}

TEST(ArmKinematics, CartesianIsTheIdentityBitForBit) {
  ArmKinematics k;  // the default
  EXPECT_EQ(k.mode(), Mode::kCartesian);
  EXPECT_EQ(k.axes(), 4);
  EXPECT_EQ(k.role(0), AxisRole::kX);
  EXPECT_EQ(k.role(3), AxisRole::kY);
  EXPECT_EQ(k.jaw_axis(0), -1);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const std::array<rt::Vec2, 2> tips{rt::Vec2{u(rng), u(rng)}, rt::Vec2{u(rng), u(rng)}};
    Joints q{};
    ASSERT_FALSE(k.inverse(tips, q));
    EXPECT_EQ(q.q[0], tips[0].x);
    EXPECT_EQ(q.q[1], tips[0].y);
    EXPECT_EQ(q.q[2], tips[1].x);
    EXPECT_EQ(q.q[3], tips[1].y);
    std::array<rt::Vec2, 2> back{};
    k.forward(q, back);
    EXPECT_EQ(back, tips);
    EXPECT_FALSE(k.check(q));
  }
}

TEST(ArmKinematics, RcmHasSixAxesOrEightWithJaws) {
  ArmKinematics k;
  ASSERT_TRUE(k.configure(rcm_config(false)));
  EXPECT_EQ(k.axes(), 6);
  EXPECT_EQ(k.first_axis(1), 3);
  EXPECT_EQ(k.role(2), AxisRole::kInsertion);
  EXPECT_EQ(k.role(3), AxisRole::kYaw);
  ASSERT_TRUE(k.configure(rcm_config(true)));
  EXPECT_EQ(k.axes(), 8);
  EXPECT_EQ(k.jaw_axis(0), 3);
  EXPECT_EQ(k.jaw_axis(1), 7);
  EXPECT_EQ(k.role(7), AxisRole::kJaw);
  EXPECT_STREQ(to_string(k.role(4)), "yaw");
}

TEST(ArmKinematics, ConfigureRefusesAPortOnOrUnderItsPlaneAndBadLimits) {
  ArmKinematics k;
  ArmKinematicsConfig c = rcm_config(false);
  c.graspers[1].instrument.port_m.z = 0.005;  // 3 mm above the plane, near_port is 1 cm
  EXPECT_FALSE(k.configure(c));
  EXPECT_EQ(k.mode(), Mode::kCartesian);  // unchanged by a refused configure
  c = rcm_config(false);
  c.graspers[0].instrument.limits.insertion_min_m = 0.5;
  EXPECT_FALSE(k.configure(c));
}

TEST(ArmKinematics, RcmRoundTripsThePlaneAndRefusesWholeNamingTheGrasper) {
  ArmKinematics k;
  ASSERT_TRUE(k.configure(rcm_config(true)));
  std::mt19937_64 rng(5);
  // Each grasper over its half of a 96 mm tissue, the ports 6 cm above it.
  std::uniform_real_distribution<double> x1(0.0, 0.06), x2(0.036, 0.096), y(0.0, 0.096);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const std::array<rt::Vec2, 2> tips{rt::Vec2{x1(rng), y(rng)}, rt::Vec2{x2(rng), y(rng)}};
    Joints q{};
    ASSERT_FALSE(k.inverse(tips, q)) << i;
    EXPECT_FALSE(k.check(q));
    std::array<rt::Vec2, 2> back{};
    k.forward(q, back);
    for (int g = 0; g < 2; ++g) {
      const auto s = static_cast<std::size_t>(g);
      worst = std::fmax(worst, std::hypot(back[s].x - tips[s].x, back[s].y - tips[s].y));
      EXPECT_NEAR(k.tip(q, g).z, 0.002, 1e-12);
    }
  }
  EXPECT_LT(worst, 1e-9);
  // Grasper 2 far outside its cone: refused as a whole, q untouched.
  Joints q{};
  q.q.fill(7.0);
  const Refused r = k.inverse({rt::Vec2{0.05, 0.05}, rt::Vec2{0.6, 0.05}}, q);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.grasper, 1);
  EXPECT_EQ(r.refusal, Refusal::kYawLimit);
  for (double v : q.q) EXPECT_EQ(v, 7.0);
}

TEST(ArmKinematics, ChecksJointLimitsAndSpeedsOfMeasuredJoints) {
  ArmKinematics k;
  ASSERT_TRUE(k.configure(rcm_config(false)));
  Joints a{};
  ASSERT_FALSE(k.inverse({rt::Vec2{0.03, 0.05}, rt::Vec2{0.07, 0.05}}, a));
  Joints b = a;
  b.q[4] = 1.2;  // grasper 2's pitch beyond 1.0 rad
  const Refused r = k.check(b);
  EXPECT_EQ(r.refusal, Refusal::kPitchLimit);
  EXPECT_EQ(r.grasper, 1);
  b = a;
  b.q[2] += 0.01;  // 1 cm of insertion in 2 ms: 5 m/s
  EXPECT_EQ(k.check_rate(a, b, 0.002).refusal, Refusal::kJointSpeed);
  EXPECT_FALSE(k.check_rate(a, b, 1.0));
}

TEST(ArmKinematics, CycleCallsAllocateNothing) {
  ArmKinematics k;
  ASSERT_TRUE(k.configure(rcm_config(true)));
  Joints q{}, p{};
  std::array<rt::Vec2, 2> tips{rt::Vec2{0.03, 0.05}, rt::Vec2{0.07, 0.05}};
  test::AllocGuard g;
  for (int i = 0; i < 1000; ++i) {
    tips[0].x += 1e-6;
    (void)k.inverse(tips, q);
    (void)k.check(q);
    (void)k.check_rate(p, q, 0.002);
    k.forward(q, tips);
    p = q;
  }
  EXPECT_EQ(g.count(), 0u);
}

}  // namespace
}  // namespace tissueq::kinematics
