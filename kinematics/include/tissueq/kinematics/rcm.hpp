#pragma once
// One port-constrained instrument (remote centre of motion, RCM): the shaft
// passes through a fixed port point P in the body wall; two rotations about P
// (yaw, pitch) point it, an insertion d slides it. The tip is
//
//   tip = P + d * u(yaw, pitch),  u = ( sin(yaw) cos(pitch),
//                                       sin(pitch),
//                                      -cos(yaw) cos(pitch) )
//
// in the robot base frame (z up, the tissue below the port): yaw = pitch = 0
// points the shaft straight down; yaw turns it toward +x (about the base y
// axis), pitch toward +y. This is the Raven II / dVRK PSM geometry reduced to
// the three joints that place the tip (the wrist joints do not move it).
//
// Everything here is pure, noexcept, allocation-free and real-time safe.
// Nothing is clamped: a pose outside the limits or at the port is refused
// with a Refusal that says which limit, so that the caller stops safely and
// names it rather than moving somewhere it was not asked to.
#include <cstdint>

namespace tissueq::kinematics {

// A point of the robot base frame, metres.
struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

struct RcmJoints {
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  double insertion_m = 0.0;  // port to tip along the shaft
};

// Why a pose was refused. kNone: it was not.
enum class Refusal : std::uint8_t {
  kNone = 0,
  kNotFinite,       // a NaN or infinite coordinate or joint
  kNearPort,        // the tip within near_port_m of the port: the direction is undefined there
  kYawLimit,        // yaw outside [yaw_min_rad, yaw_max_rad]
  kPitchLimit,      // pitch outside [pitch_min_rad, pitch_max_rad]
  kInsertionLimit,  // insertion outside [insertion_min_m, insertion_max_m]
  kJointSpeed,      // a joint would move faster than its velocity limit
  kCount
};

// A short stable name for logs and failure lines ("near_port"). Never allocates.
const char* to_string(Refusal r) noexcept;

struct RcmLimits {
  double yaw_min_rad = -1.0;
  double yaw_max_rad = 1.0;
  double pitch_min_rad = -1.0;  // within (-pi/2, pi/2): at +-pi/2 yaw is undefined
  double pitch_max_rad = 1.0;
  double insertion_min_m = 0.02;
  double insertion_max_m = 0.25;
  // The singularity: closer than this to the port the shaft direction (yaw,
  // pitch) is ill-conditioned (a millimetre of tip motion turns the joints by
  // a radian). Refused before the insertion range is looked at.
  double near_port_m = 0.01;
  double max_yaw_rate_rad_s = 2.0;  // joint velocity limits
  double max_pitch_rate_rad_s = 2.0;
  double max_insertion_rate_m_s = 0.1;
};

struct RcmInstrument {
  Vec3 port_m{};
  RcmLimits limits{};
};

// true when the limits are usable: finite, ordered, pitch inside (-pi/2, pi/2),
// yaw inside [-pi, pi], 0 < near_port_m <= insertion_min_m, positive rates.
// Not needed in the cycle; cheap anyway.
bool valid(const RcmLimits& l) noexcept;

// The tip of the instrument at joints q (no limit is looked at).
Vec3 rcm_forward(const Vec3& port_m, const RcmJoints& q) noexcept;

// The joints that put the tip at `tip_m` (closed form, the one solution with
// positive insertion). kNone: q holds them. Otherwise q is untouched and the
// value says why: kNotFinite, kNearPort, then kYawLimit, kPitchLimit,
// kInsertionLimit (the first one violated, in that order).
Refusal rcm_inverse(const RcmInstrument& inst, const Vec3& tip_m, RcmJoints& q) noexcept;

// Whether joints q are inside the limits (kNotFinite, kNearPort when the
// insertion is under near_port_m, then the joint limits as rcm_inverse).
Refusal rcm_check(const RcmLimits& l, const RcmJoints& q) noexcept;

// Whether moving from `from` to `to` in dt_s seconds keeps every joint under
// its velocity limit. kNone, kJointSpeed, or kNotFinite (also for dt_s <= 0).
Refusal rcm_check_rate(const RcmLimits& l, const RcmJoints& from, const RcmJoints& to,
                       double dt_s) noexcept;

}  // namespace tissueq::kinematics
