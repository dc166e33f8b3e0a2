#pragma once
// The last word before a command reaches the arm. Every cycle it checks the
// shaped setpoints and the arm's state and either passes the setpoints (maybe
// limited), holds, or latches a fault. Every intervention is counted.
//
//   workspace   each grasper kept inside its box (setpoint clamped)
//   stretch     each grasper kept within max_stretch_m of its rest point, a
//               cap on tissue strain (setpoint pulled back onto the circle)
//   step        a setpoint may not move more than max_step_m per cycle
//   watchdog    no fresh Observation for observation_timeout_ns: the camera
//               is gone, a fault (kStale) is latched (the controller does not
//               filter again: this is the whole stale-observation policy)
//   fault latch an arm fail-safe or fault bit, or a NaN setpoint: hold the
//               last safe setpoint until reset() (not real-time)
//   joints      (kinematics rcm) every passed setpoint must have joints inside
//               the instruments' limits, away from the port and, with
//               joint_rate_period_s > 0, under the joint speed limits from
//               the last one; else fail_safe(kJointLimit) is latched (a
//               refusal, never a clamp: refused() names grasper and limit).
//               configure() refuses workspace boxes the joints cannot reach,
//               so the Cartesian limits above keep the controller clear of
//               these. Cartesian kinematics (the default) never refuses.
#include <array>
#include <cstdint>

#include "tissueq/hal/types.hpp"
#include "tissueq/kinematics/arm_kinematics.hpp"
#include "tissueq/rt/status.hpp"

namespace tissueq::control {

struct Box {
  hal::Vec2 min;
  hal::Vec2 max;
};

struct SafetyLimits {
  std::array<Box, rt::kGraspers> workspace{};
  std::array<hal::Vec2, rt::kGraspers> rest{};  // grasp positions at rest
  double max_stretch_m = 0.02;
  double max_step_m = 0.0002;  // per cycle
  std::int64_t observation_timeout_ns = 500'000'000;
  kinematics::ArmKinematicsConfig kinematics{};  // the arm's (cartesian: no joint limits)
  double joint_rate_period_s = 0.0;  // > 0: joint speeds checked between cycles this far apart
};

// Default limits around the graspers' rest points: a square box of
// +-half_box_m and a stretch cap of stretch_m.
SafetyLimits limits_around(const std::array<hal::Vec2, rt::kGraspers>& rest, double half_box_m,
                           double stretch_m, double max_step_m) noexcept;

struct SafetyCounters {
  std::uint64_t workspace_clamps = 0;
  std::uint64_t stretch_clamps = 0;
  std::uint64_t step_limits = 0;
  std::uint64_t stale_holds = 0;
  std::uint64_t faults = 0;
  std::uint64_t total() const noexcept {
    return workspace_clamps + stretch_clamps + step_limits + stale_holds + faults;
  }
};

class SafetySupervisor {
 public:
  // Not real-time. ok, or error(kInvalidArgument) for an empty box, a rest
  // point outside its box, non-positive limits, kinematics that do not
  // configure, or (rcm) a workspace box with a point the joints cannot reach
  // (kinematics::ArmKinematics::reaches). error(kJointLimit) for the last;
  // refused() then names the grasper and the limit.
  rt::Status configure(const SafetyLimits& limits) noexcept;

  // Starts from a known safe setpoint (normally the measured positions).
  // Clears the latch and the counters. Not real-time.
  void reset(const std::array<hal::Vec2, rt::kGraspers>& at) noexcept;

  // One cycle. `wanted`: the shaper's setpoints; `arm`: this cycle's arm read
  // status and state; `observation_age_ns`: now minus the newest Observation's
  // frame time (< 0: no observation needed this cycle). Writes the command to
  // send into `out`. Real-time safe.
  //   ok                    out = wanted, possibly limited (counters say how)
  //   fail_safe(reason)     fault latched now or earlier: out holds the last safe
  //                         setpoint; the caller must quick_stop() the arm.
  //                         fail_safe(kStale): the observation was older than
  //                         observation_timeout_ns (counted in stale_holds and
  //                         faults), latched like any fault
  //                         fail_safe(kJointLimit): the limited setpoint's joints
  //                         were refused (see the header comment), refused() says why
  rt::Status filter(const hal::ArmCommand& wanted, rt::Status arm_status, const hal::ArmState& arm,
                    std::int64_t observation_age_ns, hal::ArmCommand& out) noexcept;

  // Pulls a move's target for grasper k into the allowed set (stretch circle,
  // then workspace box), counting the intervention, so that the controller never
  // aims outside what filter() would pass. Real-time safe.
  hal::Vec2 limit_target(int k, hal::Vec2 p) noexcept;
  // The same pull without counting: where limit_target would put p. Real-time safe.
  hal::Vec2 limited(int k, hal::Vec2 p) const noexcept;

  // Moves the last safe setpoint to `at` (an episode reset that moved the
  // graspers) keeping counters and latch; the joint speed check starts again
  // from the next setpoint. Real-time safe.
  void rebase(const std::array<hal::Vec2, rt::kGraspers>& at) noexcept {
    last_.position_m = at;
    has_last_q_ = false;
  }

  // Latches a fault from outside (e.g. the operator, a plant blow-up). Real-time safe.
  void latch(rt::Reason why) noexcept;

  // The kinematics refusal behind a kJointLimit latch (or configure error);
  // Refused{} when there was none. Real-time safe.
  const kinematics::Refused& refused() const noexcept { return refused_; }
  const kinematics::ArmKinematics& kinematics() const noexcept { return kin_; }

  bool latched() const noexcept { return latched_; }
  rt::Reason latched_reason() const noexcept { return latch_reason_; }
  const SafetyCounters& counters() const noexcept { return counters_; }
  // A resumed run's counters go on from its checkpoint's. Not real-time.
  void restore_counters(const SafetyCounters& c) noexcept { counters_ = c; }
  const hal::ArmCommand& last_command() const noexcept { return last_; }
  const SafetyLimits& limits() const noexcept { return lim_; }

 private:
  // Stretch circle, then workspace box; says which of them moved p.
  hal::Vec2 pull(int k, hal::Vec2 p, bool& stretched, bool& boxed) const noexcept;
  // Refused{} when every point checked of each box has joints (see configure()).
  kinematics::Refused boxes_reachable(const SafetyLimits& l) const noexcept;
  // The joints of `out` (and their speed from the last ones); Refused{} or why not.
  kinematics::Refused joints_allowed(const hal::ArmCommand& out) noexcept;

  SafetyLimits lim_;
  SafetyCounters counters_;
  hal::ArmCommand last_;
  bool latched_ = false;
  rt::Reason latch_reason_ = rt::Reason::kNone;
  kinematics::ArmKinematics kin_;
  kinematics::Joints last_q_{};
  bool has_last_q_ = false;
  kinematics::Refused refused_{};
};

}  // namespace tissueq::control
