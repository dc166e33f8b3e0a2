#include "tissueq/control/controller.hpp"

#include <cmath>

#include "tissueq/learning/reward.hpp"

namespace tissueq::control {

namespace {

std::int64_t seconds_to_ns(double s) noexcept {
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

ActionMoves moves_of(int action) noexcept {
  const auto c = learning::action_components(action);
  ActionMoves m;
  m[0] = {static_cast<std::int8_t>(c[0]), static_cast<std::int8_t>(c[1])};
  m[1] = {static_cast<std::int8_t>(c[2]), static_cast<std::int8_t>(c[3])};
  return m;
}

}  // namespace

rt::Status Controller::configure(const ControllerConfig& cfg, const SafetyLimits& limits) noexcept {
  const bool counts_ok = cfg.episodes > 0 && cfg.actions_per_episode > 0 && cfg.test_actions > 0;
  const bool times_ok = cfg.move_s > 0 && cfg.settle_s >= 0 && cfg.observation_timeout_ns > 0;
  if (!counts_ok || !times_ok) return rt::Status::error(rt::Reason::kInvalidArgument);
  if (!mapper_.configure(cfg.step_m).is_ok())
    return rt::Status::error(rt::Reason::kInvalidArgument);
  if (!shaper_.configure(cfg.shaper).is_ok())
    return rt::Status::error(rt::Reason::kInvalidArgument);
  // The supervisor's step limit must let the shaped setpoints through.
  if (limits.max_step_m < shaper_.max_step_m())
    return rt::Status::error(rt::Reason::kInvalidArgument);
  SafetyLimits lim = limits;
  lim.observation_timeout_ns = cfg.observation_timeout_ns;  // one watchdog, set here
  if (!safety_.configure(lim).is_ok()) return rt::Status::error(rt::Reason::kInvalidArgument);
  cfg_ = cfg;
  safety_.reset(limits.rest);
  rule_.set_mode(cfg.train ? learning::Mode::kTrain : learning::Mode::kGreedyTest);
  summary_ = {};
  phase_ = Phase::kStartEpisode;
  episode_ = 0;
  return rt::Status::ok();
}

learning::State Controller::state_from(const rt::Observation& o) noexcept {
  learning::State s;
  for (int k = 0; k < rt::kTtps; ++k) {
    // An invalid TTP keeps its last known position: the choice of the next
    // action goes on (the paper: vision is restored by the policy's own
    // actions); only the weight update is halted.
    if (o.ttp[k].valid) last_ttp_[k] = {o.ttp[k].u, o.ttp[k].v};
    s.t[k] = {last_ttp_[k].u, last_ttp_[k].v};
    s.d[k] = {cfg_.idp_px[k].u, cfg_.idp_px[k].v};
  }
  return s;
}

void Controller::start_episode(std::int64_t now) noexcept {
  GrasperTargets start{};
  const rt::Status st = hooks_.begin_episode(episode_, start);
  if (!st.is_ok()) {
    summary_.status = st;
    phase_ = Phase::kFailed;
    return;
  }
  targets_ = start;
  last_ttp_ = cfg_.initial_ttp_px;  // not the previous episode's last view
  shaper_.reset(start);
  safety_.rebase(start);
  rule_.begin_episode(episode_);
  n_action_ = 0;
  have_prev_ = false;
  prev_valid_ = false;
  not_before_ns_ = now;
  wait_since_ns_ = now;
  hooks_.request_observation(now);
  phase_ = Phase::kAwaitObservation;
}

learning::MoveMask Controller::allowed_moves() const noexcept {
  learning::MoveMask mask;
  if (!cfg_.mask_refused_moves) return mask;
  const double step = mapper_.step_m();
  for (int k = 0; k < rt::kGraspers; ++k) {
    std::uint8_t bits = 1U;  // still
    for (int m = 1; m < learning::kMoves; ++m) {
      const auto& c = learning::kMoveComponents[static_cast<std::size_t>(m)];
      const hal::Vec2 to{targets_[k].x + step * c[0], targets_[k].y + step * c[1]};
      const hal::Vec2 lim = safety_.limited(k, to);
      // Allowed only if the limits leave it whole (1 nm: rounding, not a pull).
      if (std::fabs(lim.x - to.x) < 1e-9 && std::fabs(lim.y - to.y) < 1e-9)
        bits = static_cast<std::uint8_t>(bits | (1U << m));
    }
    mask.allowed[static_cast<std::size_t>(k)] = bits;
  }
  return mask;
}

DecisionRecord Controller::record(const rt::Observation& o, const learning::State& s, double r,
                                  std::int64_t now) noexcept {
  DecisionRecord rec;
  rec.t_ns = now;
  rec.episode = episode_;
  rec.index = n_action_;
  rec.reward = r;
  rec.error_px = learning::error_norm_of_reward(r);
  rec.occluded = !o.all_valid();
  rec.ttp_px = {s.t[0].x(), s.t[0].y(), s.t[1].x(), s.t[1].y()};
  rec.ttp_why = {static_cast<std::uint8_t>(o.ttp[0].why), static_cast<std::uint8_t>(o.ttp[1].why)};
  rec.grasper_m = shaper_.position();
  ++summary_.decisions;
  if (rec.occluded) ++summary_.occluded;
  summary_.final_error_px = rec.error_px;
  summary_.final_reward = r;
  summary_.success = r > rule_.success_reward();
  return rec;
}

void Controller::learn(const learning::State& s, double r, bool valid,
                       const learning::MoveMask& mask, DecisionRecord& rec) noexcept {
  if (!have_prev_) return;
  const bool update_valid = valid && prev_valid_;
  const learning::StepResult step = rule_.learn({.s = s_prev_,
                                                 .action = a_prev_,
                                                 .dq = dq_prev_,
                                                 .reward = r,
                                                 .s_next = s,
                                                 .valid = update_valid,
                                                 .next_mask = mask});
  rec.action = a_prev_;
  rec.q = step.q;
  rec.td_error = step.td_error;
  rec.alpha = step.alpha;
  rec.epsilon = step.epsilon;
  rec.updated = step.updated;
  if (cfg_.train && !update_valid) ++summary_.updates_halted;
  if (step.diverged) summary_.diverged = true;
}

bool Controller::choose(const learning::State& s, double r, bool valid,
                        const learning::MoveMask& mask, DecisionRecord& rec, int& action) noexcept {
  const int budget = cfg_.train ? cfg_.actions_per_episode : cfg_.test_actions;
  if (n_action_ >= budget) return false;
  learning::Decision d = rule_.choose(s, mask);
  if (!cfg_.train && cfg_.stop_when_done && rule_.stops(d, r)) {
    summary_.actions_to_success = n_action_;
    return false;
  }
  if (cfg_.retreat_on_occlusion && !valid && have_prev_ && prev_valid_) {
    // Our choice where the paper only halts learning: a move that hid a TTP is
    // undone at once. Acting greedily on the frozen last-known state repeats
    // the same move (the state does not change), pushing the grasper further
    // over the marker; the sheet is elastic, so the reverse move restores the
    // view. choose() above still ran, so the random stream is unchanged.
    const auto c = learning::action_components(a_prev_);
    d.action = learning::action_from_components(-c[0], -c[1], -c[2], -c[3]);
    d.explored = false;
    ++summary_.retreats;
  }
  rec.next_action = d.action;
  rec.explored = d.explored;
  if (rec.action < 0) rec.epsilon = d.epsilon;
  action = d.action;
  return true;
}

void Controller::aim(int action, std::int64_t now) noexcept {
  GrasperTargets next{};
  (void)mapper_.apply(moves_of(action), targets_, next);  // action is always a valid index
  // Aim only where the supervisor lets the graspers go: a target beyond a limit
  // would make later moves back do nothing (a state the rule cannot see). The
  // rule learns from the move really made (dq, in action steps).
  for (int k = 0; k < rt::kGraspers; ++k) {
    const hal::Vec2 p = safety_.limit_target(k, next[k]);
    dq_prev_(2 * k) = (p.x - targets_[k].x) / cfg_.step_m;
    dq_prev_(2 * k + 1) = (p.y - targets_[k].y) / cfg_.step_m;
    targets_[k] = p;
  }
  shaper_.set_target(targets_);
  hooks_.motion_target(targets_);
  a_prev_ = action;
  ++n_action_;
  phase_end_ns_ = now + seconds_to_ns(cfg_.move_s);
  phase_ = Phase::kMoving;
}

rt::Status Controller::resume(const ControllerProgress& p) noexcept {
  if (!cfg_.train || p.episode < 1 || p.episode >= cfg_.episodes)
    return rt::Status::error(rt::Reason::kInvalidArgument);
  episode_ = p.episode;
  summary_ = p.summary;
  summary_.status = rt::Status::ok();
  safety_.restore_counters(p.safety);
  phase_ = Phase::kStartEpisode;
  return rt::Status::ok();
}

bool Controller::end_episode(std::int64_t now) noexcept {
  ++episode_;
  if (cfg_.train && observer_ != nullptr && !summary_.diverged)
    observer_->episode_ended({episode_, now, summary_, safety_.counters()});
  if (!cfg_.train || episode_ >= cfg_.episodes || summary_.diverged) {
    phase_ = Phase::kDone;
    return false;
  }
  phase_ = Phase::kStartEpisode;
  return true;
}

bool Controller::decide(const rt::Observation& o, std::int64_t now) noexcept {
  const learning::State s = state_from(o);
  const learning::MoveMask mask = allowed_moves();
  const bool valid = o.all_valid();
  const double r = learning::reward(s);
  DecisionRecord rec = record(o, s, r, now);
  learn(s, r, valid, mask, rec);
  int action = learning::kStillAction;
  const bool go_on = choose(s, r, valid, mask, rec, action);
  if (have_prev_ || !cfg_.train) records_.push(rec);
  if (!go_on) return end_episode(now);
  aim(action, now);
  s_prev_ = s;
  prev_valid_ = valid;
  have_prev_ = true;
  return true;
}

rt::CycleOutcome Controller::cycle(const rt::CycleContext& ctx) noexcept {
  const std::int64_t now = ctx.now_ns;
  const rt::Status arm_status = arm_.read(arm_state_);

  switch (phase_) {
    case Phase::kStartEpisode:
      start_episode(now);
      break;
    case Phase::kAwaitObservation: {
      rt::Observation o;
      if (obs_.take(o) && o.sequence != last_sequence_ && o.frame_stamp_ns >= not_before_ns_) {
        last_sequence_ = o.sequence;
        decide(o, now);
      }
      break;
    }
    case Phase::kMoving:
      if (now >= phase_end_ns_) {
        phase_end_ns_ = now + seconds_to_ns(cfg_.settle_s);
        phase_ = Phase::kSettling;
      }
      break;
    case Phase::kSettling:
      if (now >= phase_end_ns_) {
        not_before_ns_ = now;
        wait_since_ns_ = now;
        hooks_.request_observation(now);
        phase_ = Phase::kAwaitObservation;
      }
      break;
    case Phase::kDone:
    case Phase::kFailed:
      break;
  }

  if (phase_ == Phase::kFailed) {
    (void)arm_.quick_stop();
    return rt::CycleOutcome::kDeactivate;
  }
  hal::ArmCommand wanted;
  wanted.position_m = shaper_.step();
  const std::int64_t age = phase_ == Phase::kAwaitObservation ? now - wait_since_ns_ : -1;
  hal::ArmCommand cmd;
  const rt::Status st = safety_.filter(wanted, arm_status, arm_state_, age, cmd);
  if (st.is_fail_safe()) {
    (void)arm_.quick_stop();
    summary_.status = st;
    phase_ = Phase::kFailed;
    return rt::CycleOutcome::kDeactivate;
  }
  const rt::Status wst = arm_.write(cmd);
  if (wst.is_fail_safe()) {
    (void)arm_.quick_stop();
    summary_.status = wst;
    phase_ = Phase::kFailed;
    return rt::CycleOutcome::kDeactivate;
  }
  return phase_ == Phase::kDone ? rt::CycleOutcome::kFinished : rt::CycleOutcome::kContinue;
}

}  // namespace tissueq::control
