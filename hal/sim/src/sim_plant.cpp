#include "tissueq/hal_sim/sim_plant.hpp"

#include <cmath>

namespace tissueq::hal_sim {

SimPlant::SimPlant(const sim::Scene& scene)
    : scene_(scene),
      tissue_(scene_),
      step_ns_(static_cast<std::int64_t>(std::llround(scene.tissue.time_step_s * 1e9))) {}

void SimPlant::reset() noexcept {
  tissue_.reset();
  carry_ns_ = 0;
  failed_ = false;
}

bool SimPlant::healthy() noexcept {
  // The grasped and marked nodes every call (a blow-up reaches them within a
  // few steps), the whole state every 64th call.
  for (int g = 0; g < rt::kGraspers; ++g) {
    const sim::Vec3 p = tissue_.tgp_position(g);
    if (!std::isfinite(p.x + p.y + p.z)) return false;
  }
  for (int t = 0; t < rt::kTtps; ++t) {
    const sim::Vec3 p = tissue_.ttp_position(t);
    if (!std::isfinite(p.x + p.y + p.z)) return false;
  }
  return (advances_ % 64U) != 0 || tissue_.finite();
}

rt::Status SimPlant::advance(std::int64_t dt_ns) noexcept {
  if (dt_ns < 0) return rt::Status::error(rt::Reason::kInvalidArgument);
  if (failed_) return rt::Status::fail_safe(rt::Reason::kOutOfRange);
  carry_ns_ += dt_ns;
  sim_time_ns_ += dt_ns;
  while (carry_ns_ >= step_ns_) {
    tissue_.step();
    carry_ns_ -= step_ns_;
  }
  ++advances_;
  if (!healthy()) {
    failed_ = true;
    return rt::Status::fail_safe(rt::Reason::kOutOfRange);
  }
  return rt::Status::ok();
}

}  // namespace tissueq::hal_sim
