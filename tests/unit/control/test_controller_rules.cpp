// The Controller running a rule other than the learner (learning::DecisionRule):
// the baselines (random actions, the Broyden servo) and a scripted rule that
// checks what the loop hands a rule, on the rig of controller_rig.hpp.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "alloc_guard.hpp"
#include "controller_rig.hpp"
#include "tissueq/learning/broyden_servo.hpp"
#include "tissueq/learning/random_policy.hpp"
#include "tissueq/learning/reward.hpp"

using namespace tissueq;
using rt::CycleOutcome;
using test::Rig;

namespace {

// The linear camera's map in pixels per action step (controller_rig.hpp).
learning::Mat4 camera_jacobian(const test::LinearCamera& cam) {
  learning::Mat4 j;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) j(r, c) = cam.j[r][c];
  return j;
}

// Chooses a fixed cycle of actions, keeps every call it gets, stops when told.
struct ScriptedRule final : learning::DecisionRule {
  static constexpr int kMax = 64;
  std::array<int, 4> script{6, 8, 11, 0};  // g1 +x g2 +x; g1 +x g2 +y; g1 -x g2 +x; still
  std::array<learning::Transition, kMax> seen{};
  int learned = 0;
  int chosen = 0;
  int stop_after = -1;  // stops() true from this choice on (-1: never)
  std::array<int, 4> episodes{-1, -1, -1, -1};
  int episodes_begun = 0;
  learning::Mode mode = learning::Mode::kTrain;

  void set_mode(learning::Mode m) noexcept override { mode = m; }
  void begin_episode(int n) noexcept override {
    if (episodes_begun < 4) episodes[static_cast<std::size_t>(episodes_begun)] = n;
    ++episodes_begun;
  }
  learning::StepResult learn(const learning::Transition& t) noexcept override {
    if (learned < kMax) seen[static_cast<std::size_t>(learned)] = t;
    ++learned;
    learning::StepResult r;
    r.reward = t.reward;
    r.updated = t.valid;
    return r;
  }
  learning::Decision choose(const learning::State&, const learning::MoveMask&) noexcept override {
    learning::Decision d;
    d.action = script[static_cast<std::size_t>(chosen % 4)];
    ++chosen;
    return d;
  }
  bool stops(const learning::Decision&, double) const noexcept override {
    return stop_after >= 0 && chosen > stop_after;
  }
  double success_reward() const noexcept override { return learning::kPaperSuccessReward; }
};

}  // namespace

TEST(ControllerRules, TheLoopHandsTheRuleEachMoveItsViewsAndDisplacement) {
  ScriptedRule rule;
  Rig rig(1, true, 2, 12, &rule);
  rig.cam.occlude_every = 5;
  ASSERT_EQ(rig.run().outcome, CycleOutcome::kFinished);
  EXPECT_EQ(rule.mode, learning::Mode::kTrain);
  EXPECT_EQ(rule.episodes_begun, 2);
  EXPECT_EQ(rule.episodes[0], 0);
  EXPECT_EQ(rule.episodes[1], 1);
  ASSERT_EQ(rule.learned, 24) << "one transition per move";
  const auto rows = rig.drain();
  ASSERT_EQ(rows.size(), 24u);
  for (int i = 0; i < 24; ++i) {
    const learning::Transition& t = rule.seen[static_cast<std::size_t>(i)];
    const auto& row = rows[static_cast<std::size_t>(i)];
    const int n = i % 12;  // the move's index in its episode
    EXPECT_EQ(t.action, rule.script[static_cast<std::size_t>(n % 4)]);
    EXPECT_EQ(row.action, t.action);
    // No limit in reach: the displacement is the action, in steps.
    EXPECT_NEAR((t.dq - learning::action_vector(t.action)).norm(), 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(t.reward, learning::reward(t.s_next));
    EXPECT_DOUBLE_EQ(t.reward, row.reward);
    if (n > 0) {
      const learning::Transition& before = rule.seen[static_cast<std::size_t>(i - 1)];
      EXPECT_EQ(t.s.t[0], before.s_next.t[0]) << "s is the last move's s'";
      EXPECT_EQ(t.s.t[1], before.s_next.t[1]);
    }
    // An episode's first view (no row in training) is seq 1 or 14: valid.
    const bool prev_occluded = n > 0 && rows[static_cast<std::size_t>(i - 1)].occluded;
    EXPECT_EQ(t.valid, !row.occluded && !prev_occluded) << "move " << i;
  }
  EXPECT_EQ(rig.ctl->summary().actions_to_success, -1) << "training never stops early";
}

TEST(ControllerRules, TheRulesStopRuleEndsATestEpisode) {
  for (bool stop_when_done : {true, false}) {
    ScriptedRule rule;
    rule.stop_after = 7;
    Rig rig(1, false, 1, 30, &rule);
    rig.cfg.stop_when_done = stop_when_done;
    ASSERT_EQ(rig.run().outcome, CycleOutcome::kFinished);
    EXPECT_EQ(rule.mode, learning::Mode::kGreedyTest);
    const auto rows = rig.drain();
    if (stop_when_done) {
      EXPECT_EQ(rig.ctl->summary().actions_to_success, 7);
      ASSERT_EQ(rows.size(), 8u);
      EXPECT_EQ(rows.back().next_action, -1) << "no move after the stop";
    } else {
      EXPECT_EQ(rig.ctl->summary().actions_to_success, -1);
      EXPECT_EQ(rows.size(), 31u);
    }
  }
}

TEST(ControllerRules, BroydenReachesTheGoalAndStopsOnStill) {
  learning::BroydenServo broyden;
  Rig rig(1, false, 1, 200, &broyden);
  ASSERT_EQ(rig.run().outcome, CycleOutcome::kFinished);
  const auto& s = rig.ctl->summary();
  EXPECT_TRUE(s.success) << "final error " << s.final_error_px;
  EXPECT_LT(s.final_error_px, 12.5);
  ASSERT_GE(s.actions_to_success, 4) << "after the four probes";
  const auto rows = rig.drain();
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(s.actions_to_success) + 1);
  EXPECT_EQ(rows.back().next_action, -1);
  // The probes on a linear camera give its Jacobian (from the real moves).
  EXPECT_NEAR((broyden.jacobian() - camera_jacobian(rig.cam)).norm(), 0.0, 1e-6);
}

