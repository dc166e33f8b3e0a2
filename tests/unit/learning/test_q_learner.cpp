// The learner: one TD update by hand, halting, test mode, determinism, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "alloc_guard.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/learning/toy_plant.hpp"

using namespace tissueq::learning;

namespace {

State make_state(double t1x, double t1y, double t2x, double t2y) {
  State s;
  s.t = {Eigen::Vector2d(t1x, t1y), Eigen::Vector2d(t2x, t2y)};
  s.d = {Eigen::Vector2d(103, 98), Eigen::Vector2d(201, 204)};
  return s;
}

Weights ramp() {
  Weights w;
  for (int i = 0; i < kFeatures; ++i) w(i) = 0.01 * (i + 1);
  return w;
}

}  // namespace

TEST(QLearner, WeightsStartUniformInHalfUnitAndDependOnTheSeed) {
  LearnerConfig cfg;
  cfg.seed = 11;
  const QLearner a(cfg);
  ASSERT_TRUE(a.configured());
  EXPECT_LE(a.weights().maxCoeff(), 0.5);
  EXPECT_GE(a.weights().minCoeff(), -0.5);
  // The first draw of seed 11's stream, minus 0.5.
  Rng r(11);
  EXPECT_DOUBLE_EQ(a.weights()(0), r.uniform() - 0.5);
  cfg.seed = 12;
  EXPECT_NE(QLearner(cfg).weights(), a.weights());
}

TEST(QLearner, StopWeightInitSetsOnlyW17AndKeepsTheStream) {
  LearnerConfig cfg;
  cfg.seed = 11;
  const QLearner paper(cfg);
  cfg.stop_weight_init = 0.08 / (1.0 - 0.9);
  QLearner prior(cfg);
  EXPECT_DOUBLE_EQ(prior.weights()(kFeatures - 1), 0.8);
  EXPECT_NE(paper.weights()(kFeatures - 1), 0.8);
  // f1..f16 are the paper's draws of the same seed (all 17 are drawn).
  for (int i = 0; i + 1 < kFeatures; ++i) EXPECT_EQ(prior.weights()(i), paper.weights()(i)) << i;
  // ... and the exploration stream after them is the same.
  QLearner paper2(LearnerConfig{paper.config()});
  const State s = make_state(100, 100, 200, 200);
  for (int k = 0; k < 50; ++k) {
    const Decision a = paper2.select(s);
    const Decision b = prior.select(s);
    EXPECT_EQ(a.explored, b.explored) << k;
    if (a.explored) {
      EXPECT_EQ(a.action, b.action) << k;
    }
  }
  // An infinite start is refused; NaN is the paper's draw.
  cfg.stop_weight_init = std::numeric_limits<double>::infinity();
  EXPECT_STREQ(cfg.validate(), "stop_weight_init: must be finite or NaN (the paper's draw)");
  EXPECT_FALSE(QLearner(cfg).configured());
}

TEST(QLearner, InvalidConfigIsReportedAndReplaced) {
  LearnerConfig cfg;
  cfg.gamma = 1.5;
  EXPECT_STREQ(cfg.validate(), "gamma: must be in [0, 1)");
  EXPECT_FALSE(QLearner(cfg).configured());
  cfg = LearnerConfig{};
  cfg.features.error_scale_px = 0;
  EXPECT_NE(cfg.validate(), nullptr);
  EXPECT_EQ(LearnerConfig{}.validate(), nullptr);
  cfg = LearnerConfig{};
  cfg.epsilon.actions_per_episode = 100;  // schedules disagree on N_action
  EXPECT_STREQ(cfg.validate(),
               "learning_rate.actions_per_episode must equal epsilon.actions_per_episode");
  cfg.set_budget(5, 100);
  EXPECT_EQ(cfg.validate(), nullptr);
  EXPECT_EQ(LearnerConfig::paper().validate(), nullptr);
}

