#pragma once
// The episode state machine of the paper's Algorithm 1 inside the servo cycle.
//
// One decision = observe, reward, update, choose. The chosen move then runs for
// move_s (the shaper spreads it over the servo cycles), the tissue settles for
// settle_s, and the next observation is asked for. Training runs N_episode
// episodes of N_action decisions, resetting the scene at each episode start;
// testing runs one greedy episode that ends when the paper's stop feature (f17)
// holds: the greedy action is "both still" and R(s) > the success threshold.
//
// Every cycle, whatever the phase: read the arm, step the shaper, pass the
// setpoints through the safety supervisor, write the arm. A fail-safe from the
// arm or the supervisor commands a quick stop and ends the loop (kDeactivate).
// Everything here is fixed-size and real-time safe after configure().
#include <array>
#include <cstdint>

#include "tissueq/control/action_mapper.hpp"
#include "tissueq/control/decision_record.hpp"
#include "tissueq/control/safety.hpp"
#include "tissueq/control/setpoint_shaper.hpp"
#include "tissueq/hal/arm.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/rt/cycle.hpp"
#include "tissueq/rt/log_ring.hpp"
#include "tissueq/rt/mailbox.hpp"
#include "tissueq/rt/observation.hpp"

namespace tissueq::control {

// What the controller needs from its surroundings at episode boundaries and
// when it wants an observation. Both calls are made from the cycle and must be
// real-time safe.
class EpisodeHooks {
 public:
  virtual ~EpisodeHooks() = default;
  // Puts the scene in its initial configuration for episode `episode` and
  // gives the graspers' start setpoints. In simulation: reset the plant. On a
  // robot: the start pose the arm is already at. ok, or an error that ends the run.
  virtual rt::Status begin_episode(int episode, GrasperTargets& start) noexcept = 0;
  // The controller waits for an Observation whose frame was taken at or after
  // `not_before_ns`. A lockstep harness renders and tracks one; a free-running
  // vision thread needs nothing.
  virtual void request_observation(std::int64_t not_before_ns) noexcept = 0;
};

struct ControllerConfig {
  bool train = true;                  // false: one greedy test episode (epsilon = alpha = 0)
  int episodes = 10;                  // N_episode (training)
  int actions_per_episode = 200;      // N_action (training)
  int test_actions = 200;             // most decisions of a test episode
  bool stop_when_done = true;         // test: end at f17 (greedy still and R > threshold)
  bool retreat_on_occlusion = false;  // undo at once a move after which a TTP was hidden
  // Offer the learner only the moves the safety limits leave whole: at its
  // stretch cap or workspace edge a grasper's outward move is neither chosen
  // (greedy or random: a refused random move becomes "still") nor counted in
  // max_a' Q(s', a'), so the controller never aims where safety pulls it back.
  bool mask_refused_moves = false;
  double step_m = 0.001;  // action step of each grasper
  double move_s = 0.05;
  double settle_s = 0.15;
  std::array<rt::Pixel, rt::kTtps> idp_px{};  // IDPs in pixels
  // Where the TTPs are at each episode's start (as a surgeon clicks them; the
  // tracker is given the same): the learner's state until a TTP is first seen
  // valid in the episode. Default (0, 0) for callers that do not know.
  std::array<rt::Pixel, rt::kTtps> initial_ttp_px{};
  std::int64_t observation_timeout_ns = 2'000'000'000;  // no fresh frame this long: fail safe
  ShaperLimits shaper{};                                // from limits_for_move() unless set
};

enum class Phase : std::uint8_t {
  kStartEpisode,
  kAwaitObservation,
  kMoving,
  kSettling,
  kDone,
  kFailed
};

struct ControllerSummary {
  std::uint64_t decisions = 0;
  std::uint64_t occluded = 0;            // decisions whose observation was invalid
  std::uint64_t updates_halted = 0;      // TD updates skipped (occlusion)
  std::uint64_t retreats = 0;            // moves undone because they hid a TTP
  std::int64_t actions_to_success = -1;  // test: decisions until f17 held, -1 if never
  bool success = false;                  // last observation had R > threshold
  double final_error_px = 0.0;
  double final_reward = 0.0;
  rt::Status status;  // fail-safe reason when the run was deactivated
  bool diverged = false;
};

class Controller final : public rt::CycleTask {
 public:
  using Records = rt::LogRing<DecisionRecord, 8192>;

  Controller(hal::Arm& arm, rt::LatestMailbox<rt::Observation>& observations,
             learning::QLearner& learner, EpisodeHooks& hooks, Records& records) noexcept
      : arm_(arm), obs_(observations), learner_(learner), hooks_(hooks), records_(records) {}

  // Not real-time. ok, or error(kInvalidArgument) naming nothing: check the
  // config's fields (counts > 0, times > 0, step > 0, limits valid).
  rt::Status configure(const ControllerConfig& cfg, const SafetyLimits& limits) noexcept;

  rt::CycleOutcome cycle(const rt::CycleContext& ctx) noexcept override;

  Phase phase() const noexcept { return phase_; }
  const ControllerSummary& summary() const noexcept { return summary_; }
  const SafetySupervisor& safety() const noexcept { return safety_; }
  int episode() const noexcept { return episode_; }

 private:
  void start_episode(std::int64_t now) noexcept;
  // Returns false when the run is over (finished or failed).
  bool decide(const rt::Observation& o, std::int64_t now) noexcept;
  learning::State state_from(const rt::Observation& o) noexcept;
  // The moves the safety limits let each grasper make from targets_ (all of
  // them unless cfg_.mask_refused_moves).
  learning::MoveMask allowed_moves() const noexcept;

  hal::Arm& arm_;
  rt::LatestMailbox<rt::Observation>& obs_;
  learning::QLearner& learner_;
  EpisodeHooks& hooks_;
  Records& records_;

  ControllerConfig cfg_;
  ActionMapper mapper_;
  SetpointShaper shaper_;
  SafetySupervisor safety_;
  ControllerSummary summary_;

  Phase phase_ = Phase::kStartEpisode;
  int episode_ = 0;
  int n_action_ = 0;
  std::int64_t phase_end_ns_ = 0;
  std::int64_t wait_since_ns_ = 0;
  std::int64_t not_before_ns_ = 0;
  std::uint64_t last_sequence_ = 0;
  learning::State s_prev_;
  int a_prev_ = learning::kStillAction;
  bool prev_valid_ = false;
  bool have_prev_ = false;
  std::array<rt::Pixel, rt::kTtps> last_ttp_{};
  hal::ArmState arm_state_;
  GrasperTargets targets_{};
};

}  // namespace tissueq::control
