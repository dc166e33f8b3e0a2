#pragma once
// A toy plant for tests, benchmarks and docs: the TTPs' pixel positions are an
// unknown affine function of the two grasper positions,
//   t = t0 + A g,   g in R^4 = (g_1x, g_1y, g_2x, g_2y) in action steps,
// with A = blockdiag(C, C) * B: B couples each TTP to both graspers (a stiff
// own-grasper block, weaker cross blocks), C is a random "camera": a rotation by
// any angle, a mirror image with probability 1/2, and a scale in pixels per step.
// The learner knows nothing of A. Each episode resets g to 0. The IDPs are
// t0 + A g* for a random lattice point g* (reachable by actions) plus a sub-step
// jitter so that the error never becomes exactly 0 (the reward would then be
// 1e4, a case a real camera never shows).
#include <cstdint>

#include "tissueq/learning/q_learner.hpp"
#include "tissueq/learning/rng.hpp"
#include "tissueq/learning/types.hpp"

namespace tissueq::learning {

struct ToyPlantConfig {
  double min_px_per_step = 2.0;  // camera scale range, pixels per action step
  double max_px_per_step = 5.0;
  double cross_coupling = 0.2;     // cross blocks' entries in [-c, c]
  double own_jitter = 0.2;         // own blocks: I + entries in [-j, j]
  int max_goal_steps = 6;          // |g*_i| <= this (integer)
  double goal_jitter_steps = 0.2;  // sub-step offset of the IDPs
  double pixel_noise = 0.0;        // uniform +-noise on each observed TTP coordinate
  // Probability that an observation is corrupted, as when a grasper covers a TTP
  // and a tracker without a validity check loses it: TTP 1 is then reported at
  // pixel (0, 0) and the observation is flagged invalid.
  double occlusion_rate = 0.0;
};

class ToyPlant {
 public:
  // Draws A, t0 and the IDPs from seed (deterministic). Not for the cycle.
  explicit ToyPlant(std::uint64_t seed, const ToyPlantConfig& cfg = ToyPlantConfig{}) noexcept;

  // Episode start: graspers back at g = 0. Real-time safe.
  void reset() noexcept;
  // Moves the graspers by action a's components and returns the new state.
  // Real-time safe.
  const State& step(int a) noexcept;
  // What the camera reports (noise and occlusions included).
  const State& state() const noexcept { return state_; }
  // False when the last observation was corrupted by an occlusion.
  bool observation_valid() const noexcept { return valid_; }
  // The TTPs' true positions, for judging success.
  const State& true_state() const noexcept { return true_state_; }

  const Mat4& jacobian() const noexcept { return a_; }  // pixels per step
  bool mirrored() const noexcept { return mirrored_; }
  double rotation_rad() const noexcept { return rotation_; }

 private:
  void observe() noexcept;
  ToyPlantConfig cfg_;
  Mat4 a_ = Mat4::Zero();
  Vec4 t0_ = Vec4::Zero();
  Vec4 g_ = Vec4::Zero();
  State state_{};
  State true_state_{};
  Rng noise_{0};
  bool valid_ = true;
  bool mirrored_ = false;
  double rotation_ = 0.0;
};

// One trial of the paper's protocol on a toy plant: N_episode x N_action training
// actions (Algorithm 1), then one greedy test episode of N_action actions. The
// learner acts on the newest valid observation; with honour_validity a
// transition is learned only when both of its observations are valid (the
// paper's halting), without it corrupted observations are learned as if true.
// Success is judged on the true TTP positions.
struct ToyTrial {
  double final_error_px = 0.0;       // |e| after the last test action
  double best_error_px = 0.0;        // smallest |e| seen in the test episode
  int test_actions_to_success = -1;  // first test action after which |e| < 12.5 px
  bool success = false;              // final_error_px < 12.5 px (R > 0.08)
  bool diverged = false;             // the weights blew up during training
  Weights weights = Weights::Zero();
};

// Not for the cycle (a few thousand decisions). plant_seed draws the plant, the
// learner uses cfg.seed.
ToyTrial run_toy_trial(const LearnerConfig& cfg, std::uint64_t plant_seed,
                       const ToyPlantConfig& plant = ToyPlantConfig{},
                       bool honour_validity = true) noexcept;

}  // namespace tissueq::learning
