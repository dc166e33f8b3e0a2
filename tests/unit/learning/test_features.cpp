// Features, Q values and the reward against hand-computed numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "tissueq/learning/features.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/learning/rng.hpp"
#include "tissueq/learning/types.hpp"

using namespace tissueq::learning;

namespace {

// e = d - t = (3, -2, 1, 4); |e|^2 = 30.
State example_state() {
  State s;
  s.t = {Eigen::Vector2d(100, 100), Eigen::Vector2d(200, 200)};
  s.d = {Eigen::Vector2d(103, 98), Eigen::Vector2d(201, 204)};
  return s;
}

Weights ramp() {  // w_i = 0.01 * i, i = 1..17
  Weights w;
  for (int i = 0; i < kFeatures; ++i) w(i) = 0.01 * (i + 1);
  return w;
}

}  // namespace

TEST(Actions, NumberingIsFiveTimesGrasperOnePlusGrasperTwo) {
  EXPECT_EQ(action_components(0), (std::array<int, 4>{0, 0, 0, 0}));
  EXPECT_EQ(action_components(1), (std::array<int, 4>{0, 0, 1, 0}));     // g2 +x
  EXPECT_EQ(action_components(4), (std::array<int, 4>{0, 0, 0, -1}));    // g2 -y
  EXPECT_EQ(action_components(5), (std::array<int, 4>{1, 0, 0, 0}));     // g1 +x
  EXPECT_EQ(action_components(8), (std::array<int, 4>{1, 0, 0, 1}));     // g1 +x, g2 +y
  EXPECT_EQ(action_components(14), (std::array<int, 4>{-1, 0, 0, -1}));  // g1 -x, g2 -y
  EXPECT_EQ(action_components(24), (std::array<int, 4>{0, -1, 0, -1}));
  EXPECT_EQ(action_components(99), action_components(0));  // out of range: still
  for (int a = 0; a < kActions; ++a) {
    const auto c = action_components(a);
    EXPECT_EQ(action_from_components(c[0], c[1], c[2], c[3]), a);
  }
  EXPECT_EQ(action_from_components(1, 1, 0, 0), -1);  // one grasper on both axes
  EXPECT_EQ(action_from_components(2, 0, 0, 0), -1);
  EXPECT_EQ(action_index(5, 0), -1);
}

TEST(Reward, IsReciprocalErrorNorm) {
  EXPECT_DOUBLE_EQ(reward(example_state()), 1.0 / std::sqrt(30.0 + 1e-8));
  Vec4 e(12.5, 0, 0, 0);
  EXPECT_NEAR(reward_of_error(e), 0.08, 1e-10);  // the paper's 12.5 px threshold
  EXPECT_DOUBLE_EQ(reward_of_error(Vec4::Zero()), 1e4);
  EXPECT_NEAR(error_norm_of_reward(0.08), 12.5, 1e-9);
}

TEST(Features, HandComputedRawForm) {
  const State s = example_state();
  // a = 8: (a_1x, a_1y, a_2x, a_2y) = (1, 0, 0, 1).
  const FeatureVector f = features(s, 8, FeatureConfig::paper());
  const double expected[kFeatures] = {3, 0, 0, 3, -2, 0, 0, -2, 1, 0, 0, 1, 4, 0, 0, 4, 0};
  for (int i = 0; i < kFeatures; ++i) EXPECT_DOUBLE_EQ(f(i), expected[i]) << "f_" << i + 1;
  // Still action: f_1..f_16 vanish; R = 0.18 > 0.08 so f_17 = 1.
  const FeatureVector f0 = features(s, kStillAction, FeatureConfig::paper());
  EXPECT_EQ(f0.head<16>().squaredNorm(), 0.0);
  EXPECT_EQ(f0(16), 1.0);
  // A stricter threshold (R must exceed 0.2, |e| < 5 px): f_17 = 0.
  FeatureConfig strict = FeatureConfig::paper();
  strict.success_reward = 0.2;
  EXPECT_EQ(features(s, kStillAction, strict)(16), 0.0);
}

