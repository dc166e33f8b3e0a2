#include <gtest/gtest.h>
#include <pthread.h>

#include <cstring>
#include <ctime>

#include "tissueq/control/realtime_executor.hpp"

using namespace tissueq;
using control::RealtimeConfig;
using control::RealtimeExecutor;
using control::RealtimeResult;
using rt::CycleContext;
using rt::CycleOutcome;

namespace {

std::int64_t mono() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
}

struct Task final : rt::CycleTask {
  std::uint64_t finish_at = UINT64_MAX;
  std::int64_t busy_ns_at = -1;  // on this cycle index, spin this long
  std::int64_t busy_ns = 0;
  std::int64_t last_now = -1;
  bool strictly_increasing = true;
  bool period_aligned = true;
  std::int64_t phase_ns = 0;  // the phase the executor was configured with
  char name[32] = {};
  CycleOutcome cycle(const CycleContext& ctx) noexcept override {
    if (ctx.index == 0) pthread_getname_np(pthread_self(), name, sizeof(name));
    strictly_increasing &= ctx.now_ns > last_now;
    period_aligned &= ((ctx.now_ns - phase_ns) % ctx.period_ns) == 0;
    last_now = ctx.now_ns;
    if (static_cast<std::int64_t>(ctx.index) == busy_ns_at) {
      const std::int64_t until = mono() + busy_ns;
      while (mono() < until) {
      }
    }
    return ctx.index + 1 == finish_at ? CycleOutcome::kFinished : CycleOutcome::kContinue;
  }
};

RealtimeConfig quiet_config() {
  RealtimeConfig c;
  c.period_ns = 1'000'000;
  c.priority = 0;  // tests must not need real-time rights
  c.lock_memory = false;
  c.cpu_dma_latency_us = -1;
  return c;
}

}  // namespace

TEST(RealtimeExecutor, RunsTheRequestedCyclesInANamedThread) {
  auto cfg = quiet_config();
  cfg.max_cycles = 50;
  RealtimeExecutor ex(cfg);
  Task task;
  task.phase_ns = 500'000;  // the default at 1 ms: half a period, off the kernel's tick
  RealtimeResult r;
  const auto t0 = mono();
  ASSERT_TRUE(ex.run(task, r).is_ok());
  const auto took = mono() - t0;
  EXPECT_EQ(r.stats.cycles, 50u);
  EXPECT_EQ(r.stats.wakeup.count(), 50u);
  EXPECT_EQ(r.stats.compute.count(), 50u);
  EXPECT_STREQ(task.name, "tq-rt");
  EXPECT_TRUE(task.strictly_increasing);
  EXPECT_TRUE(task.period_aligned);
  // 50 periods of 1 ms cannot take less than 49 ms on any machine.
  EXPECT_GE(took, 49'000'000);
}

TEST(RealtimeExecutor, FinishedEndsTheLoop) {
  auto cfg = quiet_config();
  cfg.max_cycles = 1000;
  RealtimeExecutor ex(cfg);
  Task task;
  task.finish_at = 5;
  RealtimeResult r;
  ASSERT_TRUE(ex.run(task, r).is_ok());
  EXPECT_EQ(r.outcome, CycleOutcome::kFinished);
  EXPECT_EQ(r.stats.cycles, 5u);
}

TEST(RealtimeExecutor, AnOverrunSkipsPeriodsInsteadOfBursting) {
  auto cfg = quiet_config();
  cfg.max_cycles = 20;
  cfg.phase_ns = 123'456;
  RealtimeExecutor ex(cfg);
  Task task;
  task.phase_ns = 123'456;
  task.busy_ns_at = 3;
  task.busy_ns = 3'500'000;  // 3.5 periods
  RealtimeResult r;
  ASSERT_TRUE(ex.run(task, r).is_ok());
  EXPECT_GE(r.stats.overruns, 1u);
  EXPECT_GE(r.stats.skipped_periods, 3u);
  // No burst: every cycle still started on its own, later period.
  EXPECT_TRUE(task.strictly_increasing);
  EXPECT_TRUE(task.period_aligned);
}

