#include "tissueq/hal_sim/sim_arm.hpp"

#include <cmath>

namespace tissueq::hal_sim {

rt::Status SimArm::enable() noexcept {
  enabled_ = true;
  return rt::Status::ok();
}

rt::Status SimArm::disable() noexcept {
  enabled_ = false;
  return rt::Status::ok();
}

rt::Status SimArm::quick_stop() noexcept {
  return rt::Status::ok();
}

rt::Status SimArm::read(hal::ArmState& out) noexcept {
  out.position_m = plant_.tissue().grasper_positions();
  out.stamp_ns = clock_.now_ns();
  const bool fault = plant_.failed();
  for (auto& a : out.axes) {
    a.enabled = enabled_ && !fault;
    a.fault = fault;
    a.following_error = false;
    a.feedback_fresh = true;
    a.device_word = 0;
  }
  return fault ? rt::Status::fail_safe(rt::Reason::kDeviceFault) : rt::Status::ok();
}

rt::Status SimArm::write(const hal::ArmCommand& cmd) noexcept {
  if (plant_.failed()) return rt::Status::fail_safe(rt::Reason::kDeviceFault);
  if (!enabled_) return rt::Status::error(rt::Reason::kNotEnabled);
  const auto& w = plant_.scene().workspace;
  for (const hal::Vec2& p : cmd.position_m) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return rt::Status::error(rt::Reason::kInvalidArgument);
    if (p.x < w.min_m[0] || p.x > w.max_m[0] || p.y < w.min_m[1] || p.y > w.max_m[1])
      return rt::Status::error(rt::Reason::kOutOfRange);
  }
  plant_.tissue().set_grasper_positions(cmd.position_m);
  return rt::Status::ok();
}

}  // namespace tissueq::hal_sim
