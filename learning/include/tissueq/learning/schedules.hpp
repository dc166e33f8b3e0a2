#pragma once
// Exploration and step-size schedules of the paper (section II.B).
//
// Both are functions of the schedule point: n_episode in [0, N_episode) and
// n_action in [0, N_action), whose global step is n = N_action * n_episode + n_action.
//
// epsilon (equation 6), exactly:  max(eps_min, 1 - n / (N_episode * N_action)),
// eps_min = 0.1.
//
// Learning rate: the paper's K / (K + n), made cyclical after Smith (2017,
// "Cyclical learning rates for training neural networks") as the paper says it
// did. The decaying form is the upper bound; within each cycle of `cycle_actions`
// steps the rate follows Smith's triangle between low_ratio * upper and upper:
//   upper(n) = gain * K / (K + n)
//   x        = |2 * frac(n / cycle_actions) - 1|          (1 at a cycle's start/end, 0 mid-cycle)
//   alpha(n) = upper(n) * (low_ratio + (1 - low_ratio) * (1 - x))
// cycle_actions = 0 (or low_ratio = 1) is the plain decaying rate. The rate tends
// to 0 as n grows (the envelope), yet rises again in every cycle, which is what
// the paper asks of it: convergence, plus periodic larger steps past saddle
// points and occlusion noise. Defaults and why: docs/learning.md.
#include <cmath>
#include <cstdint>

namespace tissueq::learning {

struct SchedulePoint {
  int n_episode = 0;  // 0 .. N_episode - 1
  int n_action = 0;   // 0 .. N_action - 1, actions taken in this episode
};

struct EpsilonSchedule {
  int episodes = 10;              // N_episode
  int actions_per_episode = 200;  // N_action
  double min_epsilon = 0.1;

  bool valid() const noexcept {
    return episodes > 0 && actions_per_episode > 0 && min_epsilon >= 0.0 && min_epsilon <= 1.0;
  }
  // Real-time safe.
  double at(SchedulePoint p) const noexcept {
    const double n = static_cast<double>(actions_per_episode) * p.n_episode + p.n_action;
    const double total = static_cast<double>(episodes) * actions_per_episode;
    return std::fmax(min_epsilon, 1.0 - n / total);
  }
};

struct LearningRateSchedule {
  int actions_per_episode = 200;  // N_action, for the global step
  double k = 3000.0;              // K
  double gain = 0.7;              // multiplies K / (K + n); 1 = the paper's form
  int cycle_actions = 200;        // Smith's cycle length in actions (0: not cyclical)
  double low_ratio = 0.5;         // lower bound / upper bound within a cycle

  static constexpr LearningRateSchedule paper(double k_paper, int n_action) noexcept {
    return {n_action, k_paper, 1.0, 0, 1.0};
  }
  bool valid() const noexcept {
    return actions_per_episode > 0 && k > 0.0 && gain > 0.0 && gain < 1e6 && cycle_actions >= 0 &&
           low_ratio >= 0.0 && low_ratio <= 1.0;
  }
  // The decaying upper bound at global step n. Real-time safe.
  double upper(double n) const noexcept { return gain * k / (k + n); }
  // Real-time safe.
  double at(SchedulePoint p) const noexcept {
    const double n = static_cast<double>(actions_per_episode) * p.n_episode + p.n_action;
    if (cycle_actions <= 0) return upper(n);
    const double phase = n / cycle_actions - std::floor(n / cycle_actions);
    const double x = std::fabs(2.0 * phase - 1.0);
    return upper(n) * (low_ratio + (1.0 - low_ratio) * (1.0 - x));
  }
};

}  // namespace tissueq::learning
