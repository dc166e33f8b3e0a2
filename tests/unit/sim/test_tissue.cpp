// Mass-spring tissue: stability, determinism, no allocation per step, reset.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "alloc_guard.hpp"
#include "tissueq/sim/tissue.hpp"

namespace tissueq::sim {
namespace {

Scene soft_scene() {
  Scene s = default_scene();
  s.tissue.stiffness_n_per_m = 10;
  s.tissue.shear_stiffness_n_per_m = 10;
  s.tissue.bending_stiffness_n_per_m = 2;
  s.tissue.damping = 20;
  s.graspers[0].spring_n_per_m = 60;
  s.graspers[1].spring_n_per_m = 60;
  return s;
}

TEST(Tissue, BuildsTheGridAtRest) {
  const Scene s = default_scene();
  Tissue t(s);
  EXPECT_TRUE(t.ok());
  EXPECT_EQ(t.node_count(), 625);
  // structural 2*25*24, shear 2*24*24, bending 2*25*23
  EXPECT_EQ(t.link_count(), 1200 + 1152 + 1150);
  const Vec3 p = t.position(t.node_index(3, 5));
  EXPECT_DOUBLE_EQ(p.x, 3 * 0.004);
  EXPECT_DOUBLE_EQ(p.y, 5 * 0.004);
  EXPECT_DOUBLE_EQ(p.z, 0.0);
  EXPECT_TRUE(t.is_fixed(t.node_index(0, 7)));
  EXPECT_TRUE(t.is_fixed(t.node_index(24, 7)));
  EXPECT_FALSE(t.is_fixed(t.node_index(1, 1)));
  EXPECT_DOUBLE_EQ(t.grasper_positions()[0].x, 8 * 0.004);
  // At rest with the graspers home nothing moves.
  t.step_n(100);
  EXPECT_EQ(t.position(t.node_index(8, 12)).x, 8 * 0.004);
  EXPECT_EQ(t.kinetic_energy(), 0.0);
}

TEST(Tissue, StabilityBoundMatchesHandValue) {
  Scene s = default_scene();  // k = 40 everywhere, kg = 5, m = 1 g, dt = 1 ms
  // Interior node of a 2-D sheet: 4 structural + 4 shear + 4 bending = 480 N/m, + 5.
  const StabilityReport r = check_stability(s.tissue, s.graspers);
  EXPECT_NEAR(r.omega_max_rad_s, std::sqrt(2 * 485 / 0.001), 1e-9);
  EXPECT_NEAR(r.h_omega, 0.001 * std::sqrt(970000.0), 1e-12);
  EXPECT_TRUE(r.ok);
  s.tissue.stiffness_n_per_m = 400;  // h*omega = 2.3 > 1
  EXPECT_FALSE(check_stability(s.tissue, s.graspers).ok);
  s.tissue.substeps = 4;  // h = 0.25 ms -> 0.58
  EXPECT_TRUE(check_stability(s.tissue, s.graspers).ok);
  s.tissue.damping = 3000;  // h*damping = 0.75 > 0.5
  EXPECT_FALSE(check_stability(s.tissue, s.graspers).ok);
}

// 60 s of random grasper moves (1 mm steps every 50 ms inside the workspace):
// stays finite, and the energy stays below what the grasper springs could
// store at the largest possible stretch (the graspers are the only source).
TEST(Tissue, StableUnderSixtySecondsOfRandomMoves) {
  const Scene s = soft_scene();
  Tissue t(s);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> dir(0, 4);
  auto g = t.grasper_positions();
  const double span = std::hypot(s.workspace.max_m[0] - s.workspace.min_m[0],
                                 s.workspace.max_m[1] - s.workspace.min_m[1]);
  const double bound = 2 * 0.5 * 60 * span * span;
  double e_max = 0;
  for (int a = 0; a < 1200; ++a) {
    for (auto& p : g) {
      const int d = dir(rng);
      if (d == 1) p.x += 0.001;
      if (d == 2) p.x -= 0.001;
      if (d == 3) p.y += 0.001;
      if (d == 4) p.y -= 0.001;
      p.x = std::clamp(p.x, s.workspace.min_m[0], s.workspace.max_m[0]);
      p.y = std::clamp(p.y, s.workspace.min_m[1], s.workspace.max_m[1]);
    }
    t.set_grasper_positions(g);
    t.step_n(50);
    ASSERT_TRUE(t.finite()) << "action " << a;
    e_max = std::max(e_max, t.kinetic_energy() + t.potential_energy());
  }
  EXPECT_LT(e_max, bound);
  EXPECT_GT(e_max, 0.0);
}

TEST(Tissue, DeterministicStateHash) {
  auto run = [] {
    Tissue t(soft_scene());
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> d(-0.004, 0.004);
    for (int a = 0; a < 40; ++a) {
      auto g = t.grasper_positions();
      for (int i = 0; i < 2; ++i)
        g[static_cast<std::size_t>(i)] = {t.grasper_home(i).x + d(rng),
                                          t.grasper_home(i).y + d(rng)};
      t.set_grasper_positions(g);
      t.step_n(25);
    }
    return t.state_hash();
  };
  const auto h1 = run();
  EXPECT_EQ(h1, run());
  Tissue rest(soft_scene());
  EXPECT_NE(h1, rest.state_hash());
}

TEST(Tissue, ResetRestoresTheRestState) {
  Tissue t(soft_scene());
  const auto h0 = t.state_hash();
  t.set_grasper_positions({{{0.04, 0.05}, {0.07, 0.05}}});
  t.step_n(200);
  EXPECT_NE(t.state_hash(), h0);
  t.reset();
  EXPECT_EQ(t.state_hash(), h0);
  EXPECT_EQ(t.steps(), 0u);
}

TEST(Tissue, StepDoesNotAllocate) {
  Tissue t(soft_scene());
  t.set_grasper_positions({{{0.036, 0.05}, {0.06, 0.05}}});
  t.step_n(10);
  test::AllocGuard guard;
  t.step_n(1000);
  t.set_grasper_positions({{{0.03, 0.05}, {0.06, 0.04}}});
  (void)t.state_hash();
  (void)t.ttp_position(0);
  (void)t.surface_point(0.03, 0.03);
  EXPECT_EQ(guard.count(), 0u);
}

TEST(Tissue, SubstepsConvergeToTheSameEquilibrium) {
  Scene a = soft_scene();
  Scene b = soft_scene();
  b.tissue.substeps = 4;
  Tissue ta(a), tb(b);
  const std::array<hal::Vec2, 2> g{{{0.036, 0.05}, {0.06, 0.044}}};
  ta.set_grasper_positions(g);
  tb.set_grasper_positions(g);
  ta.step_n(4000);
  tb.step_n(4000);
  for (int t = 0; t < 2; ++t) {
    EXPECT_NEAR(ta.ttp_position(t).x, tb.ttp_position(t).x, 1e-6);
    EXPECT_NEAR(ta.ttp_position(t).y, tb.ttp_position(t).y, 1e-6);
  }
}

}  // namespace
}  // namespace tissueq::sim
