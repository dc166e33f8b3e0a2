// The controller's episode state machine with the Q-learner on the rig of
// controller_rig.hpp (a fake arm and a linear "camera", lockstep executor).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "alloc_guard.hpp"
#include "controller_rig.hpp"

using namespace tissueq;
using control::Controller;
using rt::CycleOutcome;
using rt::Observation;
using test::kStart;
using test::kStep;
using test::Rig;

TEST(Controller, TrainingRunsEpisodesTimesActionsDecisions) {
  Rig rig(1, true, 3, 40);
  const auto r = rig.run();
  EXPECT_EQ(r.outcome, CycleOutcome::kFinished);
  EXPECT_EQ(rig.cam.episodes_begun, 3);
  const auto rows = rig.drain();
  ASSERT_EQ(rows.size(), 120u) << "one row per action";
  EXPECT_EQ(rig.ctl->summary().decisions, 3u * 41u) << "N+1 observations per episode";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].episode, static_cast<int>(i / 40));
    EXPECT_EQ(rows[i].index, static_cast<int>(i % 40) + 1);
    EXPECT_GE(rows[i].action, 0);
    EXPECT_LT(rows[i].action, 25);
    EXPECT_TRUE(rows[i].updated);
    EXPECT_GT(rows[i].alpha, 0.0);
  }
  // Each decision costs move + settle (30 ms) plus the frame's cycle.
  EXPECT_NEAR(static_cast<double>(r.end_ns) / 1e9, 3 * 41 * 0.031, 0.5);
  EXPECT_EQ(rig.arm.quick_stops, 0);
}

TEST(Controller, HintsEachMovesTargetWhereTheArmThenStands) {
  // One hint per move (120 actions), each the very setpoint the arm holds
  // when the next frame is asked for: a lockstep simulation draws that
  // frame's instruments early at the hinted pose (system::SimSession).
  Rig rig(1, true, 3, 40);
  rig.run();
  EXPECT_EQ(rig.cam.motion_targets, 120);
  EXPECT_EQ(rig.cam.off_target, 0);
}

TEST(Controller, SetpointsNeverJumpMoreThanTheShaperAllows) {
  Rig rig(2, true, 2, 30);
  rig.run();
  const double max_step = control::limits_for_move(kStep, 0.02, 0.001).max_speed_m_s * 0.001;
  EXPECT_LE(rig.arm.max_jump, max_step * (1 + 1e-9));
  EXPECT_GT(rig.arm.max_jump, 0.5 * max_step) << "it moved";
  EXPECT_EQ(rig.ctl->safety().counters().step_limits, 0u)
      << "the shaper stays inside the supervisor";
}

TEST(Controller, OcclusionHaltsUpdatesButNotActions) {
  Rig rig(3, true, 2, 30);
  rig.cam.occlude_every = 4;
  rig.run();
  const auto rows = rig.drain();
  ASSERT_EQ(rows.size(), 60u);
  int occluded = 0;
  for (const auto& row : rows) {
    if (row.occluded) {
      ++occluded;
      EXPECT_FALSE(row.updated) << "no update into an occluded observation";
    }
  }
  EXPECT_GT(occluded, 10);
  EXPECT_GE(rig.ctl->summary().updates_halted, static_cast<std::uint64_t>(occluded));
  EXPECT_EQ(rig.ctl->summary().occluded, static_cast<std::uint64_t>(rig.cam.seq / 4));
}

TEST(Controller, RetreatUndoesTheMoveThatHidATtp) {
  for (bool on : {false, true}) {
    Rig rig(3, true, 2, 30);
    rig.cam.occlude_every = 4;
    rig.cfg.retreat_on_occlusion = on;
    rig.run();
    const auto rows = rig.drain();
    ASSERT_EQ(rows.size(), 60u);
    int retreats = 0, inverse = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      // rows[i].action led to rows[i]'s view; next_action is chosen from it.
      if (!rows[i].occluded || rows[i - 1].occluded || rows[i].next_action < 0 ||
          rows[i].episode != rows[i - 1].episode)
        continue;
      const auto c = learning::action_components(rows[i].action);
      const int undo = learning::action_from_components(-c[0], -c[1], -c[2], -c[3]);
      ++retreats;
      inverse += rows[i].next_action == undo ? 1 : 0;
    }
    ASSERT_GT(retreats, 5);
    if (on) {
      EXPECT_EQ(inverse, retreats) << "every newly hidden view undoes the last move";
      EXPECT_EQ(rig.ctl->summary().retreats, static_cast<std::uint64_t>(retreats));
    } else {
      EXPECT_LT(inverse, retreats) << "off: the learner chooses";
      EXPECT_EQ(rig.ctl->summary().retreats, 0u);
    }
  }
}

