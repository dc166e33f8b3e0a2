#pragma once
// The learner's state and action vocabulary (paper, section II.B "States and
// Actions"). Everything is fixed-size and trivially copyable.
//
// State s: the pixel coordinates of the two Tissue Target Points (TTPs) t_k and
// of the two Image Desired Points (IDPs) d_k, k in {1, 2} (index 0, 1 here).
//
// Actions: 25 = 5 moves of grasper 1 x 5 moves of grasper 2, in the robot base
// frame. A grasper move m is one of
//   m = 0 still (0, 0), 1 +x (+1, 0), 2 -x (-1, 0), 3 +y (0, +1), 4 -y (0, -1)
// and the action index is  a = 5 * m1 + m2,  so a = 0 is "both still" (the
// action of the paper's feature f17), a = 1..4 move grasper 2 only, a = 5, 10,
// 15, 20 move grasper 1 only. The action's components, as the paper writes
// them, are the 4-vector (a_1x, a_1y, a_2x, a_2y) in {-1, 0, +1}.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "tissueq/rt/task.hpp"  // kTtps (header-only: learning links no rt code)

namespace tissueq::learning {

inline constexpr int kStateDim = 4;     // (x, y) of each TTP
inline constexpr int kMoves = 5;        // per grasper: still, +x, -x, +y, -y
inline constexpr int kActions = 25;     // kMoves * kMoves
inline constexpr int kFeatures = 17;    // f1..f16 couplings + f17 "done"
inline constexpr int kStillAction = 0;  // both graspers still

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using Weights = Eigen::Matrix<double, kFeatures, 1>;
using FeatureVector = Eigen::Matrix<double, kFeatures, 1>;

// Pixel positions, x = column (to the right), y = row (down), in pixels.
struct State {
  std::array<Eigen::Vector2d, rt::kTtps> t{Eigen::Vector2d::Zero(),
                                           Eigen::Vector2d::Zero()};  // TTPs
  std::array<Eigen::Vector2d, rt::kTtps> d{Eigen::Vector2d::Zero(),
                                           Eigen::Vector2d::Zero()};  // IDPs

  // e = (d_1x - t_1x, d_1y - t_1y, d_2x - t_2x, d_2y - t_2y), pixels.
  Vec4 error() const noexcept {
    Vec4 e;
    e << d[0].x() - t[0].x(), d[0].y() - t[0].y(), d[1].x() - t[1].x(), d[1].y() - t[1].y();
    return e;
  }
};

// One grasper's move as (x, y) components.
inline constexpr std::array<std::array<int, 2>, kMoves> kMoveComponents{
    {{0, 0}, {+1, 0}, {-1, 0}, {0, +1}, {0, -1}}};

// Components (a_1x, a_1y, a_2x, a_2y) of action a in [0, 25). Real-time safe.
// Precondition: 0 <= a < 25 (checked by callers; out of range reads nothing: it is
// clamped to the still action).
inline constexpr std::array<int, 4> action_components(int a) noexcept {
  if (a < 0 || a >= kActions) a = kStillAction;
  const auto& g1 = kMoveComponents[static_cast<std::size_t>(a / kMoves)];
  const auto& g2 = kMoveComponents[static_cast<std::size_t>(a % kMoves)];
  return {g1[0], g1[1], g2[0], g2[1]};
}

// The same components as doubles, for Eigen arithmetic. Real-time safe.
inline Vec4 action_vector(int a) noexcept {
  const auto c = action_components(a);
  return Vec4(c[0], c[1], c[2], c[3]);
}

// Which moves each grasper may make in a state: bit m of allowed[k] = move m of
// grasper k (kMoveComponents order). "Still" (bit 0) is always allowed, whatever
// the bits say. The controller clears a move that its safety limits would
// refuse (a grasper at its stretch cap or workspace edge), so that neither the
// greedy choice nor max_a' Q(s', a') counts a move the arm will not make.
struct MoveMask {
  std::array<std::uint8_t, 2> allowed{0x1F, 0x1F};  // default: every move
  constexpr bool allows(int k, int m) const noexcept {
    return m == 0 || ((allowed[static_cast<std::size_t>(k)] >> m) & 1U) != 0U;
  }
  constexpr bool allows_action(int a) const noexcept {
    return a >= 0 && a < kActions && allows(0, a / kMoves) && allows(1, a % kMoves);
  }
};
inline constexpr MoveMask kEveryMove{};

// Action index of grasper moves m1, m2 in [0, 5); -1 when either is out of range.
inline constexpr int action_index(int m1, int m2) noexcept {
  if (m1 < 0 || m1 >= kMoves || m2 < 0 || m2 >= kMoves) return -1;
  return kMoves * m1 + m2;
}

// Action index of components (a_1x, a_1y, a_2x, a_2y); -1 if they name no action
// (a grasper moving along both axes, or a value outside {-1, 0, 1}).
inline constexpr int action_from_components(int a1x, int a1y, int a2x, int a2y) noexcept {
  int m[2] = {-1, -1};
  const int c[2][2] = {{a1x, a1y}, {a2x, a2y}};
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < kMoves; ++i)
      if (kMoveComponents[static_cast<std::size_t>(i)][0] == c[k][0] &&
          kMoveComponents[static_cast<std::size_t>(i)][1] == c[k][1])
        m[k] = i;
  return action_index(m[0], m[1]);
}

}  // namespace tissueq::learning
