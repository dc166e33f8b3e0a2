// Baselines on the toy plant: Broyden visual servoing converges, random does not.
#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "tissueq/learning/broyden_servo.hpp"
#include "tissueq/learning/random_policy.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/learning/toy_plant.hpp"

using namespace tissueq::learning;

TEST(Broyden, ProbesRecoverTheJacobianOfALinearPlantExactly) {
  ToyPlant plant(4);
  BroydenServo servo;
  for (int i = 0; i < 4; ++i) {
    const State s = plant.state();
    ASSERT_TRUE(servo.probing());
    const int a = servo.select(s);
    servo.observe(a, s, plant.step(a));
  }
  EXPECT_FALSE(servo.probing());
  EXPECT_NEAR((servo.jacobian() - plant.jacobian()).norm(), 0.0, 1e-9);
}

TEST(Broyden, DiscreteServoReachesTheGoalOnEveryToyPlant) {
  int solved = 0;
  for (int seed = 1; seed <= 100; ++seed) {
    ToyPlant plant(static_cast<std::uint64_t>(seed));
    BroydenServo servo;
    for (int i = 0; i < 200; ++i) {
      const State s = plant.state();
      const int a = servo.select(s);
      servo.observe(a, s, plant.step(a));
    }
    solved += reward(plant.state()) > kPaperSuccessReward;
  }
  EXPECT_GE(solved, 99);
}

TEST(Broyden, WithoutProbesTheUpdateStillConvergesFromIdentity) {
  // No probing: J starts at the identity and Broyden corrects it along the moves
  // taken. Continuous steps (rounded to a lattice would lose the point).
  int solved = 0;
  for (int seed = 1; seed <= 50; ++seed) {
    ToyPlant plant(static_cast<std::uint64_t>(seed));
    BroydenConfig cfg;
    cfg.probe = false;
    BroydenServo servo(cfg, Mat4::Identity() * 3.0);
    // Continuous moves on the affine plant: the toy plant only steps by actions,
    // so emulate t = t0 + A g directly here.
    Vec4 g = Vec4::Zero();
    const State s0 = plant.state();
    State s = s0;
    for (int i = 0; i < 300; ++i) {
      const Vec4 dq = servo.continuous_step(s);
      if (dq.squaredNorm() == 0.0) break;
      g += dq;
      State next = s0;
      const Vec4 t = (Vec4() << s0.t[0], s0.t[1]).finished() + plant.jacobian() * g;
      next.t[0] = t.head<2>();
      next.t[1] = t.tail<2>();
      servo.observe(dq, s, next);
      s = next;
    }
    solved += reward(s) > kPaperSuccessReward;
  }
  EXPECT_GE(solved, 45);
}

TEST(Baselines, RandomPolicyIsUniformAndRarelySolves) {
  RandomPolicy r(3);
  int counts[kActions] = {};
  for (int i = 0; i < 25000; ++i) ++counts[r.select()];
  for (int c : counts) EXPECT_NEAR(c, 1000, 160);
  int solved = 0;
  for (int seed = 1; seed <= 100; ++seed) {
    ToyPlant plant(static_cast<std::uint64_t>(seed));
    RandomPolicy p(static_cast<std::uint64_t>(seed));
    for (int i = 0; i < 200; ++i) plant.step(p.select(plant.state()));
    solved += reward(plant.state()) > kPaperSuccessReward;
  }
  EXPECT_LT(solved, 10);
}

TEST(Baselines, BroydenSelectDoesNotAllocate) {
  ToyPlant plant(2);
  BroydenServo servo;
  tissueq::test::AllocGuard guard;
  for (int i = 0; i < 300; ++i) {
    const State s = plant.state();
    const int a = servo.select(s);
    servo.observe(a, s, plant.step(a));
    (void)servo.continuous_step(s);
  }
  EXPECT_EQ(guard.count(), 0u);
}