TEST(Controller, MaskedMovesNeverAimPastTheStretchCap) {
  // A 2.4-step stretch cap: exploring graspers reach it within a few moves.
  for (bool on : {false, true}) {
    Rig rig(9, true, 2, 60);
    rig.cfg.mask_refused_moves = on;
    auto lim = control::limits_around(kStart, 0.03, 0.0024, 0.001);
    ASSERT_TRUE(rig.ctl->configure(rig.cfg, lim).is_ok());
    control::LockstepExecutor ex(rig.clock, &rig.cam, 1'000'000);
    ASSERT_EQ(ex.run(*rig.ctl, 10'000'000).outcome, CycleOutcome::kFinished);
    const auto clamps = rig.ctl->safety().counters().stretch_clamps;
    if (on) {
      EXPECT_EQ(clamps, 0u) << "no chosen move is pulled back onto the cap";
    } else {
      EXPECT_GT(clamps, 10u) << "without the mask the cap refuses moves";
    }
    // Every grasper position stays within the cap (plus rounding).
    for (const auto& r : rig.drain())
      for (int k = 0; k < 2; ++k)
        EXPECT_LE(std::hypot(r.grasper_m[k].x - kStart[k].x, r.grasper_m[k].y - kStart[k].y),
                  0.0024 + 1e-9);
  }
}

TEST(Controller, TrainedThenGreedyTestReachesTheGoalAndStops) {
  // Train with the paper's budget on the linear camera, then test greedily.
  Rig train(7, true, 10, 200);
  ASSERT_EQ(train.run().outcome, CycleOutcome::kFinished);
  Rig test(7, false, 1, 200);
  test.learner.set_weights(train.learner.weights());
  ASSERT_EQ(test.run().outcome, CycleOutcome::kFinished);
  const auto& s = test.ctl->summary();
  EXPECT_TRUE(s.success) << "final error " << s.final_error_px;
  EXPECT_LT(s.final_error_px, 12.5);
  ASSERT_GE(s.actions_to_success, 0) << "f17 ended the episode";
  const auto rows = test.drain();
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().action, -1) << "the first test row is the initial observation";
  EXPECT_EQ(rows.size(), static_cast<std::size_t>(s.actions_to_success) + 1);
  EXPECT_DOUBLE_EQ(rows.back().error_px, s.final_error_px);
}

TEST(Controller, ArmFailSafeQuickStopsWithinOneCycle) {
  Rig rig(4, true, 2, 20);
  ASSERT_TRUE(rig.ctl->configure(rig.cfg, rig.limits()).is_ok());
  control::LockstepExecutor ex(rig.clock, &rig.cam, 1'000'000);
  ASSERT_EQ(ex.run(*rig.ctl, 100).outcome, CycleOutcome::kContinue);
  rig.arm.fail = true;
  const int writes_before = rig.arm.writes;
  const auto r = ex.run(*rig.ctl, 100);
  EXPECT_EQ(r.outcome, CycleOutcome::kDeactivate);
  EXPECT_EQ(r.cycles, 1u);
  EXPECT_EQ(rig.arm.quick_stops, 1);
  EXPECT_EQ(rig.arm.writes, writes_before) << "no setpoint after the fault";
  EXPECT_EQ(rig.ctl->summary().status.reason, rt::Reason::kHeartbeatLost);
  EXPECT_EQ(rig.ctl->phase(), control::Phase::kFailed);
}

