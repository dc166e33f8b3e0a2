#pragma once
// The paper's reward, equation (5): R(s) = 1 / sqrt(e'e + eps_s), e the 4-vector
// of pixel errors between IDPs and TTPs, eps_s = 1e-8. Always in raw pixels: the
// success threshold 0.08 means a Euclidean error of 12.5 px whatever feature
// normalisation is chosen.
#include <cmath>

#include "tissueq/learning/types.hpp"

namespace tissueq::learning {

inline constexpr double kRewardEpsilon = 1e-8;
inline constexpr double kPaperSuccessReward = 0.08;  // R > 0.08  <=>  |e| < 12.5 px

// Real-time safe. Returns a value in (0, 1e4]. e'e is summed in index order
// (not Eigen's SIMD-width-dependent reduction) so that runs match across builds.
inline double reward_of_error(const Vec4& e) noexcept {
  const double ee = e(0) * e(0) + e(1) * e(1) + e(2) * e(2) + e(3) * e(3);
  return 1.0 / std::sqrt(ee + kRewardEpsilon);
}
inline double reward(const State& s) noexcept {
  return reward_of_error(s.error());
}

// Euclidean pixel error |e| that a reward corresponds to (the inverse map).
inline double error_norm_of_reward(double r) noexcept {
  return std::sqrt(std::fmax(0.0, 1.0 / (r * r) - kRewardEpsilon));
}

}  // namespace tissueq::learning
