#pragma once
// The controller's surroundings under `tissueq run` (control::EpisodeHooks),
// called from the real-time cycle; both calls are real-time safe.
//   arm sim: each episode resets the plant (through the plant thread) and
//            starts from the graspers' rest points;
//   arm can: a real arm is not teleported: each episode starts where the arm
//            measures itself (the tap's last state), which must be within the
//            safety stretch of the scene's rest points, else the episode
//            refuses to start (error(kOutOfRange): the arm is not at the
//            scene's pose; check the axes' offset_counts). The plant watching
//            the arm is not reset either: it plays the real tissue.
// Observations come from a free-running vision thread: request_observation()
// has nothing to do.
#include <array>
#include <cmath>

#include "tissueq/control/controller.hpp"
#include "tissueq/hal/arm_state_tap.hpp"
#include "tissueq/hal_sim/plant_thread.hpp"

namespace tissueq::system::detail {

class RunHooks final : public control::EpisodeHooks {
 public:
  RunHooks(hal_sim::PlantThread* plant, const hal::ArmStateTap* tap,
           const control::SafetyLimits& limits) noexcept
      : plant_(plant), tap_(tap), limits_(limits) {}

  rt::Status begin_episode(int, control::GrasperTargets& start) noexcept override {
    if (tap_ == nullptr) {
      if (plant_ != nullptr) plant_->request_reset();
      start = limits_.rest;
      return rt::Status::ok();
    }
    if (!tap_->has_state()) return rt::Status::error(rt::Reason::kNotEnabled);
    for (int k = 0; k < rt::kGraspers; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const hal::Vec2 p = tap_->last().position_m[i];
      const double d = std::hypot(p.x - limits_.rest[i].x, p.y - limits_.rest[i].y);
      if (!(d <= limits_.max_stretch_m)) return rt::Status::error(rt::Reason::kOutOfRange);
      start[i] = p;
    }
    return rt::Status::ok();
  }
  void request_observation(std::int64_t) noexcept override {}

 private:
  hal_sim::PlantThread* plant_;
  const hal::ArmStateTap* tap_;
  control::SafetyLimits limits_;
};

}  // namespace tissueq::system::detail