TEST(Features, NormalisedFormDividesOnlyThePixelErrors) {
  const State s = example_state();
  FeatureConfig cfg;
  cfg.error_scale_px = 100.0;
  const FeatureVector f = features(s, 8, cfg);
  EXPECT_DOUBLE_EQ(f(0), 0.03);
  EXPECT_DOUBLE_EQ(f(15), 0.04);
  EXPECT_EQ(features(s, kStillAction, cfg)(16), 1.0);  // threshold still on raw pixels
}

TEST(Features, QValuesByHandAndAllAtOnce) {
  const State s = example_state();
  const Weights w = ramp();
  const FeatureConfig cfg = FeatureConfig::paper();
  // Q(s, 8) = 3(.01+.04) - 2(.05+.08) + 1(.09+.12) + 4(.13+.16) = 1.26.
  EXPECT_NEAR(w.dot(features(s, 8, cfg)), 1.26, 1e-12);
  EXPECT_NEAR(w.dot(features(s, 0, cfg)), 0.17, 1e-12);
  std::array<double, kActions> q{};
  q_all(w, state_features(s, cfg), q);
  for (int a = 0; a < kActions; ++a)
    EXPECT_NEAR(q[static_cast<std::size_t>(a)], w.dot(features(s, a, cfg)), 1e-12) << a;
}

TEST(Features, ArgmaxBreaksTiesToTheLowestIndexAndSkipsNaN) {
  std::array<double, kActions> q{};
  EXPECT_EQ(argmax_lowest(q), 0);  // all equal
  q[7] = 1.0;
  q[3] = 1.0;
  EXPECT_EQ(argmax_lowest(q), 3);
  q[0] = std::nan("");
  EXPECT_EQ(argmax_lowest(q), 3);
}

TEST(Features, BestActionEqualsTheFullArgmax) {
  tissueq::learning::Rng rng(99);
  for (int trial = 0; trial < 20000; ++trial) {
    Weights w;
    for (int i = 0; i < kFeatures; ++i) w(i) = rng.uniform(-1, 1);
    State s;
    const double spread = trial % 3 == 0 ? 6.0 : 80.0;  // some trials in success (R > 0.08)
    s.t = {Eigen::Vector2d(rng.uniform(0, 640), rng.uniform(0, 480)),
           Eigen::Vector2d(rng.uniform(0, 640), rng.uniform(0, 480))};
    s.d = {s.t[0] + Eigen::Vector2d(rng.uniform(-spread, spread), rng.uniform(-spread, spread)),
           s.t[1] + Eigen::Vector2d(rng.uniform(-spread, spread), rng.uniform(-spread, spread))};
    const StateFeatures sf = state_features(s, FeatureConfig{});
    std::array<double, kActions> q{};
    q_all(w, sf, q);
    const BestAction b = best_action(w, sf);
    ASSERT_EQ(b.action, argmax_lowest(q)) << trial;
    ASSERT_DOUBLE_EQ(b.q, q[static_cast<std::size_t>(b.action)]);
  }
}

TEST(Features, BestActionEdgeCasesTiesAndNaN) {
  State s;  // e = 0: success, g = 0
  Weights w = Weights::Zero();
  EXPECT_EQ(best_action(w, state_features(s, FeatureConfig{})).action, kStillAction);
  w(16) = -1.0;  // still is worse than any (zero-valued) move: the lowest such is a = 1
  const BestAction b = best_action(w, state_features(s, FeatureConfig{}));
  EXPECT_EQ(b.action, 1);
  EXPECT_EQ(b.q, 0.0);
  w.setConstant(std::nan(""));
  s.d[0] = Eigen::Vector2d(50, 50);
  EXPECT_EQ(best_action(w, state_features(s, FeatureConfig{})).action, kStillAction);
}
