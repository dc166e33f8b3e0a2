// The planar path of Tissue::step() (one layer, no gravity: z left out)
// computes the same bits as the general loops: on the tissues of C1-C4, along
// a grasper path of random 1-4 mm moves with settles between them, every
// node's position and velocity after every step equal those of a tissue made
// to run the general loops (Tissue::allow_planar_path(false)). A sheet with
// gravity does not take the planar path.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "tissueq/sim/tissue.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::sim {
namespace {

class TissuePlanar : public ::testing::TestWithParam<const char*> {};

TEST_P(TissuePlanar, SameBitsAsTheGeneralLoops) {
  const Scene scene =
      system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/" + GetParam() + ".yaml");
  Tissue fast(scene), general(scene);
  general.allow_planar_path(false);
  ASSERT_TRUE(fast.planar_path());
  ASSERT_FALSE(general.planar_path());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-0.004, 0.004);
  int compared = 0;
  for (int a = 0; a < 30; ++a) {
    auto g = fast.grasper_positions();
    for (int i = 0; i < 2; ++i)
      g[static_cast<std::size_t>(i)] = {fast.grasper_home(i).x + d(rng),
                                        fast.grasper_home(i).y + d(rng)};
    fast.set_grasper_positions(g);
    general.set_grasper_positions(g);
    for (int s = 0; s < 60; ++s) {
      fast.step();
      general.step();
      for (int n = 0; n < fast.node_count(); ++n) {
        const Vec3 p = fast.position(n), q = general.position(n);
        const Vec3 v = fast.velocity(n), w = general.velocity(n);
        ASSERT_TRUE(p.x == q.x && p.y == q.y && p.z == q.z && v.x == w.x && v.y == w.y &&
                    v.z == w.z)
            << "action " << a << " step " << s << " node " << n;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 30 * 60);
  // The path really deformed the sheet (not a comparison of two rest states).
  EXPECT_GT(fast.potential_energy(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, TissuePlanar, ::testing::Values("c1", "c2", "c3", "c4"));

TEST(TissuePlanarPath, NotTakenUnderGravity) {
  Scene scene = system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/c1.yaml");
  scene.tissue.gravity_m_per_s2 = 9.81;
  Tissue t(scene);
  EXPECT_FALSE(t.planar_path());
  t.allow_planar_path(true);
  EXPECT_FALSE(t.planar_path());
}

}  // namespace
}  // namespace tissueq::sim
