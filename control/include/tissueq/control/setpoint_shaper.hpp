#pragma once
// Per-cycle setpoints along a move: each axis follows its target with bounded
// speed and acceleration, decelerating so that it stops on the target (an
// online, retargetable trapezoid). A new target mid-move is taken from the
// current position and velocity: the setpoint never steps.
#include <array>

#include "tissueq/hal/types.hpp"
#include "tissueq/rt/status.hpp"

namespace tissueq::control {

struct ShaperLimits {
  double max_speed_m_s = 0.05;  // per axis
  double max_accel_m_s2 = 2.0;  // per axis
  double period_s = 0.001;      // servo period
};

// The limits that move `step_m` in `move_s` along one axis with a triangular
// speed profile, with `margin` (>= 1) to spare for the discrete time steps.
ShaperLimits limits_for_move(double step_m, double move_s, double period_s,
                             double margin = 1.25) noexcept;

class SetpointShaper {
 public:
  // Not real-time. ok, or error(kInvalidArgument) for non-positive or
  // non-finite limits.
  rt::Status configure(const ShaperLimits& limits) noexcept;

  // Sets position and target to `at`, velocity to zero (start, or after a
  // safe stop). Real-time safe.
  void reset(const std::array<hal::Vec2, rt::kGraspers>& at) noexcept;

  void set_target(const std::array<hal::Vec2, rt::kGraspers>& target) noexcept { target_ = target; }

  // Advances one period and returns the new setpoints. Real-time safe.
  const std::array<hal::Vec2, rt::kGraspers>& step() noexcept;

  // True when every axis is on its target and at rest.
  bool settled() const noexcept;

  const std::array<hal::Vec2, rt::kGraspers>& position() const noexcept { return pos_; }
  const std::array<hal::Vec2, rt::kGraspers>& target() const noexcept { return target_; }
  const ShaperLimits& limits() const noexcept { return lim_; }
  // The largest distance one axis can move in one period.
  double max_step_m() const noexcept { return lim_.max_speed_m_s * lim_.period_s; }

 private:
  ShaperLimits lim_;
  std::array<hal::Vec2, rt::kGraspers> pos_{};
  std::array<hal::Vec2, rt::kGraspers> vel_{};
  std::array<hal::Vec2, rt::kGraspers> target_{};
};

}  // namespace tissueq::control
