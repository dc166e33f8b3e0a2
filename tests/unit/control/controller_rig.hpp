#pragma once
// The controller's test rig: a fake arm and a linear "camera" (pixels an affine
// function of the grasper setpoints), run by the lockstep executor exactly as
// in simulation. Shared by test_controller.cpp (the learner) and
// test_controller_rules.cpp (the baseline rules).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "tissueq/control/controller.hpp"
#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/learning/q_learner.hpp"

namespace tissueq::test {

using control::Controller;
using rt::Observation;

constexpr double kStep = 0.001;
const control::GrasperTargets kStart{{{0.030, 0.048}, {0.066, 0.048}}};

// Follows the setpoints exactly; can be told to fail.
struct FakeArm final : hal::Arm {
  hal::ArmCommand last{};
  int writes = 0;
  int quick_stops = 0;
  double max_jump = 0.0;
  bool fail = false;
  rt::Status write_status = rt::Status::ok();  // what write() returns
  bool skip_next = false;  // the write after an episode reset (the plant was reset)
  rt::Status enable() noexcept override { return rt::Status::ok(); }
  rt::Status disable() noexcept override { return rt::Status::ok(); }
  rt::Status quick_stop() noexcept override {
    ++quick_stops;
    return rt::Status::ok();
  }
  rt::Status read(hal::ArmState& out) noexcept override {
    out.position_m = last.position_m;
    return fail ? rt::Status::fail_safe(rt::Reason::kHeartbeatLost) : rt::Status::ok();
  }
  rt::Status write(const hal::ArmCommand& cmd) noexcept override {
    if (writes > 0 && !skip_next) {
      for (int k = 0; k < 2; ++k) {
        max_jump = std::max(max_jump, std::fabs(cmd.position_m[k].x - last.position_m[k].x));
        max_jump = std::max(max_jump, std::fabs(cmd.position_m[k].y - last.position_m[k].y));
      }
    }
    skip_next = false;
    last = cmd;
    ++writes;
    return write_status;
  }
};

// Pixels = t0 + J * (g - g_start) / step, J a rotated and mirrored coupling.
struct LinearCamera final : control::EpisodeHooks, rt::SimulatedTime {
  FakeArm* arm = nullptr;
  rt::SimClock* clock = nullptr;
  rt::LatestMailbox<Observation>* box = nullptr;
  int episodes_begun = 0;
  bool pending = false;
  bool deliver = true;
  int occlude_every = 0;  // every n-th observation has TTP 2 invalid
  std::uint64_t seq = 0;
  double j[4][4] = {{0, 3.0, 0.8, 0}, {3.0, 0, 0, -0.7}, {0.9, 0, 0, 2.8}, {0, -0.6, 3.1, 0}};
  double t0[4] = {300, 200, 340, 260};

  rt::Status begin_episode(int, control::GrasperTargets& start) noexcept override {
    ++episodes_begun;
    hinted = false;
    start = kStart;
    arm->last.position_m = kStart;
    arm->skip_next = true;
    return rt::Status::ok();
  }
  // motion_target hints: how many, the last, and how many observations were
  // asked for with the arm not (bit for bit) at the last hinted target.
  // (The first frame of an episode follows no move of its own.)
  int motion_targets = 0;
  control::GrasperTargets last_target{};
  bool hinted = false;  // a hint since the episode began
  int off_target = 0;
  void motion_target(const control::GrasperTargets& t) noexcept override {
    ++motion_targets;
    last_target = t;
    hinted = true;
  }
  void request_observation(std::int64_t) noexcept override {
    pending = true;
    if (hinted &&
        std::memcmp(arm->last.position_m.data(), last_target.data(), sizeof(last_target)) != 0)
      ++off_target;
  }
  std::array<double, 4> pixels() const {
    const double g[4] = {(arm->last.position_m[0].x - kStart[0].x) / kStep,
                         (arm->last.position_m[0].y - kStart[0].y) / kStep,
                         (arm->last.position_m[1].x - kStart[1].x) / kStep,
                         (arm->last.position_m[1].y - kStart[1].y) / kStep};
    std::array<double, 4> p{};
    for (int r = 0; r < 4; ++r) {
      p[r] = t0[r];
      for (int c = 0; c < 4; ++c) p[r] += j[r][c] * g[c];
    }
    return p;
  }
  rt::Status advance(std::int64_t) noexcept override {
    if (pending && deliver) {
      pending = false;
      const auto p = pixels();
      Observation o;
      o.sequence = ++seq;
      o.frame_stamp_ns = clock->now_ns();
      for (int k = 0; k < 2; ++k) {
        o.ttp[k] = {p[2 * k], p[2 * k + 1], 50.0, true, rt::TtpInvalid::kNone};
      }
      if (occlude_every > 0 && seq % occlude_every == 0) {
        o.ttp[1].valid = false;
        o.ttp[1].why = rt::TtpInvalid::kTooSmall;
      }
      box->publish(o);
    }
    return rt::Status::ok();
  }
};

struct Rig {
  rt::SimClock clock;
  FakeArm arm;
  rt::LatestMailbox<Observation> box;
  LinearCamera cam;
  learning::QLearner learner;
  Controller::Records records;
  std::unique_ptr<Controller> ctl;
  control::ControllerConfig cfg;

  // `rule`: the decision rule to run (default: the Rig's own Q-learner).
  explicit Rig(std::uint64_t seed, bool train = true, int episodes = 3, int actions = 40,
               learning::DecisionRule* rule = nullptr) {
    learning::LearnerConfig lc;
    lc.seed = seed;
    lc.epsilon.episodes = episodes;
    lc.epsilon.actions_per_episode = actions;
    lc.learning_rate.actions_per_episode = actions;
    learner.reset(lc);
    cam.arm = &arm;
    cam.clock = &clock;
    cam.box = &box;
    cfg.train = train;
    cfg.episodes = episodes;
    cfg.actions_per_episode = actions;
    cfg.test_actions = actions;
    cfg.step_m = kStep;
    cfg.move_s = 0.02;
    cfg.settle_s = 0.01;
    cfg.idp_px = {{{310.0, 215.0}, {330.0, 250.0}}};
    cfg.shaper = control::limits_for_move(kStep, cfg.move_s, 0.001);
    cfg.observation_timeout_ns = 100'000'000;
    ctl = std::make_unique<Controller>(arm, box, rule != nullptr ? *rule : learner, cam, records);
  }
  control::SafetyLimits limits() const { return control::limits_around(kStart, 0.03, 0.03, 0.001); }
  control::LockstepResult run(std::uint64_t max_cycles = 10'000'000) {
    EXPECT_TRUE(ctl->configure(cfg, limits()).is_ok());
    control::LockstepExecutor ex(clock, &cam, 1'000'000);
    return ex.run(*ctl, max_cycles);
  }
  std::vector<control::DecisionRecord> drain() {
    std::vector<control::DecisionRecord> out;
    control::DecisionRecord r;
    while (records.pop(r)) out.push_back(r);
    return out;
  }
};

}  // namespace tissueq::test
