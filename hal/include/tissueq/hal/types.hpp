#pragma once
// Plain value types shared by the HAL, the controller and the backends.
// All fixed-size, trivially copyable.
#include <array>
#include <cstdint>

#include "tissueq/rt/task.hpp"

namespace tissueq::hal {

inline constexpr int kAxesPerGrasper = 2;  // x, y in the robot base frame
inline constexpr int kAxes = rt::kGraspers * kAxesPerGrasper;

// A point or displacement in the robot base frame's motion plane, metres
// (rt::Vec2, so that the kinematics layer below the HAL speaks the same type).
using Vec2 = rt::Vec2;

// What the controller asks of the arm in one servo cycle: the position setpoint
// of each grasper in the robot base frame.
struct ArmCommand {
  std::array<Vec2, rt::kGraspers> position_m{};
};

// Per-axis feedback. Bits are backend-neutral; the CAN backend fills them from the
// CiA 402 statusword, the sim backend from its plant.
struct AxisState {
  bool enabled = false;           // in its operational state (CiA 402: Operation enabled)
  bool fault = false;             // in a fault state
  bool following_error = false;   // following error beyond its window
  bool feedback_fresh = false;    // feedback of this cycle arrived
  std::uint16_t device_word = 0;  // raw device status (CiA 402 statusword), 0 if none
};

// What the arm reports each cycle.
struct ArmState {
  std::array<Vec2, rt::kGraspers> position_m{};  // measured grasper positions
  std::array<AxisState, kAxes> axes{};           // grasper1 x, y, grasper2 x, y
  std::int64_t stamp_ns = 0;  // time of the measurement (CLOCK_MONOTONIC or sim time)
};

}  // namespace tissueq::hal