TEST(QLearner, OneTdUpdateByHand) {
  QLearner l(LearnerConfig::paper(1000.0));  // raw features, alpha = K / (K + n), gamma 0.9
  l.set_weights(ramp());
  l.set_point({2, 100});                               // n = 500: alpha = 1000 / 1500
  const State s = make_state(100, 100, 200, 200);      // e = (3, -2, 1, 4)
  const State s_next = make_state(102, 99, 201, 203);  // e' = (1, -1, 0, 1)
  // Q(s, 8) = 1.26 (test_features). max_a' Q(s', a'): g = W'e' = (.09, .10, .11, .12),
  // best moves g1 +y (.10) and g2 +y (.12): a' = 5*3 + 3 = 18, Q = .22 > Q(s', 0) = .17.
  int best = -1;
  EXPECT_NEAR(l.max_q(s_next, &best), 0.22, 1e-12);
  EXPECT_EQ(best, 18);
  const double r = reward(s_next);
  EXPECT_DOUBLE_EQ(r, 1.0 / std::sqrt(3.0 + 1e-8));
  const StepResult out = l.update(s, 8, r, s_next, true);
  const double td = r + 0.9 * 0.22 - 1.26;
  const double alpha = 1000.0 / 1500.0;
  EXPECT_TRUE(out.updated);
  EXPECT_FALSE(out.diverged);
  EXPECT_NEAR(out.q, 1.26, 1e-12);
  EXPECT_NEAR(out.max_q_next, 0.22, 1e-12);
  EXPECT_NEAR(out.td_error, td, 1e-12);
  EXPECT_DOUBLE_EQ(out.alpha, alpha);
  EXPECT_DOUBLE_EQ(out.epsilon, 0.75);
  const double f[kFeatures] = {3, 0, 0, 3, -2, 0, 0, -2, 1, 0, 0, 1, 4, 0, 0, 4, 0};
  for (int i = 0; i < kFeatures; ++i)
    EXPECT_NEAR(l.weights()(i), 0.01 * (i + 1) + alpha * td * f[i], 1e-12) << i;
  EXPECT_EQ(l.point().n_action, 101);  // advanced by one action
}

TEST(QLearner, NormalisedStepDividesAlphaByTheFeatureNormAboveOne) {
  LearnerConfig cfg = LearnerConfig::paper(1000.0);
  cfg.normalized_step = true;
  QLearner l(cfg);
  l.set_weights(ramp());
  l.set_point({2, 100});                               // alpha = 1000 / 1500
  const State s = make_state(100, 100, 200, 200);      // e = (3, -2, 1, 4)
  const State s_next = make_state(102, 99, 201, 203);  // as in OneTdUpdateByHand
  const double r = reward(s_next);
  const StepResult out = l.update(s, 8, r, s_next, true);
  const double td = r + 0.9 * 0.22 - 1.26;
  const double f2 = 2 * (9 + 4 + 1 + 16);  // a = 8 moves both graspers: |f|^2 = 2 |e|^2
  const double alpha = (1000.0 / 1500.0) / f2;
  EXPECT_NEAR(out.alpha, alpha, 1e-15);
  const double f[kFeatures] = {3, 0, 0, 3, -2, 0, 0, -2, 1, 0, 0, 1, 4, 0, 0, 4, 0};
  for (int i = 0; i < kFeatures; ++i)
    EXPECT_NEAR(l.weights()(i), 0.01 * (i + 1) + alpha * td * f[i], 1e-12) << i;
  // |f|^2 <= 1 (errors scaled by 10 px: |f|^2 = 0.6): alpha unchanged.
  cfg.features.error_scale_px = 10.0;
  QLearner small(cfg);
  small.set_weights(ramp());
  small.set_point({2, 100});
  EXPECT_DOUBLE_EQ(small.update(s, 8, r, s_next, true).alpha, 1000.0 / 1500.0);
}

