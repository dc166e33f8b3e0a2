#pragma once
// One decision rule behind the controller's episode loop. The loop
// (control::Controller) owns everything but the rule: observing, the episode
// phases, timing, moving the graspers and safety (libfranka's "the loop owns
// everything but the callback", PX4's library/module split). A rule owns what
// to do with what was seen: learn from the last move, choose the next action,
// say when the episode is over. The Q-learner (q_learner.hpp), the random
// baseline (random_policy.hpp) and the Broyden servo (broyden_servo.hpp)
// implement it.
//
// It lives in learning/, not control/: everything it speaks of (State, action
// indices, MoveMask, the grasper displacement in action steps) is learning's
// vocabulary, so the interface needs nothing of control and every rule is
// unit-tested alone (tests/unit/learning/test_decision_rules.cpp) with no HAL,
// clock or bus; control depends on learning already.
//
// Call pattern (what Controller does):
//   rule.set_mode(train ? Mode::kTrain : Mode::kGreedyTest);  // configure, once
//   rule.begin_episode(n);                                     // each episode
//   for each observation s' after a move a (dq) from s:
//     StepResult r = rule.learn({s, a, dq, R(s'), s', valid, mask(s')});
//     Decision d = rule.choose(s', mask(s'));
//     if (testing && rule.stops(d, R(s'))) the episode is over;
//
// Real-time: every method is noexcept, allocation-free and bounded, and every
// implementation is fixed-size.
#include <cstdint>

#include "tissueq/learning/types.hpp"

namespace tissueq::learning {

enum class Mode : std::uint8_t {
  kTrain = 0,       // epsilon-greedy selection, TD updates
  kGreedyTest = 1,  // epsilon = 0, alpha = 0
};

// What a choice was and why (for logs).
struct Decision {
  int action = kStillAction;  // 0..24
  double q = 0.0;             // Q(s, action) (learner only)
  double max_q = 0.0;         // max_a Q(s, a) (learner only)
  int greedy_action = kStillAction;
  double epsilon = 0.0;   // the exploration probability used
  bool explored = false;  // true: a random action was drawn
};

// What a learning step did (for logs).
struct StepResult {
  double q = 0.0;         // Q(s, a) before the update
  double max_q_next = 0;  // max_a' Q(s', a')
  double reward = 0.0;    // r as given
  double td_error = 0.0;  // r + gamma * max_q_next - q
  double alpha = 0.0;     // step size used (0 when not updated)
  double epsilon = 0.0;   // epsilon at this schedule point
  bool updated = false;   // the rule's parameters changed (weights, Jacobian)
  bool diverged = false;  // weights not finite or beyond divergence_limit
};

// One move and what it led to.
struct Transition {
  State s;                    // the state the action was chosen in
  int action = kStillAction;  // the action taken (0..24)
  // The graspers' displacement the action really made, in action steps
  // (1x, 1y, 2x, 2y): the action's components unless the safety limits
  // pulled the target back.
  Vec4 dq = Vec4::Zero();
  double reward = 0.0;  // R(s')
  State s_next;         // the state observed after the move
  bool valid = false;   // both s and s' came from valid observations (no occlusion)
  MoveMask next_mask;   // the moves allowed in s'
};

class DecisionRule {
 public:
  virtual ~DecisionRule() = default;

  // Training or greedy testing, set once before a run (not in the cycle).
  virtual void set_mode(Mode m) noexcept = 0;
  // Episode n_episode (0-based) starts. Real-time safe.
  virtual void begin_episode(int n_episode) noexcept = 0;
  // Learns from one move. A transition with valid = false must not be learned
  // from (the paper halts updates while vision is lost). Real-time safe.
  virtual StepResult learn(const Transition& t) noexcept = 0;
  // The next action for s among those `mask` allows (a rule may ignore the
  // mask: the baselines do, and the safety supervisor pulls their targets
  // back). Real-time safe.
  virtual Decision choose(const State& s, const MoveMask& mask) noexcept = 0;
  // The stop rule of a test episode: true when choice `d` made at a state of
  // reward r ends it. Real-time safe.
  virtual bool stops(const Decision& d, double r) const noexcept = 0;
  // R(s) above this is success (the paper's 0.08). Real-time safe.
  virtual double success_reward() const noexcept = 0;

 protected:
  DecisionRule() = default;
  DecisionRule(const DecisionRule&) = default;
  DecisionRule(DecisionRule&&) = default;
  DecisionRule& operator=(const DecisionRule&) = default;
  DecisionRule& operator=(DecisionRule&&) = default;
};

}  // namespace tissueq::learning
