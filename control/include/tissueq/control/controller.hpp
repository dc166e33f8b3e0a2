#pragma once
// The episode state machine of the paper's Algorithm 1 inside the servo cycle,
// around one decision rule (learning::DecisionRule: the Q-learner, or a
// baseline: random actions, the Broyden servo). The loop owns everything but
// the rule: observing, the phases, timing, moving, safety.
//
// One decision = observe, record, learn from the last move, choose, aim. The
// chosen move then runs for move_s (the shaper spreads it over the servo
// cycles), the tissue settles for settle_s, and the next observation is asked
// for. Training runs N_episode episodes of N_action decisions, resetting the
// scene at each episode start; testing runs one episode that ends when the
// rule's stop rule holds (the learner: the paper's f17, the greedy action is
// "both still" and R(s) > the success threshold).
//
// Every cycle, whatever the phase: read the arm, step the shaper, pass the
// setpoints through the safety supervisor (which also owns the observation
// watchdog), write the arm. A fail-safe from the arm, its write or the
// supervisor commands a quick stop and ends the loop (kDeactivate).
// Everything here is fixed-size and real-time safe after configure().
#include <array>
#include <cstdint>

#include "tissueq/control/action_mapper.hpp"
#include "tissueq/control/decision_record.hpp"
#include "tissueq/control/safety.hpp"
#include "tissueq/control/setpoint_shaper.hpp"
#include "tissueq/hal/arm.hpp"
#include "tissueq/learning/decision_rule.hpp"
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
  // A move toward `target` has begun (the setpoints shaped to stop on it,
  // after the safety limits): unless the supervisor intervenes, the graspers
  // stand there from the move's end until the next observation. A hint only;
  // a lockstep simulation uses it to draw the coming frame's instruments
  // early (system::SimSession). Called from the cycle: must be real-time
  // safe. Default: nothing.
  virtual void motion_target(const GrasperTargets& target) noexcept { (void)target; }
};

struct ControllerConfig {
  bool train = true;                  // false: one test episode (the rule in Mode::kGreedyTest)
  int episodes = 10;                  // N_episode (training)
  int actions_per_episode = 200;      // N_action (training)
  int test_actions = 200;             // most decisions of a test episode
  bool stop_when_done = true;         // test: end when the rule's stop rule holds
  bool retreat_on_occlusion = false;  // undo at once a move after which a TTP was hidden
  // Offer the rule only the moves the safety limits leave whole: at its
  // stretch cap or workspace edge a grasper's outward move is neither chosen
  // (greedy or random: a refused random move becomes "still") nor counted in
  // max_a' Q(s', a'), so the controller never aims where safety pulls it back.
  bool mask_refused_moves = false;
  double step_m = 0.001;  // action step of each grasper
  double move_s = 0.05;
  double settle_s = 0.15;
  std::array<rt::Pixel, rt::kTtps> idp_px{};  // IDPs in pixels
  // Where the TTPs are at each episode's start (as a surgeon clicks them; the
  // tracker is given the same): the rule's state until a TTP is first seen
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
  std::int64_t actions_to_success = -1;  // test: decisions until the stop rule held, -1 if never
  bool success = false;                  // last observation had R > threshold
  double final_error_px = 0.0;
  double final_reward = 0.0;
  rt::Status status;  // fail-safe reason when the run was deactivated
  bool diverged = false;
};

// Where a training stands after a whole episode: what a checkpoint keeps of
// the controller (system/checkpoint.hpp). Fixed-size.
struct ControllerProgress {
  int episode = 0;            // episodes done = the next episode's index
  std::int64_t t_ns = 0;      // time of the cycle that ended the episode
  ControllerSummary summary;  // counters so far
  SafetyCounters safety;
};

// Told of every whole training episode (not after a divergence), from the
// cycle: episode_ended must be real-time safe (copy, publish, return).
class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  virtual void episode_ended(const ControllerProgress& progress) noexcept = 0;
};

class Controller final : public rt::CycleTask {
 public:
  using Records = rt::LogRing<DecisionRecord, 8192>;

  // `rule`: the learner (a learning::QLearner) or a baseline; the controller
  // sets its mode in configure() and otherwise only calls it from the cycle.
  Controller(hal::Arm& arm, rt::LatestMailbox<rt::Observation>& observations,
             learning::DecisionRule& rule, EpisodeHooks& hooks, Records& records) noexcept
      : arm_(arm), obs_(observations), rule_(rule), hooks_(hooks), records_(records) {}

  // Not real-time. ok, or error(kInvalidArgument) naming nothing: check the
  // config's fields (counts > 0, times > 0, step > 0, limits valid).
  rt::Status configure(const ControllerConfig& cfg, const SafetyLimits& limits) noexcept;

  // Continues a training from a checkpoint: after configure(), before the
  // first cycle. The next cycle starts episode p.episode with the summary and
  // safety counters of p. Not real-time. ok, or error(kInvalidArgument) when
  // not training or p.episode is outside [1, episodes).
  rt::Status resume(const ControllerProgress& p) noexcept;
  // Null: none (the default). Set before the run; not owned.
  void set_episode_observer(EpisodeObserver* observer) noexcept { observer_ = observer; }

  rt::CycleOutcome cycle(const rt::CycleContext& ctx) noexcept override;

  Phase phase() const noexcept { return phase_; }
  const ControllerSummary& summary() const noexcept { return summary_; }
  const SafetySupervisor& safety() const noexcept { return safety_; }
  int episode() const noexcept { return episode_; }

 private:
  void start_episode(std::int64_t now) noexcept;
  // One decision: record, learn, choose, aim. Returns false when the run is
  // over (finished or failed).
  bool decide(const rt::Observation& o, std::int64_t now) noexcept;
  learning::State state_from(const rt::Observation& o) noexcept;
  // The decision's log row and the summary's per-observation figures.
  DecisionRecord record(const rt::Observation& o, const learning::State& s, double r,
                        std::int64_t now) noexcept;
  // The rule learns from the move that led from s_prev_ to s (if there was one).
  void learn(const learning::State& s, double r, bool valid, const learning::MoveMask& mask,
             DecisionRecord& rec) noexcept;
  // The next action into `action`; false when the episode is over (budget
  // spent or, testing, the stop rule held).
  bool choose(const learning::State& s, double r, bool valid, const learning::MoveMask& mask,
              DecisionRecord& rec, int& action) noexcept;
  // Targets of `action` (pulled inside the safety limits), the move it makes
  // in action steps, and the move phase.
  void aim(int action, std::int64_t now) noexcept;
  // Ends the episode (at time now); false when the run is over.
  bool end_episode(std::int64_t now) noexcept;
  // The moves the safety limits let each grasper make from targets_ (all of
  // them unless cfg_.mask_refused_moves).
  learning::MoveMask allowed_moves() const noexcept;

  hal::Arm& arm_;
  rt::LatestMailbox<rt::Observation>& obs_;
  learning::DecisionRule& rule_;
  EpisodeHooks& hooks_;
  Records& records_;
  EpisodeObserver* observer_ = nullptr;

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
  learning::Vec4 dq_prev_ = learning::Vec4::Zero();  // a_prev_'s displacement, action steps
  bool prev_valid_ = false;
  bool have_prev_ = false;
  std::array<rt::Pixel, rt::kTtps> last_ttp_{};
  hal::ArmState arm_state_;
  GrasperTargets targets_{};
};

}  // namespace tissueq::control