TEST(QLearner, InvalidObservationHaltsTheUpdateButNotTheSchedule) {
  QLearner l(LearnerConfig::paper());
  l.set_weights(ramp());
  const State s = make_state(100, 100, 200, 200);
  const State s_next = make_state(102, 99, 201, 203);
  const StepResult out = l.update(s, 8, reward(s_next), s_next, false);
  EXPECT_FALSE(out.updated);
  EXPECT_EQ(out.alpha, 0.0);
  EXPECT_EQ(l.weights(), ramp());
  EXPECT_EQ(l.point().n_action, 1);
  // Valid again: updates resume.
  EXPECT_TRUE(l.update(s, 8, reward(s_next), s_next, true).updated);
  EXPECT_NE(l.weights(), ramp());
}

TEST(QLearner, NonFiniteRewardIsNotLearned) {
  QLearner l(LearnerConfig::paper());
  l.set_weights(ramp());
  const State s = make_state(100, 100, 200, 200);
  EXPECT_FALSE(l.update(s, 8, std::nan(""), s, true).updated);
  EXPECT_EQ(l.weights(), ramp());
  EXPECT_FALSE(l.update(s, 25, 0.1, s, true).updated);
  EXPECT_FALSE(l.update(s, -1, 0.1, s, true).updated);
  EXPECT_EQ(l.weights(), ramp());
}

TEST(QLearner, GreedyTestModeNeitherExploresNorLearns) {
  LearnerConfig cfg;
  QLearner l(cfg);
  l.set_weights(ramp());
  l.set_mode(Mode::kGreedyTest);
  const State s = make_state(100, 100, 200, 200);
  EXPECT_EQ(l.epsilon(), 0.0);
  EXPECT_EQ(l.alpha(), 0.0);
  for (int i = 0; i < 100; ++i) {
    const Decision d = l.select(s);
    EXPECT_FALSE(d.explored);
    EXPECT_EQ(d.action, l.greedy(s));
  }
  const StepResult out = l.update(s, 3, 0.5, s, true);
  EXPECT_FALSE(out.updated);
  EXPECT_EQ(l.weights(), ramp());
}

TEST(QLearner, EpsilonOneExploresAlwaysAndDrawsAreReproducible) {
  QLearner a{LearnerConfig{}}, b{LearnerConfig{}};
  const State s = make_state(100, 100, 200, 200);
  int explored = 0;
  for (int i = 0; i < 50; ++i) {
    const Decision da = a.select(s), db = b.select(s);
    EXPECT_EQ(da.action, db.action);
    EXPECT_DOUBLE_EQ(da.epsilon, 1.0);  // point (0, 0) until update() advances it
    explored += da.explored;
  }
  EXPECT_GE(explored, 49);  // u < 1 except with probability 2^-53 per draw
}

TEST(QLearner, MaskedMovesAreNeverChosenAndNotInTheMaxOverNextActions) {
  // Grasper 1 may not move +x or +y, grasper 2 not -x.
  MoveMask mask;
  mask.allowed = {static_cast<std::uint8_t>(0x1F & ~(1U << 1) & ~(1U << 3)),
                  static_cast<std::uint8_t>(0x1F & ~(1U << 2))};
  const State s = make_state(100, 100, 200, 200);
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    LearnerConfig cfg;
    cfg.seed = seed;
    QLearner masked(cfg), open(cfg);
    // Greedy among the allowed: brute force over the 25 Q values.
    double best = -1e300;
    int best_a = -1;
    for (int a = 0; a < kActions; ++a)
      if (mask.allows_action(a) && masked.q(s, a) > best) best = masked.q(s, a), best_a = a;
    EXPECT_NEAR(masked.max_q(s, nullptr, mask), best, 1e-12);  // h1 + h2 vs w . f rounding
    int arg = -1;
    masked.max_q(s, &arg, mask);
    EXPECT_EQ(arg, best_a);
    EXPECT_GE(open.max_q(s), best - 1e-12);
    for (int i = 0; i < 30; ++i) {  // epsilon = 1: every action is a random draw
      const Decision dm = masked.select(s, mask), d = open.select(s);
      ASSERT_TRUE(mask.allows_action(dm.action)) << dm.action;
      // The same draws: a grasper's allowed move is kept, a refused one is "still".
      const int m1 = d.action / kMoves, m2 = d.action % kMoves;
      EXPECT_EQ(dm.action, action_index(mask.allows(0, m1) ? m1 : 0, mask.allows(1, m2) ? m2 : 0));
    }
    // The TD target's max runs over s' allowed actions.
    QLearner u1(cfg), u2(cfg);
    const StepResult a = u1.update(s, 0, 0.05, s, true, mask);
    const StepResult b = u2.update(s, 0, 0.05, s, true);
    EXPECT_NEAR(a.max_q_next, best, 1e-12);
    EXPECT_DOUBLE_EQ(b.max_q_next, open.max_q(s));
  }
}

