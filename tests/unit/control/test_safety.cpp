#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "tissueq/control/safety.hpp"

using namespace tissueq;
using control::SafetySupervisor;
using hal::ArmCommand;
using hal::ArmState;
using rt::Status;

namespace {

const std::array<hal::Vec2, 2> kRest{{{0.030, 0.050}, {0.066, 0.050}}};

SafetySupervisor make(double half_box = 0.01, double stretch = 0.008, double step = 0.0005) {
  SafetySupervisor s;
  EXPECT_TRUE(s.configure(control::limits_around(kRest, half_box, stretch, step)).is_ok());
  s.reset(kRest);
  return s;
}

ArmCommand at(double x0, double y0, double x1, double y1) {
  return {{{{x0, y0}, {x1, y1}}}};
}

}  // namespace

TEST(Safety, PassesACommandInsideEveryLimit) {
  auto s = make();
  ArmCommand out;
  const ArmCommand want = at(0.0302, 0.0501, 0.0659, 0.050);
  ASSERT_TRUE(s.filter(want, Status::ok(), ArmState{}, 0, out).is_ok());
  EXPECT_EQ(out.position_m, want.position_m);
  EXPECT_EQ(s.counters().total(), 0u);
}

TEST(Safety, LimitsTheStepPerCycleAlongItsDirection) {
  auto s = make();
  ArmCommand out;
  ASSERT_TRUE(s.filter(at(0.0330, 0.0540, 0.066, 0.05), Status::ok(), ArmState{}, 0, out).is_ok());
  // 3 mm, 4 mm asked: 0.5 mm allowed along (0.6, 0.8).
  EXPECT_NEAR(out.position_m[0].x, 0.030 + 0.0003, 1e-12);
  EXPECT_NEAR(out.position_m[0].y, 0.050 + 0.0004, 1e-12);
  EXPECT_EQ(s.counters().step_limits, 1u);
}

TEST(Safety, CapsStretchAndClampsToTheWorkspace) {
  // Box +-5 mm, stretch 20 mm: the box binds.
  auto s = make(0.005, 0.02, 1.0);
  ArmCommand out;
  ASSERT_TRUE(s.filter(at(0.040, 0.050, 0.066, 0.050), Status::ok(), ArmState{}, 0, out).is_ok());
  EXPECT_DOUBLE_EQ(out.position_m[0].x, 0.035);
  EXPECT_EQ(s.counters().workspace_clamps, 1u);
  EXPECT_EQ(s.counters().stretch_clamps, 0u);
  // Box +-10 mm, stretch 5 mm: the stretch circle binds along the diagonal.
  auto t = make(0.01, 0.005, 1.0);
  ASSERT_TRUE(t.filter(at(0.036, 0.058, 0.066, 0.05), Status::ok(), ArmState{}, 0, out).is_ok());
  EXPECT_NEAR(std::hypot(out.position_m[0].x - 0.030, out.position_m[0].y - 0.050), 0.005, 1e-12);
  EXPECT_NEAR(out.position_m[0].x - 0.030, 0.005 * 0.6, 1e-12);
  EXPECT_EQ(t.counters().stretch_clamps, 1u);
}

