// Steady-state cycles of both executors must not allocate (DESIGN.md's first
// real-time rule). The guard is armed on the cycle thread from inside the task,
// so the executor's own code between cycles is counted too.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "alloc_guard.hpp"
#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/control/realtime_executor.hpp"
#include "tissueq/rt/latency_histogram.hpp"
#include "tissueq/rt/log_ring.hpp"
#include "tissueq/rt/mailbox.hpp"
#include "tissueq/rt/observation.hpp"

using namespace tissueq;
using rt::CycleContext;
using rt::CycleOutcome;

namespace {

struct Record {
  std::uint64_t cycle;
  double value;
};

// A task that uses what cycle code uses: the mailbox, the ring, a histogram.
struct SteadyTask final : rt::CycleTask {
  std::uint64_t arm_at = 10;
  std::uint64_t end_at = 500;
  std::uint64_t allocations = UINT64_MAX;
  bool leak_on_purpose = false;
  rt::LatestMailbox<rt::Observation> mailbox;
  rt::LogRing<Record, 1024> ring;
  rt::LatencyHistogram hist;
  rt::Observation obs;
  CycleOutcome cycle(const CycleContext& ctx) noexcept override {
    if (ctx.index == arm_at) test::alloc_guard_arm();
    rt::Observation o;
    o.sequence = ctx.index;
    mailbox.publish(o);
    mailbox.take(obs);
    Record rec{ctx.index, static_cast<double>(ctx.now_ns)};
    ring.push(rec);
    if (ring.size() > 512) {
      Record out;
      while (ring.pop(out)) {
      }
    }
    hist.record(ctx.now_ns % 100000);
    if (leak_on_purpose && ctx.index == arm_at + 5) {
      void* volatile p = std::malloc(16);  // volatile: the pair must not be elided
      std::free(p);
    }
    if (ctx.index == end_at) {
      allocations = test::alloc_guard_disarm();
      return CycleOutcome::kFinished;
    }
    return CycleOutcome::kContinue;
  }
};

}  // namespace

TEST(AllocGuard, SeesNewAndMalloc) {
  test::AllocGuard g;
  int* volatile p = new int(3);  // volatile: new/delete pairs may be elided otherwise
  delete p;
  std::string s(100, 'x');  // heap: longer than the small-string buffer
  asm volatile("" : : "g"(s.data()) : "memory");
  EXPECT_GE(g.count(), 2u);
  if (test::alloc_guard_sees_malloc()) {
    const auto before = g.count();
    void* volatile q = std::malloc(10);
    std::free(q);
    EXPECT_EQ(g.count(), before + 1);
    void* a = nullptr;
    ASSERT_EQ(posix_memalign(&a, 64, 256), 0);  // cv::Mat storage comes this way
    std::free(a);
    EXPECT_EQ(g.count(), before + 2);
  }
}

TEST(AllocGuard, CatchesAnAllocationInACycle) {
  if (!test::alloc_guard_sees_malloc()) GTEST_SKIP() << "malloc is owned by the sanitizer";
  rt::SimClock clock;
  control::LockstepExecutor ex(clock, nullptr, 1'000'000);
  auto task = std::make_unique<SteadyTask>();
  task->leak_on_purpose = true;
  ex.run(*task, 1000);
  EXPECT_EQ(task->allocations, 1u);
}

TEST(Allocations, NoneInSteadyStateLockstepCycles) {
  rt::SimClock clock;
  control::LockstepExecutor ex(clock, nullptr, 1'000'000);
  auto task = std::make_unique<SteadyTask>();
  const auto r = ex.run(*task, 1000);
  EXPECT_EQ(r.outcome, CycleOutcome::kFinished);
  EXPECT_EQ(task->allocations, 0u);
}

TEST(Allocations, NoneInSteadyStateRealtimeCycles) {
  control::RealtimeConfig cfg;
  cfg.period_ns = 500'000;
  cfg.priority = 0;
  cfg.lock_memory = false;
  cfg.max_cycles = 1000;
  control::RealtimeExecutor ex(cfg);
  auto task = std::make_unique<SteadyTask>();
  task->end_at = 300;
  control::RealtimeResult r;
  ASSERT_TRUE(ex.run(*task, r).is_ok());
  EXPECT_EQ(r.outcome, CycleOutcome::kFinished);
  EXPECT_EQ(task->allocations, 0u);
}
