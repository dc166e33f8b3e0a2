#pragma once
// Baseline: uniformly random actions from our own seeded stream (what epsilon = 1
// does). What any learner must beat on the same seeds.
#include <cstdint>

#include "tissueq/learning/decision_rule.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/learning/rng.hpp"
#include "tissueq/learning/types.hpp"

namespace tissueq::learning {

// A DecisionRule (decision_rule.hpp) that learns nothing, ignores the move mask
// (as measured in the learner issue: any of the 25, one draw per choice) and
// never stops early. success_reward only says what the caller counts as success.
class RandomPolicy final : public DecisionRule {
 public:
  explicit RandomPolicy(std::uint64_t seed = 1,
                        double success_reward = kPaperSuccessReward) noexcept
      : rng_(seed), success_reward_(success_reward) {}
  // An action index uniform in [0, 25). Real-time safe.
  int select() noexcept { return rng_.below(kActions); }
  int select(const State&) noexcept { return select(); }

  // DecisionRule. Real-time safe.
  void set_mode(Mode) noexcept override {}
  void begin_episode(int) noexcept override {}
  StepResult learn(const Transition& t) noexcept override {
    StepResult r;
    r.reward = t.reward;
    r.epsilon = 1.0;
    return r;
  }
  // select(): one draw; the choice is always a random one (epsilon 1).
  Decision choose(const State&, const MoveMask&) noexcept override {
    Decision d;
    d.action = select();
    d.epsilon = 1.0;
    d.explored = true;
    return d;
  }
  bool stops(const Decision&, double) const noexcept override { return false; }
  double success_reward() const noexcept override { return success_reward_; }

 private:
  Rng rng_;
  double success_reward_;
};

}  // namespace tissueq::learning
