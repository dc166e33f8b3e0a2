#include "tissueq/learning/toy_plant.hpp"

#include <cmath>
#include <numbers>

#include "tissueq/learning/reward.hpp"

namespace tissueq::learning {

ToyPlant::ToyPlant(std::uint64_t seed, const ToyPlantConfig& cfg) noexcept : cfg_(cfg) {
  Rng rng(seed);
  rotation_ = rng.uniform(-std::numbers::pi, std::numbers::pi);
  mirrored_ = rng.uniform() < 0.5;
  const double scale = rng.uniform(cfg.min_px_per_step, cfg.max_px_per_step);
  Eigen::Matrix2d c;
  c << std::cos(rotation_), -std::sin(rotation_), std::sin(rotation_), std::cos(rotation_);
  if (mirrored_) c.col(1) *= -1.0;
  c *= scale;
  Mat4 b;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const bool own = (i / 2) == (j / 2);
      const double r = rng.uniform(-1.0, 1.0);
      b(i, j) = own ? (i == j ? 1.0 : 0.0) + cfg.own_jitter * r : cfg.cross_coupling * r;
    }
  Mat4 cc = Mat4::Zero();
  cc.block<2, 2>(0, 0) = c;
  cc.block<2, 2>(2, 2) = c;
  a_ = cc * b;
  t0_ << rng.uniform(200, 280), rng.uniform(200, 280), rng.uniform(360, 440), rng.uniform(200, 280);
  Vec4 goal;
  bool moved = false;
  for (int i = 0; i < 4; ++i) {
    const int span = 2 * cfg.max_goal_steps + 1;
    goal(i) = rng.below(span) - cfg.max_goal_steps;
    moved = moved || goal(i) != 0.0;
  }
  if (!moved) goal(0) = cfg.max_goal_steps;
  for (int i = 0; i < 4; ++i) goal(i) += rng.uniform(-cfg.goal_jitter_steps, cfg.goal_jitter_steps);
  const Vec4 d = t0_ + a_ * goal;
  state_.d[0] = Eigen::Vector2d(d(0), d(1));
  state_.d[1] = Eigen::Vector2d(d(2), d(3));
  noise_.reseed(seed ^ 0x5eedULL);
  reset();
}

void ToyPlant::reset() noexcept {
  g_.setZero();
  observe();
  // An episode starts from a clear view (the paper re-initialises the scene).
  state_ = true_state_;
  valid_ = true;
}

const State& ToyPlant::step(int a) noexcept {
  g_ += action_vector(a);
  observe();
  return state_;
}

void ToyPlant::observe() noexcept {
  Vec4 t = t0_ + a_ * g_;
  true_state_.d = state_.d;
  true_state_.t[0] = Eigen::Vector2d(t(0), t(1));
  true_state_.t[1] = Eigen::Vector2d(t(2), t(3));
  if (cfg_.pixel_noise > 0.0)
    for (int i = 0; i < 4; ++i) t(i) += noise_.uniform(-cfg_.pixel_noise, cfg_.pixel_noise);
  valid_ = !(cfg_.occlusion_rate > 0.0 && noise_.uniform() < cfg_.occlusion_rate);
  if (!valid_) {  // a lost tracker that reports its TTP at the image origin
    t(0) = 0.0;
    t(1) = 0.0;
  }
  state_.t[0] = Eigen::Vector2d(t(0), t(1));
  state_.t[1] = Eigen::Vector2d(t(2), t(3));
}

ToyTrial run_toy_trial(const LearnerConfig& cfg, std::uint64_t plant_seed,
                       const ToyPlantConfig& plant_cfg, bool honour_validity) noexcept {
  ToyPlant plant(plant_seed, plant_cfg);
  QLearner learner(cfg);
  ToyTrial out;
  const int n_episodes = learner.config().epsilon.episodes;
  const int n_actions = learner.config().epsilon.actions_per_episode;
  const double success = learner.config().features.success_reward;
  for (int ep = 0; ep < n_episodes && !out.diverged; ++ep) {
    plant.reset();
    learner.begin_episode(ep);
    State last_valid = plant.state();
    bool s_valid = true;
    for (int i = 0; i < n_actions; ++i) {
      // With halting, act on the newest valid view; without, on whatever came.
      const State s = (s_valid || !honour_validity) ? plant.state() : last_valid;
      const Decision d = learner.select(s);
      const State& s_next = plant.step(d.action);
      const bool next_valid = plant.observation_valid();
      const bool learn = !honour_validity || (s_valid && next_valid);
      const StepResult r = learner.update(s, d.action, reward(s_next), s_next, learn);
      if (next_valid) last_valid = s_next;
      s_valid = next_valid;
      if (r.diverged) {
        out.diverged = true;
        break;
      }
    }
  }
  learner.set_mode(Mode::kGreedyTest);
  plant.reset();
  out.best_error_px = plant.true_state().error().norm();
  State last_valid = plant.state();
  for (int i = 0; i < n_actions; ++i) {
    plant.step(learner.greedy(last_valid));
    if (plant.observation_valid()) last_valid = plant.state();
    const State& truth = plant.true_state();
    const double err = truth.error().norm();
    if (err < out.best_error_px) out.best_error_px = err;
    if (out.test_actions_to_success < 0 && reward(truth) > success)
      out.test_actions_to_success = i + 1;
  }
  out.final_error_px = plant.true_state().error().norm();
  out.success = reward(plant.true_state()) > success && !out.diverged;
  out.weights = learner.weights();
  return out;
}

}  // namespace tissueq::learning