TEST(ControllerRules, RandomActionsRunTheWholeBudgetInTheirOwnStream) {
  learning::RandomPolicy random(5);
  Rig rig(1, false, 1, 60, &random);
  // Start on the goal: a still draw in the success region does not stop it.
  const double* t0 = rig.cam.t0;  // the TTPs at the start pose
  rig.cfg.idp_px = {{{t0[0], t0[1]}, {t0[2], t0[3]}}};
  ASSERT_EQ(rig.run().outcome, CycleOutcome::kFinished);
  EXPECT_EQ(rig.ctl->summary().actions_to_success, -1);
  const auto rows = rig.drain();
  ASSERT_EQ(rows.size(), 61u);
  learning::RandomPolicy same(5);
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    EXPECT_EQ(rows[i].next_action, same.select()) << i;
    EXPECT_TRUE(rows[i].explored);
  }
  EXPECT_GT(rows.front().reward, learning::kPaperSuccessReward);
}

TEST(ControllerRules, OcclusionHaltsBroydensUpdates) {
  // TTP 2 hidden in every 7th view (its last known place is used): a Jacobian
  // update from such a transition would be wrong by the hidden motion.
  learning::BroydenServo broyden;
  Rig rig(1, false, 1, 60, &broyden);
  rig.cam.occlude_every = 7;
  rig.cfg.stop_when_done = false;
  rig.cfg.idp_px = {{{330.0, 230.0}, {310.0, 240.0}}};
  ASSERT_EQ(rig.run().outcome, CycleOutcome::kFinished);
  const auto rows = rig.drain();
  ASSERT_EQ(rows.size(), 61u);
  int occluded = 0, updated = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].occluded || rows[i - 1].occluded) {
      EXPECT_FALSE(rows[i].updated) << "row " << i;
      occluded += rows[i].occluded ? 1 : 0;
    }
    updated += rows[i].updated ? 1 : 0;
  }
  EXPECT_GE(occluded, 8);
  EXPECT_GE(updated, 4) << "the probes at least";
  EXPECT_NEAR((broyden.jacobian() - camera_jacobian(rig.cam)).norm(), 0.0, 1e-6)
      << "no update learned a hidden TTP's frozen position";
}

TEST(ControllerRules, AWriteFaultDeactivatesWithTheWritesReason) {
  learning::RandomPolicy random(3);
  Rig rig(1, false, 1, 50, &random);
  ASSERT_TRUE(rig.ctl->configure(rig.cfg, rig.limits()).is_ok());
  control::LockstepExecutor ex(rig.clock, &rig.cam, 1'000'000);
  ASSERT_EQ(ex.run(*rig.ctl, 100).outcome, CycleOutcome::kContinue);
  rig.arm.write_status = rt::Status::fail_safe(rt::Reason::kBusOff);
  const auto r = ex.run(*rig.ctl, 100);
  EXPECT_EQ(r.outcome, CycleOutcome::kDeactivate);
  EXPECT_EQ(r.cycles, 1u);
  EXPECT_EQ(rig.arm.quick_stops, 1);
  EXPECT_EQ(rig.ctl->summary().status, rt::Status::fail_safe(rt::Reason::kBusOff));
  EXPECT_EQ(rig.ctl->phase(), control::Phase::kFailed);
}

TEST(ControllerRules, TheWatchdogGuardsABaselineToo) {
  learning::BroydenServo broyden;
  Rig rig(1, false, 1, 20, &broyden);
  rig.cam.deliver = false;
  const auto r = rig.run(10'000);
  EXPECT_EQ(r.outcome, CycleOutcome::kDeactivate);
  EXPECT_EQ(rig.ctl->summary().status, rt::Status::fail_safe(rt::Reason::kStale));
  EXPECT_NEAR(static_cast<double>(r.end_ns), 101e6, 2e6) << "timeout 100 ms";
  EXPECT_EQ(rig.arm.quick_stops, 1);
  EXPECT_EQ(rig.ctl->safety().counters().stale_holds, 1u);
}

TEST(ControllerRules, BaselineRunsDoNotAllocate) {
  learning::BroydenServo broyden;
  learning::RandomPolicy random(8);
  for (learning::DecisionRule* rule : {static_cast<learning::DecisionRule*>(&broyden),
                                       static_cast<learning::DecisionRule*>(&random)}) {
    Rig rig(6, false, 1, 100, rule);
    rig.cfg.stop_when_done = false;
    ASSERT_TRUE(rig.ctl->configure(rig.cfg, rig.limits()).is_ok());
    control::LockstepExecutor ex(rig.clock, &rig.cam, 1'000'000);
    test::AllocGuard g;
    const auto r = ex.run(*rig.ctl, 10'000'000);
    const auto n = g.count();
    EXPECT_EQ(r.outcome, CycleOutcome::kFinished);
    EXPECT_EQ(n, 0u);
  }
}