TEST(RealtimeExecutor, StopRequestEndsTheLoop) {
  auto cfg = quiet_config();
  RealtimeExecutor ex(cfg);
  struct Stopper final : rt::CycleTask {
    RealtimeExecutor* ex = nullptr;
    CycleOutcome cycle(const CycleContext& ctx) noexcept override {
      if (ctx.index == 9) ex->request_stop();
      return CycleOutcome::kContinue;
    }
  } task;
  task.ex = &ex;
  RealtimeResult r;
  ASSERT_TRUE(ex.run(task, r).is_ok());
  EXPECT_EQ(r.stats.cycles, 10u);
}

TEST(RealtimeExecutor, RejectsBadConfiguration) {
  auto cfg = quiet_config();
  cfg.period_ns = 0;
  Task task;
  RealtimeResult r;
  EXPECT_EQ(RealtimeExecutor(cfg).run(task, r).reason, rt::Reason::kInvalidArgument);
  cfg = quiet_config();
  cfg.priority = 120;
  EXPECT_EQ(RealtimeExecutor(cfg).run(task, r).reason, rt::Reason::kInvalidArgument);
}

TEST(RealtimeExecutor, ReportsWhatWasGrantedAndHonoursRequireRealtime) {
  auto cfg = quiet_config();
  cfg.priority = 50;
  cfg.lock_memory = true;
  cfg.cpu = 0;
  cfg.max_cycles = 3;
  Task task;
  RealtimeResult r;
  const auto st = RealtimeExecutor(cfg).run(task, r);
  ASSERT_TRUE(st.is_ok());
  char buf[512];
  const char* line = control::describe_grants(cfg, r.grants, buf, sizeof(buf));
  EXPECT_NE(std::strstr(line, "SCHED_FIFO 50"), nullptr) << line;
  EXPECT_NE(std::strstr(line, r.grants.memory_locked ? "memory locked" : "mlockall refused"),
            nullptr);
  // Either every right was granted, or require_realtime turns the refusal into
  // an error before any cycle runs.
  cfg.require_realtime = true;
  Task task2;
  RealtimeResult r2;
  const auto st2 = RealtimeExecutor(cfg).run(task2, r2);
  if (r2.grants.all_requested_granted(cfg)) {
    EXPECT_TRUE(st2.is_ok());
    EXPECT_EQ(r2.stats.cycles, 3u);
  } else {
    EXPECT_EQ(st2.reason, rt::Reason::kPermission);
    EXPECT_EQ(r2.stats.cycles, 0u);
  }
}

TEST(RealtimeExecutor, PhaseZeroIsOnTheClocksMultiplesAndOutOfRangeIsRefused) {
  auto cfg = quiet_config();
  cfg.max_cycles = 10;
  cfg.phase_ns = 0;
  RealtimeExecutor ex(cfg);
  Task task;
  RealtimeResult r;
  ASSERT_TRUE(ex.run(task, r).is_ok());
  EXPECT_TRUE(task.period_aligned);
  EXPECT_EQ(cfg.phase(), 0);
  cfg.phase_ns = -1;
  EXPECT_EQ(cfg.phase(), 500'000);  // 1 ms: half a period
  cfg.period_ns = 500'000;
  EXPECT_EQ(cfg.phase(), 250'000);
  cfg.period_ns = 2'000'000;
  EXPECT_EQ(cfg.phase(), 500'000);  // not 1 ms: that is on every tick at HZ 1000
  cfg.period_ns = 1'000'000;
  for (std::int64_t bad : {std::int64_t{-2}, std::int64_t{1'000'000}}) {
    cfg.phase_ns = bad;
    RealtimeExecutor refused(cfg);
    EXPECT_EQ(refused.run(task, r), rt::Status::error(rt::Reason::kInvalidArgument)) << bad;
  }
}
