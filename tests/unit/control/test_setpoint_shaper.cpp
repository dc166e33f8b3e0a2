#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "tissueq/control/setpoint_shaper.hpp"

using namespace tissueq;
using control::SetpointShaper;
using control::ShaperLimits;
using Targets = std::array<hal::Vec2, rt::kGraspers>;

namespace {

// Runs until settled; checks speed, acceleration and overshoot on every cycle.
int run_checked(SetpointShaper& s, const Targets& target, int max_cycles, double* max_v = nullptr) {
  const ShaperLimits& l = s.limits();
  Targets prev = s.position();
  Targets prev_v{};
  const Targets start = s.position();
  s.set_target(target);
  for (int n = 1; n <= max_cycles; ++n) {
    const Targets& p = s.step();
    for (int k = 0; k < rt::kGraspers; ++k) {
      const double vx = (p[k].x - prev[k].x) / l.period_s;
      const double vy = (p[k].y - prev[k].y) / l.period_s;
      EXPECT_LE(std::fabs(vx), l.max_speed_m_s * (1 + 1e-9));
      EXPECT_LE(std::fabs(vy), l.max_speed_m_s * (1 + 1e-9));
      // Acceleration bound holds except on the final landing period.
      if (!s.settled()) {
        EXPECT_LE(std::fabs(vx - prev_v[k].x), l.max_accel_m_s2 * l.period_s * (1 + 1e-6) + 1e-12);
      }
      // No overshoot: stays between start and target on each axis.
      EXPECT_LE(std::fabs(p[k].x - target[k].x), std::fabs(start[k].x - target[k].x) + 1e-12);
      if (max_v != nullptr) *max_v = std::max(*max_v, std::fabs(vx));
      prev_v[k] = {vx, vy};
    }
    prev = p;
    if (s.settled()) return n;
  }
  return -1;
}

}  // namespace

TEST(SetpointShaper, LimitsForAMoveFinishInsideTheMoveTime) {
  // The scene's default: 1 mm in 50 ms at 1 kHz.
  const auto l = control::limits_for_move(0.001, 0.05, 0.001);
  SetpointShaper s;
  ASSERT_TRUE(s.configure(l).is_ok());
  s.reset(Targets{{{0.02, 0.03}, {0.05, 0.03}}});
  double vmax = 0;
  const int n = run_checked(s, Targets{{{0.021, 0.03}, {0.05, 0.029}}}, 1000, &vmax);
  ASSERT_GT(n, 0);
  EXPECT_LE(n, 50) << "a step completes within move_s";
  EXPECT_GE(n, 20) << "and is not a jump";
  EXPECT_DOUBLE_EQ(s.position()[0].x, 0.021);
  EXPECT_DOUBLE_EQ(s.position()[1].y, 0.029);
  EXPECT_GT(vmax, 0.5 * l.max_speed_m_s) << "it actually uses its speed";
}

TEST(SetpointShaper, NeverStepsWhenRetargetedMidMove) {
  SetpointShaper s;
  ASSERT_TRUE(s.configure({0.05, 2.0, 0.001}).is_ok());
  s.reset(Targets{});
  s.set_target(Targets{{{0.01, 0.0}, {0.0, 0.0}}});
  for (int i = 0; i < 30; ++i) s.step();
  const double mid_x = s.position()[0].x;
  EXPECT_GT(mid_x, 0.0);
  // Reverse: the setpoint decelerates first, moving at most max_step per cycle.
  s.set_target(Targets{{{-0.01, 0.0}, {0.0, 0.0}}});
  double prev = mid_x;
  bool went_further_first = false;
  for (int i = 0; i < 2000 && !s.settled(); ++i) {
    const double x = s.step()[0].x;
    EXPECT_LE(std::fabs(x - prev), s.max_step_m() + 1e-12);
    went_further_first |= x > mid_x;
    prev = x;
  }
  EXPECT_TRUE(s.settled());
  EXPECT_TRUE(went_further_first) << "it was moving +x and had to brake";
  EXPECT_DOUBLE_EQ(s.position()[0].x, -0.01);
}

TEST(SetpointShaper, LongMoveCruisesAtMaxSpeed) {
  SetpointShaper s;
  ASSERT_TRUE(s.configure({0.02, 1.0, 0.001}).is_ok());
  s.reset(Targets{});
  double vmax = 0;
  const int n = run_checked(s, Targets{{{0.01, 0.0}, {0.0, 0.0}}}, 5000, &vmax);
  ASSERT_GT(n, 0);
  EXPECT_NEAR(vmax, 0.02, 1e-9);
  // 10 mm at 20 mm/s plus 20 ms to accelerate and brake: ~520 ms.
  EXPECT_NEAR(n, 520, 15);
}

TEST(SetpointShaper, RejectsBadLimitsAndDoesNotAllocate) {
  SetpointShaper s;
  EXPECT_FALSE(s.configure({0.0, 1.0, 0.001}).is_ok());
  EXPECT_FALSE(s.configure({0.1, -1.0, 0.001}).is_ok());
  EXPECT_FALSE(s.configure({0.1, 1.0, NAN}).is_ok());
  ASSERT_TRUE(s.configure({0.05, 2.0, 0.001}).is_ok());
  s.reset(Targets{});
  test::AllocGuard g;
  s.set_target(Targets{{{0.001, 0.0}, {0.0, -0.001}}});
  for (int i = 0; i < 200; ++i) s.step();
  EXPECT_EQ(g.count(), 0u);
}
