#pragma once
// The kinematics layer between the controller's grasper positions (each a
// point of the motion plane, rt::Vec2) and the arm's drive axes (joints).
//
//   cartesian (the default)  one drive per plane coordinate: grasper 1 x, y,
//                            grasper 2 x, y (4 axes). Joints are the plane
//                            coordinates themselves; nothing is refused here
//                            (each axis keeps its own travel limits in the
//                            backend): today's gantry mapping, unchanged.
//   rcm                      each grasper is a port-constrained instrument
//                            (rcm.hpp): yaw, pitch, insertion, and optionally a
//                            jaw axis, grasper 1's axes first. The tip moves in
//                            the plane z = plane_z_m of its grasper.
//
// configure() may not be called in the cycle; every other method is const,
// noexcept, allocation-free and real-time safe.
#include <array>
#include <cstdint>

#include "tissueq/kinematics/rcm.hpp"
#include "tissueq/rt/status.hpp"
#include "tissueq/rt/task.hpp"

namespace tissueq::kinematics {

enum class Mode : std::uint8_t { kCartesian, kRcm };

// What one drive axis is, for units (metres or radians) and names.
enum class AxisRole : std::uint8_t { kX, kY, kYaw, kPitch, kInsertion, kJaw };
// "x", "y", "yaw", "pitch", "insertion", "jaw".
const char* to_string(AxisRole r) noexcept;

// Joint values of every axis, in axis order (metres, radians; a jaw axis in
// its own unit). Only the first ArmKinematics::axes() entries are meaningful.
struct Joints {
  std::array<double, rt::kMaxAxes> q{};
};

struct GrasperKinematics {
  RcmInstrument instrument{};  // rcm only
  double plane_z_m = 0.0;      // rcm only: base-frame z of the tip's motion plane
  bool jaw = false;            // rcm only: one more axis after insertion
};

struct ArmKinematicsConfig {
  Mode mode = Mode::kCartesian;
  std::array<GrasperKinematics, rt::kGraspers> graspers{};
};

// Which grasper and limit a refusal came from. refusal kNone: none.
struct Refused {
  Refusal refusal = Refusal::kNone;
  int grasper = -1;
  explicit operator bool() const noexcept { return refusal != Refusal::kNone; }
};

// "grasper 2: yaw_limit" ("" for none) into buf (cut to n - 1 characters).
// Not real-time (snprintf); never allocates.
void describe(const Refused& r, char* buf, std::size_t n) noexcept;

class ArmKinematics {
 public:
  ArmKinematics() noexcept;

  // Not real-time. ok; error(kInvalidArgument): for rcm, limits not valid()
  // (rcm.hpp) or a port not above its plane by more than near_port_m.
  rt::Status configure(const ArmKinematicsConfig& cfg) noexcept;

  const ArmKinematicsConfig& config() const noexcept { return cfg_; }
  Mode mode() const noexcept { return cfg_.mode; }
  // Axes in use (4 cartesian; 6 rcm, +1 per jaw) and where each grasper's start.
  int axes() const noexcept { return axes_; }
  int first_axis(int grasper) const noexcept { return first_[static_cast<std::size_t>(grasper)]; }
  // The jaw axis of grasper g, or -1 without one.
  int jaw_axis(int grasper) const noexcept;
  AxisRole role(int axis) const noexcept { return role_[static_cast<std::size_t>(axis)]; }

  // Plane positions -> joints (inverse kinematics). Refused{} (kNone): q holds
  // the joints of every positioning axis (jaw entries untouched). Otherwise q
  // is untouched and the value names the refusal and the grasper.
  Refused inverse(const std::array<rt::Vec2, rt::kGraspers>& tips, Joints& q) const noexcept;
  // Joints -> plane positions (forward kinematics; the tip's z is dropped,
  // see tip()). Never refuses.
  void forward(const Joints& q, std::array<rt::Vec2, rt::kGraspers>& tips) const noexcept;
  // The tip of grasper g in 3-D (cartesian: z = 0).
  Vec3 tip(const Joints& q, int grasper) const noexcept;
  // Whether measured or commanded joints are inside the joint limits and away
  // from the port (cartesian: only NaN is refused).
  Refused check(const Joints& q) const noexcept;
  // Whether grasper g reaches every point of the box [lo, hi] of its plane,
  // checked on a 33 x 33 grid plus the box's lines through the port's x and
  // y (the pitch limit's tightest points); the other grasper is not looked
  // at. Refused{} (cartesian: always), or the first refusal, `where` the
  // point. Not for the cycle (about 1200 inverse kinematics); never allocates.
  Refused reaches(int grasper, rt::Vec2 lo, rt::Vec2 hi, rt::Vec2& where) const noexcept;
  // Whether going from `from` to `to` in dt_s keeps every joint under its
  // velocity limit (cartesian: never refused).
  Refused check_rate(const Joints& from, const Joints& to, double dt_s) const noexcept;

 private:
  RcmJoints rcm_joints(const Joints& q, int grasper) const noexcept;

  ArmKinematicsConfig cfg_{};
  int axes_ = 2 * rt::kGraspers;
  std::array<int, rt::kGraspers> first_{};
  std::array<AxisRole, rt::kMaxAxes> role_{};
};

}  // namespace tissueq::kinematics
