#pragma once
// The paper's 17 features (section II.B "Features"):
//   f_i(s, a) = (d_kl - t_kl) * a_pq,  i = 1..16, k, p in {1, 2}, l, q in {x, y}
//   f_17(s, a) = 1 if R(s) > success_reward and a is "both still", else 0.
// Order used here (0-based index i - 1): 4 * j + m, with
//   j = 2 (k - 1) + l  the error component  (d_1x-t_1x, d_1y-t_1y, d_2x-t_2x, d_2y-t_2y)
//   m = 2 (p - 1) + q  the action component (a_1x, a_1y, a_2x, a_2y)
// so f_1 = (d_1x - t_1x) a_1x, f_2 = (d_1x - t_1x) a_1y, ..., f_16 = (d_2y - t_2y) a_2y.
//
// The pixel errors of f_1..f_16 may be divided by error_scale_px (1 = the paper's
// raw form). The reward and the f_17 test always use raw pixels.
#include "tissueq/learning/reward.hpp"
#include "tissueq/learning/types.hpp"

namespace tissueq::learning {

struct FeatureConfig {
  // Divides the pixel errors in f_1..f_16. 1.0 is the paper's form. This
  // library default (200 px, chosen on the toy plant's errors of hundreds of
  // pixels: docs/learning.md) keeps |f|^2 of order 1 so that the TD step is
  // stable; the simulated tissue's smaller errors (20-65 px) are run at 50 px
  // (the method defaults of `tissueq train`, docs/reproduction.md).
  double error_scale_px = 200.0;
  // f_17 fires when R(s) exceeds this (0.08: |e| < 12.5 px).
  double success_reward = kPaperSuccessReward;