TEST(QLearner, SameSeedSameRunDifferentSeedDifferentRun) {
  LearnerConfig cfg;
  cfg.seed = 77;
  const ToyTrial a = run_toy_trial(cfg, 5), b = run_toy_trial(cfg, 5);
  EXPECT_EQ(a.weights, b.weights);  // bit for bit
  EXPECT_EQ(a.final_error_px, b.final_error_px);
  cfg.seed = 78;
  EXPECT_NE(run_toy_trial(cfg, 5).weights, a.weights);
}

TEST(QLearner, DivergenceLatchStopsUpdates) {
  LearnerConfig cfg = LearnerConfig::paper(1000.0);
  cfg.divergence_limit = 10.0;
  QLearner l(cfg);
  Weights w = Weights::Constant(9.0);
  l.set_weights(w);
  const State s = make_state(100, 100, 200, 200);
  const State far = make_state(-900, 900, 1200, -800);
  const StepResult first = l.update(s, 8, 1.0, far, true);  // big td error, alpha 1
  EXPECT_TRUE(first.updated);
  EXPECT_TRUE(first.diverged);
  const Weights after = l.weights();
  const StepResult second = l.update(s, 8, 1.0, far, true);
  EXPECT_FALSE(second.updated);
  EXPECT_TRUE(second.diverged);
  EXPECT_EQ(l.weights(), after);
  l.set_weights(w);
  EXPECT_FALSE(l.diverged());
}

TEST(QLearner, SelectAndUpdateDoNotAllocate) {
  QLearner l{LearnerConfig{}};
  ToyPlant plant(3);
  State s = plant.state();
  tissueq::test::AllocGuard guard;
  for (int i = 0; i < 1000; ++i) {
    const Decision d = l.select(s);
    const State& next = plant.step(d.action);
    const StepResult r = l.update(s, d.action, reward(next), next, (i % 7) != 0);
    (void)r;
    s = next;
    (void)l.q(s, i % kActions);
    (void)l.max_q(s);
  }
  EXPECT_EQ(guard.count(), 0u);
}

TEST(QLearner, RestoredSnapshotContinuesTheSameStream) {
  LearnerConfig cfg;
  cfg.seed = 21;
  QLearner a(cfg);
  State s;
  s.t[0] = {300, 200};
  s.t[1] = {340, 260};
  s.d[0] = {310, 215};
  s.d[1] = {330, 250};
  for (int i = 0; i < 50; ++i) {
    const Decision d = a.select(s);
    a.update(s, d.action, -0.3, s);
  }
  const LearnerState snap = a.snapshot();
  QLearner b(cfg);  // fresh: other weights, stream at its start
  b.restore(snap);
  for (int i = 0; i < 50; ++i) {
    const Decision da = a.select(s), db = b.select(s);
    ASSERT_EQ(da.action, db.action) << i;
    ASSERT_EQ(a.update(s, da.action, -0.2, s).td_error, b.update(s, db.action, -0.2, s).td_error);
  }
  EXPECT_EQ(a.weights(), b.weights());
  EXPECT_EQ(a.point().n_action, b.point().n_action);
  EXPECT_EQ(a.epsilon(), b.epsilon());
  EXPECT_EQ(a.alpha(), b.alpha());
}
