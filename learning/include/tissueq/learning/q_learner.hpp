#pragma once
// The paper's linear approximate Q-learner (section II.B, Algorithm 1):
//   Q(s, a; w) = w . f(s, a),  w in R^17 initialised uniformly in [-0.5, 0.5]
//   TD update (equation 4):  w += alpha * (r + gamma * max_a' Q(s', a') - Q(s, a)) * f(s, a)
// with epsilon-greedy selection on the paper's epsilon-decreasing schedule and
// the cyclical learning rate of schedules.hpp.
//
// Real-time: every method is noexcept, allocation-free and bounded; the object is
// fixed-size. Configure once (constructor / reset), then call from the cycle.
//
// Call pattern of one training action (Algorithm 1, lines 9-15):
//   Decision d = learner.select(s);                  // epsilon-greedy at the current point
//   ... take action d.action, observe s' ...
//   StepResult r = learner.update(s, d.action, reward(s'), s', s'_valid);
//   // update() advances the schedule point by one action, valid or not.
// and of an episode: learner.begin_episode(n) before its first action.
// Testing (greedy, epsilon = 0, alpha = 0): set_mode(Mode::kGreedyTest); select()
// is then greedy and update() leaves w alone (it still reports q and td_error).
#include <array>
#include <cstdint>
#include <limits>

#include "tissueq/learning/decision_rule.hpp"
#include "tissueq/learning/features.hpp"
#include "tissueq/learning/rng.hpp"
#include "tissueq/learning/schedules.hpp"
#include "tissueq/learning/types.hpp"

namespace tissueq::learning {

struct LearnerConfig {
  FeatureConfig features{};
  EpsilonSchedule epsilon{};
  LearningRateSchedule learning_rate{};
  double gamma = 0.9;
  std::uint64_t seed = 1;  // weights' initialisation and exploration draws
  // Once some |w_i| exceeds this (or is not finite) after an update, further
  // updates stop and StepResult::diverged is set: the weights are then
  // meaningless and the caller should stop training. 0: only the finite check.
  double divergence_limit = 1e9;
  // Our choice where the paper leaves the step size open: when true, the step
  // is alpha / max(1, |f|^2) (normalised LMS), so that one transition never
  // moves Q(s, a) past its TD target (alpha |f|^2 <= alpha < 2). Off by
  // default (the toy-plant figures of docs/learning.md); the closed loop on the
  // simulated plant turns it on (docs/reproduction.md).
  bool normalized_step = false;
  // Our choice where the paper's random start leaves the stop feature's weight
  // to chance: when finite, w_17 starts at this value instead of its
  // U[-0.5, 0.5] draw (the 17 draws are still made, so every other weight and
  // the exploration stream are unchanged). f_17 is on only for "both still"
  // inside the success region, which exploration rarely tries there: a w_17
  // drawn below the moves' Q values near the goal is then never trained and the
  // greedy policy never stops (docs/reproduction.md). The closed loop sets it to
  // success_reward / (1 - gamma), the value of staying at the success threshold
  // forever (the fixed point of the TD update of f_17). NaN (the default): the
  // paper's draw.
  double stop_weight_init = std::numeric_limits<double>::quiet_NaN();

  // The paper's own form: raw pixel features, alpha = K / (K + n), not cyclical.
  static LearnerConfig paper(double k = 1000.0) noexcept;
  // Sets N_episode and N_action in both schedules (they must agree).
  void set_budget(int episodes, int actions_per_episode) noexcept {
    epsilon.episodes = episodes;
    epsilon.actions_per_episode = actions_per_episode;
    learning_rate.actions_per_episode = actions_per_episode;
  }
  // nullptr when usable, else a static message naming the field at fault.
  const char* validate() const noexcept;
};

// Everything of a QLearner that determines its future besides its config: the
// weights, the exploration stream's state, the schedule point (epsilon and the
// cyclical learning rate are functions of it) and the divergence latch. A
// fixed-size value (no heap): a checkpoint's copy (system/checkpoint.hpp).
struct LearnerState {
  std::array<double, kFeatures> w{};
  Rng::State rng{};
  SchedulePoint point{};
  bool diverged = false;
};

// A DecisionRule (decision_rule.hpp): learn() is update(), choose() is select(),
// the stop rule is the paper's f17 (greedy "both still" with R(s) > success_reward).
class QLearner final : public DecisionRule {
 public:
  // Configures and initialises w from cfg.seed. A config that fails validate()
  // is replaced by the default one (check validate() first; configured() tells).
  explicit QLearner(const LearnerConfig& cfg = LearnerConfig{}) noexcept;

