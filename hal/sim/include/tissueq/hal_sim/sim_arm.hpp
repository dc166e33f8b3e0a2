#pragma once
// hal::Arm over the simulated plant: the commanded grasper positions become
// the plant's grasper positions at once (the graspers are ideal position
// servos; the tissue's reply comes through the grasper springs). Setpoint
// shaping and safety limits are the controller's job; the sim arm only refuses
// what a real arm could not do.
#include "tissueq/hal/arm.hpp"
#include "tissueq/hal_sim/sim_plant.hpp"
#include "tissueq/rt/clock.hpp"

namespace tissueq::hal_sim {

class SimArm final : public hal::Arm {
 public:
  // `clock` stamps the feedback (the executor's SimClock); both must outlive the arm.
  SimArm(SimPlant& plant, const rt::Clock& clock) noexcept : plant_(plant), clock_(clock) {}

  // ok at once (real-time safe here, though the contract does not require it).
  rt::Status enable() noexcept override;
  rt::Status disable() noexcept override;
  // Holds the graspers where they are: ok.
  rt::Status quick_stop() noexcept override;
  // ok with fresh feedback (positions, enabled bits) when the plant is sound;
  // fail_safe(kDeviceFault) once the plant failed (NaN); out still filled.
  rt::Status read(hal::ArmState& out) noexcept override;
  // ok: the graspers are at cmd. error(kNotEnabled): not enabled, nothing done.
  // error(kInvalidArgument): a non-finite position, nothing done.
  // error(kOutOfRange): a position outside the scene's workspace box (the
  // arm's travel), nothing done. fail_safe(kDeviceFault): the plant failed.
  rt::Status write(const hal::ArmCommand& cmd) noexcept override;

  bool enabled() const noexcept { return enabled_; }

 private:
  SimPlant& plant_;
  const rt::Clock& clock_;
  bool enabled_ = false;
};

}  // namespace tissueq::hal_sim
