#include "tissueq/kinematics/rcm.hpp"

#include <cmath>

namespace tissueq::kinematics {

namespace {
constexpr double kHalfPi = 1.5707963267948966;
constexpr double kPi = 3.141592653589793;

bool finite(const RcmJoints& q) noexcept {
  return std::isfinite(q.yaw_rad) && std::isfinite(q.pitch_rad) && std::isfinite(q.insertion_m);
}

bool inside(double v, double lo, double hi) noexcept {
  return v >= lo && v <= hi;
}

Refusal joint_limits(const RcmLimits& l, const RcmJoints& q) noexcept {
  if (!inside(q.yaw_rad, l.yaw_min_rad, l.yaw_max_rad)) return Refusal::kYawLimit;
  if (!inside(q.pitch_rad, l.pitch_min_rad, l.pitch_max_rad)) return Refusal::kPitchLimit;
  if (!inside(q.insertion_m, l.insertion_min_m, l.insertion_max_m)) return Refusal::kInsertionLimit;
  return Refusal::kNone;
}
}  // namespace

const char* to_string(Refusal r) noexcept {
  switch (r) {
    case Refusal::kNone:
      return "none";
    case Refusal::kNotFinite:
      return "not_finite";
    case Refusal::kNearPort:
      return "near_port";
    case Refusal::kYawLimit:
      return "yaw_limit";
    case Refusal::kPitchLimit:
      return "pitch_limit";
    case Refusal::kInsertionLimit:
      return "insertion_limit";
    case Refusal::kJointSpeed:
      return "joint_speed";
    case Refusal::kCount:
      break;
  }
  return "unknown";
}

bool valid(const RcmLimits& l) noexcept {
  const double all[] = {l.yaw_min_rad,           l.yaw_max_rad,        l.pitch_min_rad,
                        l.pitch_max_rad,         l.insertion_min_m,    l.insertion_max_m,
                        l.near_port_m,           l.max_yaw_rate_rad_s, l.max_pitch_rate_rad_s,
                        l.max_insertion_rate_m_s};
  for (double v : all)
    if (!std::isfinite(v)) return false;
  return l.yaw_min_rad < l.yaw_max_rad && l.yaw_min_rad >= -kPi && l.yaw_max_rad <= kPi &&
         l.pitch_min_rad < l.pitch_max_rad && l.pitch_min_rad > -kHalfPi &&
         l.pitch_max_rad < kHalfPi && l.near_port_m > 0.0 && l.near_port_m <= l.insertion_min_m &&
         l.insertion_min_m < l.insertion_max_m && l.max_yaw_rate_rad_s > 0.0 &&
         l.max_pitch_rate_rad_s > 0.0 && l.max_insertion_rate_m_s > 0.0;
}

Vec3 rcm_forward(const Vec3& port_m, const RcmJoints& q) noexcept {
  const double cp = std::cos(q.pitch_rad);
  const double d = q.insertion_m;
  return Vec3{port_m.x + d * std::sin(q.yaw_rad) * cp, port_m.y + d * std::sin(q.pitch_rad),
              port_m.z - d * std::cos(q.yaw_rad) * cp};
}

Refusal rcm_inverse(const RcmInstrument& inst, const Vec3& tip_m, RcmJoints& q) noexcept {
  if (!std::isfinite(tip_m.x) || !std::isfinite(tip_m.y) || !std::isfinite(tip_m.z))
    return Refusal::kNotFinite;
  const double vx = tip_m.x - inst.port_m.x;
  const double vy = tip_m.y - inst.port_m.y;
  const double vz = tip_m.z - inst.port_m.z;
  const double horiz = std::hypot(vx, vz);  // |v| cos(pitch)
  const double d = std::hypot(horiz, vy);
  if (!(d >= inst.limits.near_port_m)) return Refusal::kNearPort;
  // atan2 of the unnormalised components: no division, full precision at any angle.
  const RcmJoints j{std::atan2(vx, -vz), std::atan2(vy, horiz), d};
  const Refusal r = joint_limits(inst.limits, j);
  if (r == Refusal::kNone) q = j;
  return r;
}

Refusal rcm_check(const RcmLimits& l, const RcmJoints& q) noexcept {
  if (!finite(q)) return Refusal::kNotFinite;
  if (q.insertion_m < l.near_port_m) return Refusal::kNearPort;
  return joint_limits(l, q);
}

Refusal rcm_check_rate(const RcmLimits& l, const RcmJoints& from, const RcmJoints& to,
                       double dt_s) noexcept {
  if (!finite(from) || !finite(to) || !std::isfinite(dt_s) || dt_s <= 0.0)
    return Refusal::kNotFinite;
  if (std::fabs(to.yaw_rad - from.yaw_rad) > l.max_yaw_rate_rad_s * dt_s ||
      std::fabs(to.pitch_rad - from.pitch_rad) > l.max_pitch_rate_rad_s * dt_s ||
      std::fabs(to.insertion_m - from.insertion_m) > l.max_insertion_rate_m_s * dt_s)
    return Refusal::kJointSpeed;
  return Refusal::kNone;
}

}  // namespace tissueq::kinematics