TEST(Controller, NoObservationForTheTimeoutFailsSafe) {
  Rig rig(5, true, 2, 20);
  rig.cam.deliver = false;
  const auto r = rig.run(10'000);
  EXPECT_EQ(r.outcome, CycleOutcome::kDeactivate);
  EXPECT_EQ(rig.ctl->summary().status.reason, rt::Reason::kStale);
  EXPECT_NEAR(static_cast<double>(r.end_ns), 101e6, 2e6) << "timeout 100 ms";
  EXPECT_EQ(rig.arm.quick_stops, 1);
}

TEST(Controller, SameSeedSameRecords) {
  auto once = [](std::uint64_t seed) {
    Rig rig(seed, true, 2, 50);
    rig.run();
    std::vector<std::pair<int, double>> v;
    for (const auto& r : rig.drain()) v.emplace_back(r.action, r.reward);
    return v;
  };
  EXPECT_EQ(once(11), once(11));
  EXPECT_NE(once(11), once(12));
}

TEST(Controller, AWholeRunDoesNotAllocate) {
  Rig rig(6, true, 2, 50);
  ASSERT_TRUE(rig.ctl->configure(rig.cfg, rig.limits()).is_ok());
  control::LockstepExecutor ex(rig.clock, &rig.cam, 1'000'000);
  test::AllocGuard g;
  const auto r = ex.run(*rig.ctl, 10'000'000);
  const auto n = g.count();
  EXPECT_EQ(r.outcome, CycleOutcome::kFinished);
  EXPECT_EQ(n, 0u);
}

TEST(Controller, RejectsBadConfiguration) {
  Rig rig(1);
  auto cfg = rig.cfg;
  cfg.episodes = 0;
  EXPECT_FALSE(rig.ctl->configure(cfg, rig.limits()).is_ok());
  cfg = rig.cfg;
  cfg.step_m = -1;
  EXPECT_FALSE(rig.ctl->configure(cfg, rig.limits()).is_ok());
  auto lim = rig.limits();
  lim.max_step_m = 1e-7;  // tighter than the shaper: every move would be cut
  EXPECT_FALSE(rig.ctl->configure(rig.cfg, lim).is_ok());
}

// What a checkpoint does in the cycle (system::CheckpointTap): the learner's
// fixed-size state into a mailbox.
struct SnapshotObserver final : control::EpisodeObserver {
  struct Snap {
    control::ControllerProgress progress;
    learning::LearnerState learner;
  };
  explicit SnapshotObserver(const learning::QLearner& l) : learner(l) {}
  void episode_ended(const control::ControllerProgress& p) noexcept override {
    box.publish({p, learner.snapshot()});
    ++calls;
    if (p.episode == keep_episode) kept = {p, learner.snapshot()};
  }
  const learning::QLearner& learner;
  rt::LatestMailbox<Snap> box;
  int calls = 0;
  int keep_episode = 1;
  Snap kept;
};

TEST(Controller, EpisodeObserverSeesEveryEpisodeWithoutAllocating) {
  Rig rig(6, true, 3, 30);
  SnapshotObserver obs(rig.learner);
  rig.ctl->set_episode_observer(&obs);
  ASSERT_TRUE(rig.ctl->configure(rig.cfg, rig.limits()).is_ok());
  control::LockstepExecutor ex(rig.clock, &rig.cam, 1'000'000);
  test::AllocGuard g;
  const auto r = ex.run(*rig.ctl, 10'000'000);
  const auto n = g.count();
  EXPECT_EQ(r.outcome, CycleOutcome::kFinished);
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(obs.calls, 3);
  EXPECT_EQ(obs.kept.progress.episode, 1);
  EXPECT_EQ(obs.kept.learner.point.n_episode, 0);
  EXPECT_EQ(obs.kept.learner.point.n_action, 30);
}

TEST(Controller, ResumedFromAnEpisodeSnapshotGoesOnAsTheWholeRun) {
  Rig whole(8, true, 3, 30);
  SnapshotObserver obs(whole.learner);
  whole.ctl->set_episode_observer(&obs);
  whole.run();
  const auto all = whole.drain();

  Rig resumed(8, true, 3, 30);
  ASSERT_TRUE(resumed.ctl->configure(resumed.cfg, resumed.limits()).is_ok());
  ASSERT_TRUE(resumed.ctl->resume(obs.kept.progress).is_ok());
  resumed.learner.restore(obs.kept.learner);
  resumed.clock.set(obs.kept.progress.t_ns + 1'000'000);
  control::LockstepExecutor ex(resumed.clock, &resumed.cam, 1'000'000);
  EXPECT_EQ(ex.run(*resumed.ctl, 10'000'000).outcome, CycleOutcome::kFinished);
  const auto rest = resumed.drain();
  std::vector<control::DecisionRecord> tail;
  for (const auto& r : all)
    if (r.episode >= 1) tail.push_back(r);
  ASSERT_EQ(rest.size(), tail.size());
  ASSERT_FALSE(rest.empty());
  EXPECT_EQ(rest.front().episode, 1);
  for (std::size_t i = 0; i < rest.size(); ++i) {
    EXPECT_EQ(rest[i].t_ns, tail[i].t_ns) << i;
    EXPECT_EQ(rest[i].next_action, tail[i].next_action) << i;
    EXPECT_EQ(rest[i].q, tail[i].q) << i;
  }
  for (int i = 0; i < learning::kFeatures; ++i)
    EXPECT_EQ(resumed.learner.weights()(i), whole.learner.weights()(i));
  EXPECT_EQ(resumed.ctl->summary().decisions, whole.ctl->summary().decisions);
  // Outside the budget, or not training: refused.
  auto bad = obs.kept.progress;
  bad.episode = 3;
  EXPECT_FALSE(resumed.ctl->resume(bad).is_ok());
}
