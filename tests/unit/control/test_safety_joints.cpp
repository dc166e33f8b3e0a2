// The supervisor's joint limits (safety.hpp, "joints"): with rcm kinematics it
// refuses at configure() a workspace box the instruments cannot reach, and
// latches fail_safe(kJointLimit) on a setpoint whose joints are refused (here:
// too fast), naming grasper and limit; the Cartesian default never does.
#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "tissueq/control/safety.hpp"

using namespace tissueq;
using control::SafetySupervisor;
using hal::ArmCommand;
using hal::ArmState;
using rt::Status;

namespace {

const std::array<hal::Vec2, 2> kRest{{{0.030, 0.050}, {0.066, 0.050}}};

control::SafetyLimits rcm_limits(double half_box) {
  control::SafetyLimits l = control::limits_around(kRest, half_box, 0.02, 0.0005);
  l.kinematics.mode = kinematics::Mode::kRcm;
  for (int g = 0; g < 2; ++g) {
    auto& k = l.kinematics.graspers[static_cast<std::size_t>(g)];
    k.instrument.port_m = {g == 0 ? -0.01 : 0.106, 0.05, 0.062};
    k.plane_z_m = 0.002;
  }
  return l;
}

ArmCommand at(double x0, double y0, double x1, double y1) {
  return {{{{x0, y0}, {x1, y1}}}};
}

TEST(SafetyJoints, RefusesAWorkspaceBoxTheJointsCannotReach) {
  SafetySupervisor s;
  EXPECT_TRUE(s.configure(rcm_limits(0.02)).is_ok());
  control::SafetyLimits l = rcm_limits(0.02);
  l.kinematics.graspers[1].instrument.limits.yaw_min_rad = -0.5;  // 0.06 * tan(0.5) = 33 mm
  const Status st = s.configure(l);
  EXPECT_EQ(st, Status::error(rt::Reason::kJointLimit));
  EXPECT_EQ(s.refused().grasper, 1);
  EXPECT_EQ(s.refused().refusal, kinematics::Refusal::kYawLimit);
  // Near the port: a port 5 mm over the plane's box is refused by the kinematics itself.
  l = rcm_limits(0.02);
  l.kinematics.graspers[0].instrument.port_m.z = 0.006;
  EXPECT_EQ(s.configure(l), Status::error(rt::Reason::kInvalidArgument));
}

TEST(SafetyJoints, PassesSetpointsInsideTheJointLimitsUnchanged) {
  SafetySupervisor s;
  ASSERT_TRUE(s.configure(rcm_limits(0.01)).is_ok());
  s.reset(kRest);
  ArmCommand out;
  const ArmCommand want = at(0.0302, 0.0501, 0.0659, 0.050);
  ASSERT_TRUE(s.filter(want, Status::ok(), ArmState{}, 0, out).is_ok());
  EXPECT_EQ(out.position_m, want.position_m);
  EXPECT_FALSE(s.refused());
}

TEST(SafetyJoints, LatchesAJointSpeedRefusalAndHoldsTheLastSafeSetpoint) {
  control::SafetyLimits l = rcm_limits(0.01);
  l.joint_rate_period_s = 0.002;
  l.kinematics.graspers[0].instrument.limits.max_yaw_rate_rad_s = 0.1;  // 0.2 mrad per cycle
  SafetySupervisor s;
  ASSERT_TRUE(s.configure(l).is_ok());
  s.reset(kRest);
  ArmCommand out;
  ASSERT_TRUE(s.filter(at(0.030, 0.050, 0.066, 0.05), Status::ok(), ArmState{}, 0, out).is_ok());
  // 0.5 mm of x at 40 mm from the port's axis: about 6 mrad of yaw in one cycle.
  const Status st = s.filter(at(0.0305, 0.050, 0.066, 0.05), Status::ok(), ArmState{}, 0, out);
  EXPECT_EQ(st, Status::fail_safe(rt::Reason::kJointLimit));
  EXPECT_EQ(s.refused().refusal, kinematics::Refusal::kJointSpeed);
  EXPECT_EQ(s.refused().grasper, 0);
  EXPECT_EQ(out.position_m[0].x, 0.030);
  EXPECT_TRUE(s.latched());
  // Latched: later setpoints are held too.
  EXPECT_TRUE(
      s.filter(at(0.030, 0.050, 0.066, 0.05), Status::ok(), ArmState{}, 0, out).is_fail_safe());
}

TEST(SafetyJoints, CartesianNeverRefusesAndRcmFilterAllocatesNothing) {
  SafetySupervisor c;
  control::SafetyLimits cl = control::limits_around(kRest, 0.01, 0.02, 0.0005);
  cl.joint_rate_period_s = 1e-9;  // no joints to check: ignored
  ASSERT_TRUE(c.configure(cl).is_ok());
  c.reset(kRest);
  ArmCommand out;
  EXPECT_TRUE(c.filter(at(0.0305, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, 0, out).is_ok());

  control::SafetyLimits l = rcm_limits(0.01);
  l.joint_rate_period_s = 0.002;
  SafetySupervisor s;
  ASSERT_TRUE(s.configure(l).is_ok());
  s.reset(kRest);
  test::AllocGuard g;
  for (int i = 0; i < 1000; ++i) {
    const double x = 0.030 + 1e-6 * (i % 100);
    (void)s.filter(at(x, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, 0, out);
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_FALSE(s.latched());
}

}  // namespace
