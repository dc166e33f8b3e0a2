#include "tissueq/learning/broyden_servo.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace tissueq::learning {

namespace {
// g1 +x, g1 +y, g2 +x, g2 +y (types.hpp's numbering: 5 * m1 + m2).
constexpr int kProbe[4] = {5 * 1 + 0, 5 * 3 + 0, 5 * 0 + 1, 5 * 0 + 3};
}  // namespace

BroydenServo::BroydenServo(const BroydenConfig& cfg, const Mat4& initial_jacobian) noexcept
    : cfg_(cfg), j0_(initial_jacobian), j_(initial_jacobian) {}

void BroydenServo::reset() noexcept {
  j_ = j0_;
  probe_index_ = 0;
}

int BroydenServo::select(const State& s) noexcept {
  if (probing()) return kProbe[probe_index_++];
  const Vec4 e = s.error();
  if (reward_of_error(e) > cfg_.success_reward) return kStillAction;
  int best = kStillAction;
  double best_cost = e.squaredNorm();
  for (int a = 1; a < kActions; ++a) {
    const double cost = (e - j_ * action_vector(a)).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best = a;
    }
  }
  return best;
}

Vec4 BroydenServo::continuous_step(const State& s) const noexcept {
  const Vec4 e = s.error();
  if (reward_of_error(e) > cfg_.success_reward) return Vec4::Zero();
  const Mat4 h = j_.transpose() * j_ + cfg_.damping * Mat4::Identity();
  Vec4 dq = h.ldlt().solve(j_.transpose() * e);
  const double biggest = dq.cwiseAbs().maxCoeff();
  if (!std::isfinite(biggest)) return Vec4::Zero();
  if (biggest > cfg_.max_step) dq *= cfg_.max_step / biggest;
  return dq;
}

bool BroydenServo::observe(const Vec4& dq, const State& s, const State& s_next) noexcept {
  const double n2 = dq.squaredNorm();
  if (!(n2 > cfg_.min_motion_sq)) return false;
  // dt = t' - t = -(e' - e).
  const Vec4 dt = s.error() - s_next.error();
  const Mat4 next = j_ + (cfg_.beta / n2) * (dt - j_ * dq) * dq.transpose();
  if (!next.allFinite()) return false;
  j_ = next;
  return true;
}

StepResult BroydenServo::learn(const Transition& t) noexcept {
  StepResult r;
  r.reward = t.reward;
  // Only between valid views: an occluded TTP's last known position is no
  // measurement of where the move took it.
  if (t.valid) r.updated = observe(t.dq, t.s, t.s_next);
  return r;
}

Decision BroydenServo::choose(const State& s, const MoveMask&) noexcept {
  Decision d;
  d.action = select(s);
  d.greedy_action = d.action;
  return d;
}

}  // namespace tissueq::learning