  static constexpr FeatureConfig paper() noexcept { return {1.0, kPaperSuccessReward}; }
  // A usable configuration: finite, positive scale and threshold.
  bool valid() const noexcept {
    return error_scale_px > 0.0 && error_scale_px < 1e12 && success_reward > 0.0 &&
           success_reward < 1e12;
  }
};

// What every feature evaluation of one state shares: computed once per state.
struct StateFeatures {
  Vec4 scaled_error = Vec4::Zero();  // e / error_scale_px
  double reward = 0.0;               // R(s), raw pixels
  bool success = false;              // R(s) > success_reward
};

// Real-time safe.
inline StateFeatures state_features(const State& s, const FeatureConfig& cfg) noexcept {
  const Vec4 e = s.error();
  StateFeatures sf;
  sf.reward = reward_of_error(e);
  sf.success = sf.reward > cfg.success_reward;
  sf.scaled_error = e / cfg.error_scale_px;
  return sf;
}

// f(s, a) for a in [0, 25) (others are treated as the still action). Real-time safe.
inline FeatureVector features(const StateFeatures& sf, int a) noexcept {
  const auto c = action_components(a);
  FeatureVector f;
  for (int j = 0; j < 4; ++j)
    for (int m = 0; m < 4; ++m) f(4 * j + m) = sf.scaled_error(j) * c[static_cast<std::size_t>(m)];
  f(16) = (sf.success && (a <= kStillAction || a >= kActions)) ? 1.0 : 0.0;
  return f;
}
inline FeatureVector features(const State& s, int a, const FeatureConfig& cfg) noexcept {
  return features(state_features(s, cfg), a);
}

// w . f summed in index order 1..17. Not Eigen's dot(), whose vectorised
// reduction order depends on the SIMD width the build targets: one seed must
// give the same run on every x86-64 or ARM build. Real-time safe.
inline double dot_in_order(const Weights& w, const FeatureVector& f) noexcept {
  double sum = 0.0;
  for (int i = 0; i < kFeatures; ++i) sum += w(i) * f(i);
  return sum;
}

// g = W' e_s with W(j, m) = w(4j + m): Q(s, a) = g . (a_1x, a_1y, a_2x, a_2y)
// + w_17 f_17 (16 multiply-adds, shared by all 25 actions).
inline Vec4 coupling_gains(const Weights& w, const StateFeatures& sf) noexcept {
  Vec4 g;
  for (int m = 0; m < 4; ++m)
    g(m) = w(m) * sf.scaled_error(0) + w(4 + m) * sf.scaled_error(1) +
           w(8 + m) * sf.scaled_error(2) + w(12 + m) * sf.scaled_error(3);
  return g;
}

// Q(s, a) for all 25 actions at once: each action adds or subtracts at most two
// entries of g. Equal to w.dot(features(sf, a)) up to rounding. Real-time safe.
inline void q_all(const Weights& w, const StateFeatures& sf,
                  std::array<double, kActions>& q) noexcept {
  const Vec4 g = coupling_gains(w, sf);
  const double h1[kMoves] = {0.0, g(0), -g(0), g(1), -g(1)};
  const double h2[kMoves] = {0.0, g(2), -g(2), g(3), -g(3)};
  for (int m1 = 0; m1 < kMoves; ++m1)
    for (int m2 = 0; m2 < kMoves; ++m2)
      q[static_cast<std::size_t>(kMoves * m1 + m2)] = h1[m1] + h2[m2];
  if (sf.success) q[kStillAction] += w(16);
}

// Index of the largest entry; ties go to the lowest index (deterministic).
// NaN entries never win (unless all are NaN: then the last). Real-time safe.
inline int argmax_lowest(const std::array<double, kActions>& q) noexcept {
  int best = 0;
  for (int a = 1; a < kActions; ++a)
    if (q[static_cast<std::size_t>(a)] > q[static_cast<std::size_t>(best)] ||
        (q[static_cast<std::size_t>(best)] != q[static_cast<std::size_t>(best)]))
      best = a;
  return best;
}

struct BestAction {
  int action = kStillAction;
  double q = 0.0;
};

// The greedy action among those `mask` allows, without forming all 25 Q values:
// Q(5 m1 + m2) = h1(m1) + h2(m2) (+ w_17 for a = 0 in success), so the best
// allowed move of each grasper is found apart (4 + 4 comparisons). Ties: each
// grasper's lowest-index move, and "both still" wins a tie with the best move
// pair; in exact arithmetic this is the lowest-index maximiser of the allowed
// actions. NaN never wins: all-NaN weights give the still action. Real-time safe.
inline BestAction best_action(const Weights& w, const StateFeatures& sf,
                              const MoveMask& mask = kEveryMove) noexcept {
  const Vec4 g = coupling_gains(w, sf);
  const double h1[kMoves] = {0.0, g(0), -g(0), g(1), -g(1)};
  const double h2[kMoves] = {0.0, g(2), -g(2), g(3), -g(3)};
  int m1 = 0, m2 = 0;
  for (int m = 1; m < kMoves; ++m) {
    if (mask.allows(0, m) && h1[m] > h1[m1]) m1 = m;
    if (mask.allows(1, m) && h2[m] > h2[m2]) m2 = m;
  }
  BestAction best{kMoves * m1 + m2, h1[m1] + h2[m2]};
  if (!sf.success) return best;
  // In success Q(0) = w_17: it wins ties (lowest index).
  if (w(16) >= best.q) return {kStillAction, w(16)};
  if (best.action != kStillAction) return best;
  // Both graspers' best move is "still" (g = 0 on both) but w_17 < 0: the best
  // is another allowed action; rare enough to take the full 25 (still bounded).
  std::array<double, kActions> q;
  q_all(w, sf, q);
  best = {kStillAction, q[0]};  // as argmax_lowest, over the allowed actions only
  for (int a = 1; a < kActions; ++a) {
    const double v = q[static_cast<std::size_t>(a)];
    if (mask.allows_action(a) && (v > best.q || best.q != best.q)) best = {a, v};
  }
  return best;
}

}  // namespace tissueq::learning
