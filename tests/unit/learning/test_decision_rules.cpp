// Each decision rule behind learning::DecisionRule alone, on the toy plant: the
// interface is the rule's own API (select / update / observe), the stop rules,
// halting on invalid transitions, and no allocation.
#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "tissueq/learning/broyden_servo.hpp"
#include "tissueq/learning/decision_rule.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/learning/random_policy.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/learning/toy_plant.hpp"

using namespace tissueq::learning;

namespace {

struct Episode {
  int actions = 0;
  bool stopped = false;
};

// The Controller's decision sequence through the interface only: learn from
// the last move, choose, stop (when `stop`), move.
Episode run_episode(DecisionRule& rule, ToyPlant& plant, int budget, bool stop,
                    const MoveMask& mask = kEveryMove) {
  Episode e;
  State s_prev;
  int a_prev = kStillAction;
  for (int n = 0;; ++n) {
    const State s = plant.state();
    const double r = reward(s);
    if (n > 0)
      (void)rule.learn({.s = s_prev,
                        .action = a_prev,
                        .dq = action_vector(a_prev),
                        .reward = r,
                        .s_next = s,
                        .valid = true,
                        .next_mask = mask});
    if (n >= budget) break;
    const Decision d = rule.choose(s, mask);
    if (stop && rule.stops(d, r)) {
      e.stopped = true;
      break;
    }
    s_prev = s;
    a_prev = d.action;
    plant.step(d.action);
    ++e.actions;
  }
  return e;
}

State with_error(double ex) {
  State s;
  s.t = {Eigen::Vector2d(100, 100), Eigen::Vector2d(200, 200)};
  s.d = {Eigen::Vector2d(100 + ex, 100), Eigen::Vector2d(200, 200)};
  return s;
}

}  // namespace

TEST(DecisionRules, TheLearnerBehindTheInterfaceIsSelectAndUpdate) {
  LearnerConfig cfg;
  cfg.seed = 21;
  cfg.set_budget(2, 150);
  QLearner direct(cfg), behind(cfg);
  DecisionRule& rule = behind;
  rule.set_mode(Mode::kTrain);
  MoveMask mask;
  mask.allowed = {0x1F & ~(1U << 2), 0x1F & ~(1U << 3)};  // no g1 -x, no g2 +y
  ToyPlant plant(5);
  for (int ep = 0; ep < 2; ++ep) {
    plant.reset();
    direct.begin_episode(ep);
    rule.begin_episode(ep);
    for (int n = 0; n < 150; ++n) {
      const State s = plant.state();
      const Decision a = direct.select(s, mask);
      const Decision b = rule.choose(s, mask);
      ASSERT_EQ(a.action, b.action);
      EXPECT_EQ(a.explored, b.explored);
      EXPECT_DOUBLE_EQ(a.epsilon, b.epsilon);
      EXPECT_TRUE(mask.allows_action(b.action));
      const State& next = plant.step(a.action);
      const double r = reward(next);
      const StepResult u = direct.update(s, a.action, r, next, true, mask);
      const StepResult v = rule.learn({.s = s,
                                       .action = b.action,
                                       .dq = action_vector(b.action),
                                       .reward = r,
                                       .s_next = next,
                                       .valid = true,
                                       .next_mask = mask});
      EXPECT_DOUBLE_EQ(u.td_error, v.td_error);
      EXPECT_DOUBLE_EQ(u.alpha, v.alpha);
      EXPECT_EQ(u.updated, v.updated);
    }
  }
  EXPECT_EQ(direct.weights(), behind.weights());
  EXPECT_EQ(direct.point().n_action, behind.point().n_action);
}

TEST(DecisionRules, TheLearnerHaltsOnAnInvalidTransition) {
  QLearner l{LearnerConfig{}};
  DecisionRule& rule = l;
  const Weights before = l.weights();
  const StepResult r = rule.learn({.s = with_error(40),
                                   .action = 5,
                                   .dq = action_vector(5),
                                   .reward = reward(with_error(37)),
                                   .s_next = with_error(37),
                                   .valid = false,
                                   .next_mask = kEveryMove});
  EXPECT_FALSE(r.updated);
  EXPECT_EQ(l.weights(), before);
  EXPECT_EQ(l.point().n_action, 1) << "the schedule still advances";
}

TEST(DecisionRules, TheLearnersStopRuleIsF17) {
  LearnerConfig cfg;
  QLearner l(cfg);
  Weights w = Weights::Zero();
  w(kFeatures - 1) = 1.0;  // Q(s, still) = 1 inside the success region, else all 0
  w(0) = 0.01;             // f1 = e_1x a_1x: grasper 1 +x is greedy while e_1x > 0 ...
  l.set_weights(w);
  DecisionRule& rule = l;
  rule.set_mode(Mode::kGreedyTest);
  const State near = with_error(10.0);  // |e| = 10 px < 12.5: R > 0.08
  const State far = with_error(20.0);
  const Decision dn = rule.choose(near, kEveryMove);
  const Decision df = rule.choose(far, kEveryMove);
  EXPECT_EQ(dn.action, kStillAction) << "... but f17's weight wins inside";
  EXPECT_EQ(df.action, 5);
  EXPECT_FALSE(dn.explored);
  EXPECT_DOUBLE_EQ(dn.epsilon, 0.0);
  EXPECT_TRUE(rule.stops(dn, reward(near)));
  EXPECT_FALSE(rule.stops(df, reward(far)));
  EXPECT_FALSE(rule.stops(dn, reward(far))) << "still but R below the threshold";
  EXPECT_DOUBLE_EQ(rule.success_reward(), cfg.features.success_reward);
}

