#pragma once
// The learner issue's baselines (learning::RandomPolicy, learning::BroydenServo)
// in the same loop as the Controller's test episode, on the same plant: one
// episode of at most `test_actions` decisions; each decision observes, chooses,
// moves by step_m over move_s through the same SetpointShaper and
// SafetySupervisor, and settles for settle_s. Broyden's servo learns its
// Jacobian online from each move (it needs no training episodes); the episode
// ends when it chooses "both still" with R(s) > the success threshold, the
// paper's stop rule. Random actions never stop early.
// Real-time safe after construction (fixed-size, noexcept), like the Controller.
#include <cstdint>

#include "tissueq/control/action_mapper.hpp"
#include "tissueq/control/controller.hpp"
#include "tissueq/control/safety.hpp"
#include "tissueq/control/setpoint_shaper.hpp"
#include "tissueq/hal/arm.hpp"
#include "tissueq/learning/broyden_servo.hpp"
#include "tissueq/learning/random_policy.hpp"
#include "tissueq/rt/cycle.hpp"
#include "tissueq/rt/mailbox.hpp"
#include "tissueq/rt/observation.hpp"

namespace tissueq::cli {

enum class Baseline : std::uint8_t { kRandom, kBroyden };

struct BaselineSummary {
  int actions = 0;
  std::int64_t actions_to_success = -1;
  bool success = false;
  double initial_error_px = 0.0;
  double final_error_px = 0.0;
  std::uint64_t occluded = 0;
  rt::Status status;
};

class BaselineTask final : public rt::CycleTask {
 public:
  BaselineTask(Baseline kind, std::uint64_t seed, hal::Arm& arm,
               rt::LatestMailbox<rt::Observation>& obs, control::EpisodeHooks& hooks,
               double success_reward) noexcept;

  // ok, or error(kInvalidArgument) when the config or limits are unusable.
  rt::Status configure(const control::ControllerConfig& cfg,
                       const control::SafetyLimits& limits) noexcept;
  rt::CycleOutcome cycle(const rt::CycleContext& ctx) noexcept override;
  const BaselineSummary& summary() const noexcept { return sum_; }

 private:
  void decide(const rt::Observation& o, std::int64_t now) noexcept;

  Baseline kind_;
  hal::Arm& arm_;
  rt::LatestMailbox<rt::Observation>& obs_;
  control::EpisodeHooks& hooks_;
  double success_reward_;
  learning::RandomPolicy random_;
  learning::BroydenServo broyden_;
  control::ControllerConfig cfg_;
  control::ActionMapper mapper_;
  control::SetpointShaper shaper_;
  control::SafetySupervisor safety_;
  BaselineSummary sum_;
  control::Phase phase_ = control::Phase::kStartEpisode;
  std::int64_t phase_end_ns_ = 0;
  std::int64_t not_before_ns_ = 0;
  std::uint64_t last_sequence_ = 0;
  learning::State s_prev_;
  learning::Vec4 dq_prev_ = learning::Vec4::Zero();
  bool prev_valid_ = false;
  bool have_prev_ = false;
  std::array<rt::Pixel, rt::kTtps> last_ttp_{};
  hal::ArmState arm_state_;
  control::GrasperTargets targets_{};
};

}  // namespace tissueq::cli
