#include "baseline_task.hpp"

#include <cmath>

#include "tissueq/learning/reward.hpp"

namespace tissueq::cli {

namespace {

std::int64_t seconds_to_ns(double s) noexcept {
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

control::ActionMoves moves_of(int action) noexcept {
  const auto c = learning::action_components(action);
  control::ActionMoves m;
  m[0] = {static_cast<std::int8_t>(c[0]), static_cast<std::int8_t>(c[1])};
  m[1] = {static_cast<std::int8_t>(c[2]), static_cast<std::int8_t>(c[3])};
  return m;
}

learning::BroydenConfig broyden_config(double success_reward) noexcept {
  learning::BroydenConfig c;
  c.success_reward = success_reward;
  return c;
}

}  // namespace

BaselineTask::BaselineTask(Baseline kind, std::uint64_t seed, hal::Arm& arm,
                           rt::LatestMailbox<rt::Observation>& obs, control::EpisodeHooks& hooks,
                           double success_reward) noexcept
    : kind_(kind),
      arm_(arm),
      obs_(obs),
      hooks_(hooks),
      success_reward_(success_reward),
      random_(seed),
      broyden_(broyden_config(success_reward)) {}

rt::Status BaselineTask::configure(const control::ControllerConfig& cfg,
                                   const control::SafetyLimits& limits) noexcept {
  if (cfg.test_actions <= 0 || !(cfg.move_s > 0) || cfg.settle_s < 0)
    return rt::Status::error(rt::Reason::kInvalidArgument);
  if (!mapper_.configure(cfg.step_m).is_ok() || !shaper_.configure(cfg.shaper).is_ok() ||
      limits.max_step_m < shaper_.max_step_m())
    return rt::Status::error(rt::Reason::kInvalidArgument);
  control::SafetyLimits lim = limits;
  lim.observation_timeout_ns = cfg.observation_timeout_ns;
  if (!safety_.configure(lim).is_ok()) return rt::Status::error(rt::Reason::kInvalidArgument);
  safety_.reset(limits.rest);
  cfg_ = cfg;
  sum_ = {};
  phase_ = control::Phase::kStartEpisode;
  return rt::Status::ok();
}

void BaselineTask::decide(const rt::Observation& o, std::int64_t now) noexcept {
  learning::State s;
  for (int k = 0; k < rt::kTtps; ++k) {
    if (o.ttp[k].valid) last_ttp_[k] = {o.ttp[k].u, o.ttp[k].v};
    s.t[k] = {last_ttp_[k].u, last_ttp_[k].v};
    s.d[k] = {cfg_.idp_px[k].u, cfg_.idp_px[k].v};
  }
  const bool valid = o.all_valid();
  if (!valid) ++sum_.occluded;
  const double r = learning::reward(s);
  sum_.final_error_px = learning::error_norm_of_reward(r);
  if (sum_.actions == 0 && !have_prev_) sum_.initial_error_px = sum_.final_error_px;
  sum_.success = r > success_reward_;
  // Broyden learns from the move it made, in action steps, between valid views.
  if (kind_ == Baseline::kBroyden && have_prev_ && valid && prev_valid_)
    broyden_.observe(dq_prev_, s_prev_, s);
  if (sum_.actions >= cfg_.test_actions) {
    phase_ = control::Phase::kDone;
    return;
  }
  const int a = kind_ == Baseline::kBroyden ? broyden_.select(s) : random_.select(s);
  if (kind_ == Baseline::kBroyden && a == learning::kStillAction && sum_.success) {
    sum_.actions_to_success = sum_.actions;
    phase_ = control::Phase::kDone;
    return;
  }
  control::GrasperTargets next{};
  (void)mapper_.apply(moves_of(a), targets_, next);
  for (int k = 0; k < rt::kGraspers; ++k) {
    const hal::Vec2 p = safety_.limit_target(k, next[k]);
    dq_prev_(2 * k) = (p.x - targets_[k].x) / cfg_.step_m;
    dq_prev_(2 * k + 1) = (p.y - targets_[k].y) / cfg_.step_m;
    targets_[k] = p;
  }
  shaper_.set_target(targets_);
  s_prev_ = s;
  prev_valid_ = valid;
  have_prev_ = true;
  ++sum_.actions;
  phase_end_ns_ = now + seconds_to_ns(cfg_.move_s);
  phase_ = control::Phase::kMoving;
}

rt::CycleOutcome BaselineTask::cycle(const rt::CycleContext& ctx) noexcept {
  const std::int64_t now = ctx.now_ns;
  const rt::Status arm_status = arm_.read(arm_state_);
  switch (phase_) {
    case control::Phase::kStartEpisode: {
      control::GrasperTargets start{};
      const rt::Status st = hooks_.begin_episode(0, start);
      if (!st.is_ok()) {
        sum_.status = st;
        phase_ = control::Phase::kFailed;
        break;
      }
      targets_ = start;
      shaper_.reset(start);
      safety_.rebase(start);
      not_before_ns_ = now;
      hooks_.request_observation(now);
      phase_ = control::Phase::kAwaitObservation;
      break;
    }
    case control::Phase::kAwaitObservation: {
      rt::Observation o;
      if (obs_.take(o) && o.sequence != last_sequence_ && o.frame_stamp_ns >= not_before_ns_) {
        last_sequence_ = o.sequence;
        decide(o, now);
      }
      break;
    }
    case control::Phase::kMoving:
      if (now >= phase_end_ns_) {
        phase_end_ns_ = now + seconds_to_ns(cfg_.settle_s);
        phase_ = control::Phase::kSettling;
      }
      break;
    case control::Phase::kSettling:
      if (now >= phase_end_ns_) {
        not_before_ns_ = now;
        hooks_.request_observation(now);
        phase_ = control::Phase::kAwaitObservation;
      }
      break;
    case control::Phase::kDone:
    case control::Phase::kFailed:
      break;
  }
  if (phase_ == control::Phase::kFailed) {
    (void)arm_.quick_stop();
    return rt::CycleOutcome::kDeactivate;
  }
  hal::ArmCommand wanted;
  wanted.position_m = shaper_.step();
  hal::ArmCommand cmd;
  const rt::Status st = safety_.filter(wanted, arm_status, arm_state_, -1, cmd);
  if (st.is_fail_safe() || arm_.write(cmd).is_fail_safe()) {
    (void)arm_.quick_stop();
    sum_.status = st.is_fail_safe() ? st : rt::Status::fail_safe(rt::Reason::kDeviceFault);
    phase_ = control::Phase::kFailed;
    return rt::CycleOutcome::kDeactivate;
  }
  return phase_ == control::Phase::kDone ? rt::CycleOutcome::kFinished
                                         : rt::CycleOutcome::kContinue;
}

}  // namespace tissueq::cli