TEST(DecisionRules, RandomActionsAreSelectsStreamIgnoreTheMaskAndNeverStop) {
  RandomPolicy direct(9), behind(9, 0.05);
  DecisionRule& rule = behind;
  MoveMask none;
  none.allowed = {0x1, 0x1};  // only "still" allowed
  int moves = 0;
  for (int i = 0; i < 500; ++i) {
    const Decision d = rule.choose(with_error(1.0), none);
    ASSERT_EQ(d.action, direct.select());
    EXPECT_TRUE(d.explored);
    moves += d.action != kStillAction ? 1 : 0;
    EXPECT_FALSE(rule.stops(d, 1e4)) << "not even still at the goal";
    const StepResult r = rule.learn({.s = with_error(1.0),
                                     .action = d.action,
                                     .dq = action_vector(d.action),
                                     .reward = 0.5,
                                     .s_next = with_error(1.0),
                                     .valid = true,
                                     .next_mask = none});
    EXPECT_FALSE(r.updated);
  }
  EXPECT_GT(moves, 400) << "the learner issue's baseline: any of the 25";
  EXPECT_DOUBLE_EQ(rule.success_reward(), 0.05);
}

TEST(DecisionRules, BroydenLearnsFromTheRealDisplacementBetweenValidViews) {
  ToyPlant plant(4);
  BroydenServo servo;
  DecisionRule& rule = servo;
  // Halted: an invalid transition teaches nothing.
  const State s0 = plant.state();
  const Decision probe = rule.choose(s0, kEveryMove);
  const State s1 = plant.step(probe.action);
  StepResult r = rule.learn({.s = s0,
                             .action = probe.action,
                             .dq = action_vector(probe.action),
                             .reward = reward(s1),
                             .s_next = s1,
                             .valid = false,
                             .next_mask = kEveryMove});
  EXPECT_FALSE(r.updated);
  EXPECT_EQ(servo.jacobian(), Mat4::Identity());
  // No motion (a move the safety limits refused whole): nothing to learn.
  r = rule.learn({.s = s1,
                  .action = 5,
                  .dq = Vec4::Zero(),
                  .reward = reward(s1),
                  .s_next = s1,
                  .valid = true,
                  .next_mask = kEveryMove});
  EXPECT_FALSE(r.updated);
  // The remaining three probes, valid: with the first one replayed valid, J is exact.
  r = rule.learn({.s = s0,
                  .action = probe.action,
                  .dq = action_vector(probe.action),
                  .reward = reward(s1),
                  .s_next = s1,
                  .valid = true,
                  .next_mask = kEveryMove});
  EXPECT_TRUE(r.updated);
  State s = s1;
  for (int i = 0; i < 3; ++i) {
    const Decision d = rule.choose(s, kEveryMove);
    const State next = plant.step(d.action);
    EXPECT_TRUE(rule.learn({.s = s,
                            .action = d.action,
                            .dq = action_vector(d.action),
                            .reward = reward(next),
                            .s_next = next,
                            .valid = true,
                            .next_mask = kEveryMove})
                    .updated);
    s = next;
  }
  EXPECT_FALSE(servo.probing());
  EXPECT_NEAR((servo.jacobian() - plant.jacobian()).norm(), 0.0, 1e-9);
}

TEST(DecisionRules, BroydenStopsWhenItChoosesStillAtTheGoal) {
  BroydenConfig cfg;
  cfg.probe = false;
  BroydenServo servo(cfg, Mat4::Identity() * 3.0);
  DecisionRule& rule = servo;
  const State near = with_error(10.0), far = with_error(40.0);
  const Decision dn = rule.choose(near, kEveryMove);
  const Decision df = rule.choose(far, kEveryMove);
  EXPECT_EQ(dn.action, kStillAction);
  EXPECT_NE(df.action, kStillAction);
  EXPECT_TRUE(rule.stops(dn, reward(near)));
  EXPECT_FALSE(rule.stops(df, reward(far)));
  EXPECT_FALSE(rule.stops(dn, reward(far))) << "still below the threshold goes on";
}

TEST(DecisionRules, BehindTheInterfaceBroydenSolvesAndRandomDoesNot) {
  int broyden_solved = 0, random_solved = 0, random_actions = 0;
  for (int seed = 1; seed <= 100; ++seed) {
    ToyPlant a(static_cast<std::uint64_t>(seed));
    BroydenServo servo;
    const Episode e = run_episode(servo, a, 200, true);
    broyden_solved += e.stopped && reward(a.state()) > kPaperSuccessReward;
    ToyPlant b(static_cast<std::uint64_t>(seed));
    RandomPolicy random(static_cast<std::uint64_t>(seed));
    random_actions += run_episode(random, b, 200, true).actions;
    random_solved += reward(b.state()) > kPaperSuccessReward;
  }
  EXPECT_GE(broyden_solved, 99);
  EXPECT_LT(random_solved, 10);
  EXPECT_EQ(random_actions, 100 * 200) << "random actions never stop early";
}

TEST(DecisionRules, NoRuleAllocatesBehindTheInterface) {
  QLearner learner{LearnerConfig{}};
  BroydenServo servo;
  RandomPolicy random(2);
  for (DecisionRule* rule :
       {static_cast<DecisionRule*>(&learner), static_cast<DecisionRule*>(&servo),
        static_cast<DecisionRule*>(&random)}) {
    ToyPlant plant(2);
    tissueq::test::AllocGuard guard;
    rule->begin_episode(0);
    (void)run_episode(*rule, plant, 200, false);
    EXPECT_EQ(guard.count(), 0u);
  }
}
