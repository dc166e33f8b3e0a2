#include "tissueq/learning/q_learner.hpp"

#include <cmath>

namespace tissueq::learning {

LearnerConfig LearnerConfig::paper(double k) noexcept {
  LearnerConfig c;
  c.features = FeatureConfig::paper();
  c.learning_rate = LearningRateSchedule::paper(k, c.epsilon.actions_per_episode);
  return c;
}

const char* LearnerConfig::validate() const noexcept {
  if (!features.valid())
    return "features: error_scale_px and success_reward must be positive and finite";
  if (!epsilon.valid())
    return "epsilon: episodes and actions_per_episode must be > 0, min_epsilon in [0, 1]";
  if (!learning_rate.valid())
    return "learning_rate: need k > 0, 0 < gain < 1e6, cycle_actions >= 0, low_ratio in [0, 1]";
  if (learning_rate.actions_per_episode != epsilon.actions_per_episode)
    return "learning_rate.actions_per_episode must equal epsilon.actions_per_episode";
  if (!(gamma >= 0.0 && gamma < 1.0)) return "gamma: must be in [0, 1)";
  if (!(divergence_limit >= 0.0)) return "divergence_limit: must be >= 0";
  if (std::isinf(stop_weight_init))
    return "stop_weight_init: must be finite or NaN (the paper's draw)";
  return nullptr;
}

QLearner::QLearner(const LearnerConfig& cfg) noexcept {
  reset(cfg);
}

void QLearner::reset(const LearnerConfig& cfg) noexcept {
  configured_ = cfg.validate() == nullptr;
  cfg_ = configured_ ? cfg : LearnerConfig{};
  rng_.reseed(cfg_.seed);
  // Algorithm 1, line 3: w_i ~ U[-0.5, 0.5], drawn first from the seed's stream.
  for (int i = 0; i < kFeatures; ++i) w_(i) = rng_.uniform() - 0.5;
  if (std::isfinite(cfg_.stop_weight_init)) w_(kFeatures - 1) = cfg_.stop_weight_init;
  point_ = {};
  mode_ = Mode::kTrain;
  diverged_ = false;
}

void QLearner::begin_episode(int n_episode) noexcept {
  point_ = {n_episode, 0};
}

double QLearner::epsilon() const noexcept {
  return mode_ == Mode::kGreedyTest ? 0.0 : cfg_.epsilon.at(point_);
}

double QLearner::alpha() const noexcept {
  return mode_ == Mode::kGreedyTest ? 0.0 : cfg_.learning_rate.at(point_);
}

double QLearner::q(const State& s, int a) const noexcept {
  return dot_in_order(w_, features(s, a, cfg_.features));
}

double QLearner::max_q(const State& s, int* argmax, const MoveMask& mask) const noexcept {
  const BestAction best = best_action(w_, state_features(s, cfg_.features), mask);
  if (argmax != nullptr) *argmax = best.action;
  return best.q;
}

int QLearner::greedy(const State& s) const noexcept {
  int best = kStillAction;
  max_q(s, &best);
  return best;
}

Decision QLearner::select(const State& s, const MoveMask& mask) noexcept {
  const StateFeatures sf = state_features(s, cfg_.features);
  const BestAction best = best_action(w_, sf, mask);
  Decision d;
  d.greedy_action = best.action;
  d.max_q = best.q;
  d.epsilon = epsilon();
  d.action = d.greedy_action;
  // Two draws per decision whatever the outcome, so that the stream (and thus a
  // run) does not depend on how often exploration happened before.
  const double u = rng_.uniform();
  const int random_action = rng_.below(kActions);
  if (mode_ == Mode::kTrain && u < d.epsilon) {
    const int m1 = random_action / kMoves, m2 = random_action % kMoves;
    d.action = action_index(mask.allows(0, m1) ? m1 : 0, mask.allows(1, m2) ? m2 : 0);
    d.explored = true;
  }
  d.q = d.explored ? dot_in_order(w_, features(sf, d.action)) : d.max_q;
  return d;
}

StepResult QLearner::update(const State& s, int a, double r, const State& s_next,
                            bool observation_valid, const MoveMask& next_mask) noexcept {
  StepResult out;
  out.epsilon = epsilon();
  out.reward = r;
  const StateFeatures sf = state_features(s, cfg_.features);
  const FeatureVector f = features(sf, a);
  out.q = dot_in_order(w_, f);
  out.max_q_next = max_q(s_next, nullptr, next_mask);
  out.td_error = r + cfg_.gamma * out.max_q_next - out.q;
  const bool finite = std::isfinite(out.td_error) && std::isfinite(r);
  const bool action_ok = a >= 0 && a < kActions;
  if (mode_ == Mode::kTrain && observation_valid && action_ok && finite && !diverged_) {
    out.alpha = alpha();
    if (cfg_.normalized_step) {
      const double f2 = dot_in_order(f, f);
      if (f2 > 1.0) out.alpha /= f2;
    }
    w_ += (out.alpha * out.td_error) * f;
    out.updated = true;
    const double w_max = w_.cwiseAbs().maxCoeff();
    diverged_ =
        !std::isfinite(w_max) || (cfg_.divergence_limit > 0.0 && w_max > cfg_.divergence_limit);
  }
  out.diverged = diverged_;
  ++point_.n_action;
  return out;
}

StepResult QLearner::learn(const Transition& t) noexcept {
  return update(t.s, t.action, t.reward, t.s_next, t.valid, t.next_mask);
}

}  // namespace tissueq::learning

namespace tissueq::learning {

LearnerState QLearner::snapshot() const noexcept {
  LearnerState st;
  for (int i = 0; i < kFeatures; ++i) st.w[static_cast<std::size_t>(i)] = w_(i);
  st.rng = rng_.state();
  st.point = point_;
  st.diverged = diverged_;
  return st;
}

void QLearner::restore(const LearnerState& st) noexcept {
  for (int i = 0; i < kFeatures; ++i) w_(i) = st.w[static_cast<std::size_t>(i)];
  rng_.set_state(st.rng);
  point_ = st.point;
  diverged_ = st.diverged;
}

}  // namespace tissueq::learning
