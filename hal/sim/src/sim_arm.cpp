#include "tissueq/hal_sim/sim_arm.hpp"

#include <cmath>

namespace tissueq::hal_sim {

rt::Status SimArm::enable() noexcept {
  enabled_ = true;
  quick_stopped_ = false;
  return rt::Status::ok();
}

rt::Status SimArm::disable() noexcept {
  enabled_ = false;
  return rt::Status::ok();
}

rt::Status SimArm::quick_stop() noexcept {
  quick_stopped_ = true;
  return rt::Status::ok();
}

rt::Status SimArm::read(hal::ArmState& out) noexcept {
  PlantSample s;
  const bool fresh = port_.sample(s);
  if (fresh) {
    last_ = s;
    have_sample_ = true;
  }
  if (!have_sample_) return rt::Status::error(rt::Reason::kNotEnabled);
  out.position_m = last_.grasper_m;
  out.stamp_ns = last_.stamp_ns;
  out.axis_count = kin_.axes();
  out.has_joints = false;
  if (kin_.mode() != kinematics::Mode::kCartesian) {
    kinematics::Joints q{};
    out.has_joints = !kin_.inverse(last_.grasper_m, q);
    if (out.has_joints) out.joints = q.q;
  }
  for (int i = 0; i < out.axis_count; ++i) {
    hal::AxisState& a = out.axes[static_cast<std::size_t>(i)];
    a.enabled = enabled_ && !last_.failed;
    a.fault = last_.failed;
    a.following_error = false;
    a.feedback_fresh = fresh;
    a.device_word = 0;
  }
  if (last_.failed) return rt::Status::fail_safe(rt::Reason::kDeviceFault);
  if (port_.now_ns() - last_.stamp_ns > stale_ns_)
    return rt::Status::error(rt::Reason::kMissingFeedback);
  return rt::Status::ok();
}

rt::Status SimArm::write(const hal::ArmCommand& cmd) noexcept {
  if (port_.failed()) return rt::Status::fail_safe(rt::Reason::kDeviceFault);
  if (!enabled_ || quick_stopped_) return rt::Status::error(rt::Reason::kNotEnabled);
  const sim::WorkspaceSpec& w = port_.workspace();
  for (const hal::Vec2& p : cmd.position_m) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return rt::Status::error(rt::Reason::kInvalidArgument);
    if (p.x < w.min_m[0] || p.x > w.max_m[0] || p.y < w.min_m[1] || p.y > w.max_m[1])
      return rt::Status::error(rt::Reason::kOutOfRange);
  }
  // Joint space: the joints the pose needs, and the graspers where they put them.
  kinematics::Joints q{};
  refusal_ = kin_.inverse(cmd.position_m, q);
  if (refusal_) return rt::Status::error(rt::Reason::kJointLimit);
  std::array<hal::Vec2, rt::kGraspers> tips{};
  kin_.forward(q, tips);
  port_.move_graspers(tips);
  return rt::Status::ok();
}

}  // namespace tissueq::hal_sim
