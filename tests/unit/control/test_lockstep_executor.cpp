#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "tissueq/control/lockstep_executor.hpp"

using namespace tissueq;
using rt::CycleContext;
using rt::CycleOutcome;

namespace {

// A plant whose state is a deterministic function of the times it saw.
struct CountingPlant final : rt::SimulatedTime {
  std::int64_t elapsed = 0;
  int fail_at = -1;
  int steps = 0;
  rt::Status advance(std::int64_t dt) noexcept override {
    elapsed += dt;
    if (++steps == fail_at) return rt::Status::fail_safe(rt::Reason::kOutOfRange);
    return rt::Status::ok();
  }
};

struct RecordingTask final : rt::CycleTask {
  std::vector<std::int64_t> times;
  std::uint64_t finish_at = UINT64_MAX;
  CycleOutcome cycle(const CycleContext& ctx) noexcept override {
    times.push_back(ctx.now_ns);
    return ctx.index + 1 == finish_at ? CycleOutcome::kFinished : CycleOutcome::kContinue;
  }
};

}  // namespace

TEST(LockstepExecutor, AdvancesThePlantOnePeriodPerCycle) {
  rt::SimClock clock;
  CountingPlant plant;
  control::LockstepExecutor ex(clock, &plant, 1'000'000);
  RecordingTask task;
  task.times.reserve(100);
  const auto r = ex.run(task, 10);
  EXPECT_EQ(r.cycles, 10u);
  EXPECT_EQ(r.outcome, CycleOutcome::kContinue);
  EXPECT_EQ(plant.elapsed, 10'000'000);
  EXPECT_EQ(clock.now_ns(), 10'000'000);
  ASSERT_EQ(task.times.size(), 10u);
  for (std::size_t i = 0; i < task.times.size(); ++i)
    EXPECT_EQ(task.times[i], 1'000'000 * static_cast<std::int64_t>(i));
}

TEST(LockstepExecutor, StopsWhenTheTaskFinishes) {
  rt::SimClock clock;
  control::LockstepExecutor ex(clock, nullptr, 500);
  RecordingTask task;
  task.finish_at = 7;
  const auto r = ex.run(task, 1000);
  EXPECT_EQ(r.outcome, CycleOutcome::kFinished);
  EXPECT_EQ(r.cycles, 7u);
  // A second run continues the same time line.
  task.finish_at = UINT64_MAX;
  const auto r2 = ex.run(task, 3);
  EXPECT_EQ(r2.cycles, 3u);
  EXPECT_EQ(task.times.back(), 9 * 500);
}

TEST(LockstepExecutor, APlantFailureDeactivates) {
  rt::SimClock clock;
  CountingPlant plant;
  plant.fail_at = 4;
  control::LockstepExecutor ex(clock, &plant, 1000);
  RecordingTask task;
  const auto r = ex.run(task, 100);
  EXPECT_EQ(r.outcome, CycleOutcome::kDeactivate);
  EXPECT_TRUE(r.status.is_fail_safe());
  EXPECT_EQ(r.cycles, 4u);
}

TEST(LockstepExecutor, IsDeterministic) {
  auto once = [] {
    rt::SimClock clock;
    CountingPlant plant;
    control::LockstepExecutor ex(clock, &plant, 1234);
    RecordingTask task;
    ex.run(task, 50);
    return task.times;
  };
  EXPECT_EQ(once(), once());
}