TEST(Safety, StaleObservationLatchesAFailSafeAndHolds) {
  // The supervisor owns the stale-observation policy: an observation older than
  // the timeout means the camera is gone, a fault like any other.
  auto s = make();
  ArmCommand out;
  ASSERT_TRUE(s.filter(at(0.0301, 0.05, 0.066, 0.05), Status::ok(), ArmState{},
                       s.limits().observation_timeout_ns, out)
                  .is_ok())
      << "at the timeout exactly: still fresh";
  const ArmCommand safe = out;
  const auto st = s.filter(at(0.0302, 0.05, 0.066, 0.05), Status::ok(), ArmState{},
                           s.limits().observation_timeout_ns + 1, out);
  EXPECT_EQ(st, Status::fail_safe(rt::Reason::kStale));
  EXPECT_EQ(out.position_m, safe.position_m);
  EXPECT_TRUE(s.latched());
  EXPECT_EQ(s.latched_reason(), rt::Reason::kStale);
  EXPECT_EQ(s.counters().stale_holds, 1u);
  EXPECT_EQ(s.counters().faults, 1u);
  // Fresh again: still latched until reset(), and counted once.
  EXPECT_EQ(s.filter(at(0.0303, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, 1000, out),
            Status::fail_safe(rt::Reason::kStale));
  EXPECT_EQ(out.position_m, safe.position_m);
  EXPECT_EQ(s.counters().stale_holds, 1u);
  EXPECT_EQ(s.counters().faults, 1u);
  s.reset(kRest);
  EXPECT_TRUE(s.filter(at(0.0301, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, 1000, out).is_ok());
}

TEST(Safety, NoObservationNeededNeverGoesStale) {
  auto s = make();
  ArmCommand out;
  for (int i = 0; i < 3; ++i)
    EXPECT_TRUE(s.filter(at(0.0301, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, -1, out).is_ok());
  EXPECT_EQ(s.counters().stale_holds, 0u);
}

TEST(Safety, ArmFaultsLatchAndHoldTheLastSafeSetpoint) {
  auto s = make();
  ArmCommand out;
  ASSERT_TRUE(s.filter(at(0.0301, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, 0, out).is_ok());
  const ArmCommand safe = out;
  EXPECT_EQ(s.filter(at(0.0302, 0.05, 0.066, 0.05), Status::fail_safe(rt::Reason::kHeartbeatLost),
                     ArmState{}, 0, out),
            Status::fail_safe(rt::Reason::kHeartbeatLost));
  EXPECT_EQ(out.position_m, safe.position_m);
  // Latched: even a healthy arm keeps holding until reset().
  EXPECT_TRUE(
      s.filter(at(0.0303, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, 0, out).is_fail_safe());
  EXPECT_EQ(out.position_m, safe.position_m);
  EXPECT_EQ(s.latched_reason(), rt::Reason::kHeartbeatLost);
  EXPECT_EQ(s.counters().faults, 1u);
  s.reset(kRest);
  EXPECT_TRUE(s.filter(at(0.0301, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, 0, out).is_ok());
}

TEST(Safety, FaultBitsAndNanSetpointsLatch) {
  auto s = make();
  ArmCommand out;
  ArmState st;
  st.axes[2].following_error = true;
  EXPECT_EQ(s.filter(at(0.03, 0.05, 0.066, 0.05), Status::ok(), st, 0, out).reason,
            rt::Reason::kFollowingError);
  auto t = make();
  EXPECT_EQ(t.filter(at(NAN, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, 0, out).reason,
            rt::Reason::kInvalidArgument);
  EXPECT_TRUE(t.latched());
  EXPECT_EQ(out.position_m, kRest);
}

TEST(Safety, RejectsBadLimitsAndDoesNotAllocate) {
  SafetySupervisor s;
  auto l = control::limits_around(kRest, 0.01, 0.01, 0.001);
  l.workspace[1].min.x = l.workspace[1].max.x;
  EXPECT_FALSE(s.configure(l).is_ok());
  l = control::limits_around(kRest, 0.01, 0.01, 0.001);
  l.rest[0].x = 1.0;  // rest outside its box
  EXPECT_FALSE(s.configure(l).is_ok());
  auto ok = make();
  ArmCommand out;
  test::AllocGuard g;
  for (int i = 0; i < 100; ++i) {
    (void)ok.filter(at(0.03 + i * 1e-5, 0.05, 0.066, 0.05), Status::ok(), ArmState{}, 0, out);
  }
  EXPECT_EQ(g.count(), 0u);
}

TEST(Safety, LimitTargetKeepsMoveTargetsInsideAndCounts) {
  auto s = make(0.005, 0.02, 1.0);
  const hal::Vec2 inside = s.limit_target(0, {0.031, 0.051});
  EXPECT_DOUBLE_EQ(inside.x, 0.031);
  EXPECT_EQ(s.counters().total(), 0u);
  const hal::Vec2 out = s.limit_target(1, {0.080, 0.050});
  EXPECT_DOUBLE_EQ(out.x, 0.066 + 0.005);
  EXPECT_EQ(s.counters().workspace_clamps, 1u);
}