  // Re-initialises w from the seed, the exploration stream and the schedule
  // point (episode 0, action 0), mode kTrain. Not for the cycle (cheap, but it
  // forgets what was learned).
  void reset(const LearnerConfig& cfg) noexcept;
  bool configured() const noexcept { return configured_; }
  const LearnerConfig& config() const noexcept { return cfg_; }

  // Starts episode n_episode (0-based): n_action = 0. Real-time safe.
  void begin_episode(int n_episode) noexcept override;
  SchedulePoint point() const noexcept { return point_; }
  // Moves to an explicit schedule point (resuming a run). Real-time safe.
  void set_point(SchedulePoint p) noexcept { point_ = p; }

  void set_mode(Mode m) noexcept override { mode_ = m; }
  Mode mode() const noexcept { return mode_; }

  // Current epsilon and alpha (0 in test mode). Real-time safe.
  double epsilon() const noexcept;
  double alpha() const noexcept;

  // Q(s, a) = w . f(s, a) (a outside [0, 25) is read as the still action).
  // Real-time safe.
  double q(const State& s, int a) const noexcept;
  // max_a Q(s, a); *argmax (if given) gets the greedy action, ties to the lowest
  // index. Real-time safe.
  // Over the actions `mask` allows (default: all 25).
  double max_q(const State& s, int* argmax = nullptr,
               const MoveMask& mask = kEveryMove) const noexcept;
  // The greedy action of s (deterministic). Real-time safe.
  int greedy(const State& s) const noexcept;

  // Epsilon-greedy choice at the current schedule point (greedy in test mode)
  // among the actions `mask` allows. Draws from the learner's own stream, two
  // draws whatever the outcome; a random action whose move a grasper may not
  // make has that grasper stay still instead (the stream is unchanged by masks).
  // Real-time safe.
  Decision select(const State& s, const MoveMask& mask = kEveryMove) noexcept;

  // One TD step (equation 4) for the transition (s, a, r, s'), then advances the
  // schedule point by one action (n_action + 1). observation_valid = false halts
  // the weight change but still advances the point, as the actions go on: pass
  // false unless both s and s' came from valid observations (no occlusion, both
  // TTPs found). An action outside [0, 25) is not learned either. Real-time safe.
  // next_mask: the moves allowed in s' (for max_a' Q(s', a')).
  StepResult update(const State& s, int a, double r, const State& s_next,
                    bool observation_valid = true, const MoveMask& next_mask = kEveryMove) noexcept;

  // DecisionRule: update(t.s, t.action, t.reward, t.s_next, t.valid, t.next_mask)
  // (t.dq is not used). StepResult::updated is false when the step was halted:
  // invalid observation or action, test mode, non-finite r or td_error, or
  // diverged earlier. Real-time safe.
  StepResult learn(const Transition& t) noexcept override;
  // DecisionRule: select(s, mask). Real-time safe.
  Decision choose(const State& s, const MoveMask& mask) noexcept override {
    return select(s, mask);
  }
  // f17: the greedy action is "both still" and r > success_reward. Real-time safe.
  bool stops(const Decision& d, double r) const noexcept override {
    return d.greedy_action == kStillAction && r > cfg_.features.success_reward;
  }
  double success_reward() const noexcept override { return cfg_.features.success_reward; }

  const Weights& weights() const noexcept { return w_; }
  // Loads weights (a policy file's); clears the divergence latch.
  void set_weights(const Weights& w) noexcept {
    w_ = w;
    diverged_ = false;
  }
  bool diverged() const noexcept { return diverged_; }

  // The learner's state (a copy, no allocation) and back: restore() after
  // reset()/construction with the same config continues exactly where
  // snapshot() was taken (mode is not part of it). Real-time safe.
  LearnerState snapshot() const noexcept;
  void restore(const LearnerState& st) noexcept;

 private:
  LearnerConfig cfg_{};
  Weights w_ = Weights::Zero();
  Rng rng_{};
  SchedulePoint point_{};
  Mode mode_ = Mode::kTrain;
  bool configured_ = false;
  bool diverged_ = false;
};

}  // namespace tissueq::learning
