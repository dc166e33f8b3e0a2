#include "tissueq/control/safety.hpp"

#include <algorithm>
#include <cmath>

namespace tissueq::control {

namespace {

bool finite(const hal::ArmCommand& c) noexcept {
  for (const auto& p : c.position_m) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  }
  return true;
}

rt::Reason arm_fault_reason(rt::Status arm_status, const hal::ArmState& arm) noexcept {
  if (arm_status.is_fail_safe()) return arm_status.reason;
  for (const auto& ax : arm.axes) {
    if (ax.fault) return rt::Reason::kDeviceFault;
    if (ax.following_error) return rt::Reason::kFollowingError;
  }
  return rt::Reason::kNone;
}

// Pulls p onto the circle of `radius` around `centre` when it lies outside;
// true when it did. A point already on the circle (a clamped target, give or
// take rounding) is left alone and not counted as an intervention.
bool clamp_to_radius(hal::Vec2 centre, double radius, hal::Vec2& p) noexcept {
  const double dx = p.x - centre.x;
  const double dy = p.y - centre.y;
  const double dist = std::hypot(dx, dy);
  if (dist <= radius * (1.0 + 1e-9)) return false;
  const double s = radius / dist;
  p = {centre.x + dx * s, centre.y + dy * s};
  return true;
}

}  // namespace

SafetyLimits limits_around(const std::array<hal::Vec2, rt::kGraspers>& rest, double half_box_m,
                           double stretch_m, double max_step_m) noexcept {
  SafetyLimits l;
  for (int k = 0; k < rt::kGraspers; ++k) {
    l.rest[k] = rest[k];
    l.workspace[k].min = {rest[k].x - half_box_m, rest[k].y - half_box_m};
    l.workspace[k].max = {rest[k].x + half_box_m, rest[k].y + half_box_m};
  }
  l.max_stretch_m = stretch_m;
  l.max_step_m = max_step_m;
  return l;
}

kinematics::Refused SafetySupervisor::boxes_reachable(const SafetyLimits& l) const noexcept {
  for (int k = 0; k < rt::kGraspers; ++k) {
    hal::Vec2 where{};
    const kinematics::Refused r = kin_.reaches(k, l.workspace[k].min, l.workspace[k].max, where);
    if (r) return r;
  }
  return {};
}

kinematics::Refused SafetySupervisor::joints_allowed(const hal::ArmCommand& out) noexcept {
  if (kin_.mode() == kinematics::Mode::kCartesian) return {};
  kinematics::Joints q{};
  kinematics::Refused r = kin_.inverse(out.position_m, q);
  if (!r && has_last_q_ && lim_.joint_rate_period_s > 0.0)
    r = kin_.check_rate(last_q_, q, lim_.joint_rate_period_s);
  if (!r) {
    last_q_ = q;
    has_last_q_ = true;
  }
  return r;
}

rt::Status SafetySupervisor::configure(const SafetyLimits& l) noexcept {
  if (!(l.max_stretch_m > 0.0) || !(l.max_step_m > 0.0) || l.observation_timeout_ns <= 0 ||
      !(l.joint_rate_period_s >= 0.0)) {
    return rt::Status::error(rt::Reason::kInvalidArgument);
  }
  for (int k = 0; k < rt::kGraspers; ++k) {
    const Box& b = l.workspace[k];
    const hal::Vec2 r = l.rest[k];
    if (!(b.min.x < b.max.x) || !(b.min.y < b.max.y) || r.x < b.min.x || r.x > b.max.x ||
        r.y < b.min.y || r.y > b.max.y) {
      return rt::Status::error(rt::Reason::kInvalidArgument);
    }
  }
  if (!kin_.configure(l.kinematics)) return rt::Status::error(rt::Reason::kInvalidArgument);
  refused_ = boxes_reachable(l);
  if (refused_) {
    (void)kin_.configure(kinematics::ArmKinematicsConfig{});
    return rt::Status::error(rt::Reason::kJointLimit);
  }
  lim_ = l;
  return rt::Status::ok();
}

void SafetySupervisor::reset(const std::array<hal::Vec2, rt::kGraspers>& at) noexcept {
  last_.position_m = at;
  counters_ = {};
  latched_ = false;
  latch_reason_ = rt::Reason::kNone;
  refused_ = {};
  has_last_q_ = false;
}

void SafetySupervisor::latch(rt::Reason why) noexcept {
  if (!latched_) {
    latched_ = true;
    latch_reason_ = why;
    ++counters_.faults;
  }
}

hal::Vec2 SafetySupervisor::pull(int k, hal::Vec2 p, bool& stretched, bool& boxed) const noexcept {
  // Stretch: pull back onto the circle around the rest point.
  stretched = clamp_to_radius(lim_.rest[k], lim_.max_stretch_m, p);
  // Workspace box.
  const Box& b = lim_.workspace[k];
  const hal::Vec2 q{std::clamp(p.x, b.min.x, b.max.x), std::clamp(p.y, b.min.y, b.max.y)};
  boxed = q.x != p.x || q.y != p.y;
  return q;
}

hal::Vec2 SafetySupervisor::limited(int k, hal::Vec2 p) const noexcept {
  bool stretched = false, boxed = false;
  return pull(k, p, stretched, boxed);
}

hal::Vec2 SafetySupervisor::limit_target(int k, hal::Vec2 p) noexcept {
  bool stretched = false, boxed = false;
  p = pull(k, p, stretched, boxed);
  if (stretched) ++counters_.stretch_clamps;
  if (boxed) ++counters_.workspace_clamps;
  return p;
}

rt::Status SafetySupervisor::filter(const hal::ArmCommand& wanted, rt::Status arm_status,
                                    const hal::ArmState& arm, std::int64_t observation_age_ns,
                                    hal::ArmCommand& out) noexcept {
  const rt::Reason fault = arm_fault_reason(arm_status, arm);
  if (fault != rt::Reason::kNone) latch(fault);
  if (!latched_ && !finite(wanted)) latch(rt::Reason::kInvalidArgument);
  if (!latched_ && observation_age_ns > lim_.observation_timeout_ns) {
    // No fresh observation for the whole timeout: the camera is gone.
    ++counters_.stale_holds;
    latch(rt::Reason::kStale);
  }
  if (latched_) {
    out = last_;
    return rt::Status::fail_safe(latch_reason_);
  }
  for (int k = 0; k < rt::kGraspers; ++k) {
    hal::Vec2 p = limit_target(k, wanted.position_m[k]);
    // Step: at most max_step_m from the last command, along the same direction.
    if (clamp_to_radius(last_.position_m[k], lim_.max_step_m, p)) ++counters_.step_limits;
    out.position_m[k] = p;
  }
  refused_ = joints_allowed(out);
  if (refused_) {
    latch(rt::Reason::kJointLimit);
    out = last_;
    return rt::Status::fail_safe(latch_reason_);
  }
  last_ = out;
  return rt::Status::ok();
}

}  // namespace tissueq::control
