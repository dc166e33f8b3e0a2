#pragma once
// Baseline: model-free visual servoing with an image Jacobian estimated online by
// Broyden's rank-one update, the data-driven approach the paper cites from
// Alambeigi et al. (2018, 2019). J (4x4) maps a grasper displacement
// dq = (dq_1x, dq_1y, dq_2x, dq_2y), in action steps, to the TTPs' pixel
// displacement dt. After each move:
//   J += beta * (dt - J dq) dq' / (dq' dq)             (Broyden, "good" form)
// Control, either
//   discrete: the action a of the 25 minimising the predicted |e - J a|^2
//             (ties to the lowest index; "both still" once R(s) > success_reward),
//   continuous: dq = (J'J + mu I)^-1 J' e, scaled so that no axis exceeds max_step.
// Before the first control action it probes: one step along each of the four axes
// (g1 +x, g1 +y, g2 +x, g2 +y), which on a linear plant makes J exact.
//
// As a DecisionRule (decision_rule.hpp): learn() is observe() from the move's
// real displacement (Transition::dq) between valid views, choose() is the
// discrete select() (the move mask is ignored, as measured in the learner
// issue: the safety supervisor pulls a refused target back and dq says so),
// and the episode stops when it chooses "both still" with R(s) > success_reward.
// J and the probe sequence carry over episodes; the mode changes nothing.
#include "tissueq/learning/decision_rule.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/learning/types.hpp"

namespace tissueq::learning {

struct BroydenConfig {
  double beta = 1.0;      // Broyden gain in (0, 1]
  bool probe = true;      // take the four probe steps first
  double damping = 1e-3;  // mu of the continuous step
  double max_step = 1.0;  // largest continuous step per axis, action steps
  double success_reward = kPaperSuccessReward;
  double min_motion_sq = 1e-12;  // |dq|^2 below this: no update (nothing was learned)
};

class BroydenServo final : public DecisionRule {
 public:
  // initial_jacobian: the guess before any data (pixels per step).
  explicit BroydenServo(const BroydenConfig& cfg = BroydenConfig{},
                        const Mat4& initial_jacobian = Mat4::Identity()) noexcept;

  // Restarts the probe sequence and forgets J (back to the initial guess). Not
  // needed between episodes: J carries over.
  void reset() noexcept;

  // The next discrete action for s. Real-time safe.
  int select(const State& s) noexcept;
  // The next continuous grasper step for s (action-step units). Real-time safe.
  Vec4 continuous_step(const State& s) const noexcept;

  // Broyden update from a move dq that took s to s_next. true: J changed
  // (false: |dq|^2 <= min_motion_sq, or the update was not finite). Real-time safe.
  bool observe(const Vec4& dq, const State& s, const State& s_next) noexcept;
  bool observe(int a, const State& s, const State& s_next) noexcept {
    return observe(action_vector(a), s, s_next);
  }

  // DecisionRule. Real-time safe.
  void set_mode(Mode) noexcept override {}
  void begin_episode(int) noexcept override {}
  StepResult learn(const Transition& t) noexcept override;
  Decision choose(const State& s, const MoveMask& mask) noexcept override;
  bool stops(const Decision& d, double r) const noexcept override {
    return d.action == kStillAction && r > cfg_.success_reward;
  }
  double success_reward() const noexcept override { return cfg_.success_reward; }

  const Mat4& jacobian() const noexcept { return j_; }
  bool probing() const noexcept { return cfg_.probe && probe_index_ < 4; }

 private:
  BroydenConfig cfg_;
  Mat4 j0_;
  Mat4 j_;
  int probe_index_ = 0;
};

}  // namespace tissueq::learning
