#pragma once
// Plain value types shared by the HAL, the controller and the backends.
// All fixed-size, trivially copyable.
#include <array>
#include <cstdint>

#include "tissueq/rt/task.hpp"

namespace tissueq::hal {

inline constexpr int kAxesPerGrasper = 2;  // cartesian kinematics: x, y in the robot base frame
inline constexpr int kAxes = rt::kGraspers * kAxesPerGrasper;  // the cartesian arm's count (4)
// Every per-axis array is this long (rt::kMaxAxes, 8: two RCM instruments with
// jaws); how many are in use is the arm's configuration (ArmState::axis_count).
inline constexpr int kMaxAxes = rt::kMaxAxes;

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
// Axes are in the kinematics' order (kinematics/arm_kinematics.hpp): cartesian
// grasper 1 x, y, grasper 2 x, y; rcm grasper 1 yaw, pitch, insertion [, jaw],
// then grasper 2's. Only the first axis_count entries are meaningful.
struct ArmState {
  std::array<Vec2, rt::kGraspers> position_m{};  // measured grasper positions (tips, by FK)
  std::array<AxisState, kMaxAxes> axes{};
  std::array<double, kMaxAxes> joints{};  // measured joints (m, rad) when has_joints
  int axis_count = kAxes;
  bool has_joints = false;    // joints filled (a joint-space backend: CAN with rcm)
  std::int64_t stamp_ns = 0;  // time of the measurement (CLOCK_MONOTONIC or sim time)
};

}  // namespace tissueq::hal
