// Learning on the toy plant (toy_plant.hpp): the paper's 10 x 200 budget, then a
// greedy test episode; success = final |e| < 12.5 px. docs/learning.md has the
// figures for other settings (`tissueq bench learner`).
#include <gtest/gtest.h>

#include <cmath>

#include "tissueq/learning/toy_plant.hpp"

using namespace tissueq::learning;

TEST(ToyPlant, IsAffineInTheGraspersAndResets) {
  ToyPlant p(9);
  const State s0 = p.state();
  const Mat4& a = p.jacobian();
  const State s1 = p.step(8);  // g1 +x, g2 +y
  const Vec4 dt = s0.error() - s1.error();
  EXPECT_NEAR((dt - (a.col(0) + a.col(3))).norm(), 0.0, 1e-9);
  p.reset();
  EXPECT_NEAR((p.state().error() - s0.error()).norm(), 0.0, 1e-12);
  EXPECT_GT(s0.error().norm(), 12.5);  // there is work to do
}

TEST(ToyPlant, DrawsRotationsAndMirrorImages) {
  int mirrored = 0;
  double min_rot = 10, max_rot = -10;
  for (int s = 1; s <= 100; ++s) {
    ToyPlant p(static_cast<std::uint64_t>(s));
    mirrored += p.mirrored();
    min_rot = std::fmin(min_rot, p.rotation_rad());
    max_rot = std::fmax(max_rot, p.rotation_rad());
  }
  EXPECT_GT(mirrored, 30);
  EXPECT_LT(mirrored, 70);
  EXPECT_LT(min_rot, -2.5);
  EXPECT_GT(max_rot, 2.5);
}

TEST(ToyPlantLearning, DefaultConfigSolvesAtLeast95Of100Seeds) {
  int solved = 0;
  for (int s = 0; s < 100; ++s) {
    LearnerConfig cfg;
    cfg.seed = 1000 + static_cast<std::uint64_t>(s);
    const ToyTrial t = run_toy_trial(cfg, static_cast<std::uint64_t>(s + 1));
    solved += t.success;
    EXPECT_FALSE(t.diverged) << "seed " << s;
  }
  EXPECT_GE(solved, 95);
}

TEST(ToyPlantLearning, PaperRawFormDivergesAsDesignSays) {
  // Raw pixel features with alpha = K / (K + n): the LMS step alpha |f|^2 is far
  // above 2, so the weights blow up (DESIGN.md, "A note on the learner's step size").
  int diverged = 0;
  for (int s = 0; s < 10; ++s) {
    LearnerConfig cfg = LearnerConfig::paper(1000.0);
    cfg.seed = 1000 + static_cast<std::uint64_t>(s);
    diverged += run_toy_trial(cfg, static_cast<std::uint64_t>(s + 1)).diverged;
  }
  EXPECT_EQ(diverged, 10);
}

TEST(ToyPlantLearning, UntrainedWeightsRarelySolveIt) {
  // The success test above can fail: with (almost) no learning, alpha ~ 1e-12,
  // the random initial weights solve few plants.
  int solved = 0;
  for (int s = 0; s < 50; ++s) {
    LearnerConfig cfg;
    cfg.seed = 1000 + static_cast<std::uint64_t>(s);
    cfg.learning_rate.gain = 1e-12;
    solved += run_toy_trial(cfg, static_cast<std::uint64_t>(s + 1)).success;
  }
  EXPECT_LT(solved, 10);
}

TEST(ToyPlantLearning, HaltingOnOccludedObservationsKeepsLearningSound) {
  // 10 % of observations corrupted (TTP 1 reported at the image origin). Learning
  // only from valid transitions, as the paper does, still solves the plants;
  // learning from the corrupted ones as if true does not.
  ToyPlantConfig occluded;
  occluded.occlusion_rate = 0.1;
  int halting = 0, not_halting = 0;
  for (int s = 0; s < 100; ++s) {
    LearnerConfig cfg;
    cfg.seed = 1000 + static_cast<std::uint64_t>(s);
    const auto plant = static_cast<std::uint64_t>(s + 1);
    halting += run_toy_trial(cfg, plant, occluded, true).success;
    not_halting += run_toy_trial(cfg, plant, occluded, false).success;
  }
  EXPECT_GE(halting, 88);
  EXPECT_LT(not_halting, 60);
}
