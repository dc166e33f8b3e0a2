#pragma once
// hal::Arm over the simulated plant: the one simulated arm, whatever the
// plant's port (plant_port.hpp: DirectPlantPort under the lockstep executor,
// ThreadedPlantPort under the realtime one). The commanded grasper positions
// become the plant's grasper positions (the graspers are ideal position
// servos; the tissue's reply comes through the grasper springs). Setpoint
// shaping and safety limits are the controller's job; the sim arm only refuses
// what a real arm could not do.
//
// Where the two arms of before (hal_sim::SimArm, lockstep, and the threaded
// cli::SimLinkArm) differed, this arm does:
//   - quick_stop() latches, as CanArm's does: write() refuses (kNotEnabled)
//     until the next enable() (the threaded arm's behaviour; the lockstep one
//     kept accepting writes). The controller writes nothing after a quick stop.
//   - write() on a failed plant is fail_safe(kDeviceFault), nothing sent (the
//     lockstep arm's behaviour; the threaded one published the command and the
//     plant thread dropped it).
//   - feedback_fresh is the port's word: always true on the direct port, true
//     on the threaded port only when the plant thread published this cycle.
//
// Joint space (issue 16): every command goes through the kinematics layer
// (kinematics/arm_kinematics.hpp), as on the CAN arm: inverse to joints, which
// are what the arm holds, then forward to the grasper positions the plant
// gets. Cartesian (the default) is the identity, bit for bit; rcm (a scene
// with ports) refuses a pose the instruments cannot take, and reports the
// joints of the measured positions. Jaw axes (kinematics with jaw: true, as
// a CAN arm's may have) are counted in axis_count and enabled with the others;
// their joint is reported 0: the plant's grasp is the TGP spring, always
// held (no jaw opening, no grip force), so the jaw commands of the CAN arm
// (close, hold, open at the end: hal_can/jaw.hpp) have nothing to move here.
//
// Not thread-safe: one thread (the cycle's) owns the arm.
#include <cstdint>

#include "tissueq/hal/arm.hpp"
#include "tissueq/hal_sim/plant_port.hpp"
#include "tissueq/kinematics/arm_kinematics.hpp"

namespace tissueq::hal_sim {

class SimArm final : public hal::Arm {
 public:
  // `port` must outlive the arm. `stale_ns`: a newest sample older than this
  // (port.now_ns() - its stamp) makes read() error(kMissingFeedback); on the
  // direct port samples are stamped when taken, so they are never stale.
  // `kinematics`: the arm's (sim::scene_kinematics of the scene; it must
  // configure, else the arm stays cartesian and configured() is false).
  explicit SimArm(PlantPort& port, std::int64_t stale_ns = 100'000'000,
                  const kinematics::ArmKinematicsConfig& kinematics = {}) noexcept
      : port_(port), stale_ns_(stale_ns), kinematics_ok_(kin_.configure(kinematics).is_ok()) {}

  // ok at once, and clears a quick stop (the plant's graspers are ideal
  // servos: no start-up). Real-time safe here, though the contract does not
  // require it.
  rt::Status enable() noexcept override;
  // ok at once; write() then refuses. Real-time safe here.
  rt::Status disable() noexcept override;
  // ok: nothing more is applied until enable(), so the graspers hold where
  // they are. Real-time safe: yes.
  rt::Status quick_stop() noexcept override;
  // Real-time safe: yes. Fills out from the newest plant sample: positions,
  // stamp, per axis (axis_count: the kinematics' axes) enabled (enabled() and
  // the plant sound), fault (the plant failed), feedback_fresh (a new sample
  // this call), following_error false, device_word 0; rcm: the joints of the
  // positions (has_joints).
  // ok: a sound plant and a sample newer than stale_ns.
  // fail_safe(kDeviceFault): the plant failed (out still filled).
  // error(kMissingFeedback): the newest sample is older than stale_ns (out
  // holds it, not fresh).
  // error(kNotEnabled): the port has never given a sample (out untouched).
  rt::Status read(hal::ArmState& out) noexcept override;
  // Real-time safe: yes. Checked in this order; "nothing done" in every
  // refusal:
  // fail_safe(kDeviceFault): the plant failed.
  // error(kNotEnabled): not enabled, or quick-stopped since enable().
  // error(kInvalidArgument): a non-finite position.
  // error(kOutOfRange): a position outside the scene's workspace box (the
  // arm's travel).
  // error(kJointLimit): the kinematics refused the pose (near a port, beyond
  // a joint limit; last_refusal() says which).
  // ok: the command went to the port (direct: the graspers are at cmd now;
  // threaded: at the plant thread's next step).
  rt::Status write(const hal::ArmCommand& cmd) noexcept override;

  bool enabled() const noexcept { return enabled_; }
  bool configured() const noexcept { return kinematics_ok_; }
  const kinematics::ArmKinematics& kinematics() const noexcept { return kin_; }
  const kinematics::Refused& last_refusal() const noexcept { return refusal_; }

 private:
  PlantPort& port_;
  std::int64_t stale_ns_;
  kinematics::ArmKinematics kin_{};
  bool kinematics_ok_ = true;
  kinematics::Refused refusal_{};
  PlantSample last_{};
  bool have_sample_ = false;
  bool enabled_ = false;
  bool quick_stopped_ = false;
};

}  // namespace tissueq::hal_sim
