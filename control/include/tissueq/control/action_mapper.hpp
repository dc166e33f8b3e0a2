#pragma once
// Action -> Cartesian targets of both graspers in the robot base frame.
//
// An action gives each grasper k a direction (a_kx, a_ky) in {-1, 0, +1}^2 with
// at most one non-zero component (still, +x, -x, +y, -y: the paper's five moves
// per TGP). The mapper moves each grasper's target by step_m along it. It knows
// nothing of the camera: actions are defined in the robot base frame only.
#include <array>
#include <cstdint>

#include "tissueq/hal/types.hpp"
#include "tissueq/rt/status.hpp"

namespace tissueq::control {

struct GrasperMove {
  std::int8_t ax = 0;  // -1, 0, +1 along the base frame's x
  std::int8_t ay = 0;  // -1, 0, +1 along y
};
using ActionMoves = std::array<GrasperMove, rt::kGraspers>;
using GrasperTargets = std::array<hal::Vec2, rt::kGraspers>;

class ActionMapper {
 public:
  // step_m > 0 and finite. Not real-time (configuration). ok, or
  // error(kInvalidArgument) leaving the previous step.
  rt::Status configure(double step_m) noexcept;

  // The targets after applying `moves` to `current`. Real-time safe.
  // ok; error(kInvalidArgument) (targets unchanged) if a component is outside
  // {-1, 0, +1} or a grasper has both components non-zero.
  rt::Status apply(const ActionMoves& moves, const GrasperTargets& current,
                   GrasperTargets& out) const noexcept;

  double step_m() const noexcept { return step_m_; }

 private:
  double step_m_ = 0.001;
};

}  // namespace tissueq::control
