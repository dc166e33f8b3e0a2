// system::Background (the sim run's threads for `bench loop --background`),
// system::ThreadSampler and the latency figures of the rounds.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "alloc_guard.hpp"
#include "tissueq/control/realtime_executor.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/system/background.hpp"
#include "tissueq/system/latency_figures.hpp"
#include "tissueq/system/run_config.hpp"
#include "tissueq/system/thread_sampler.hpp"

using namespace tissueq;
using system::BackgroundKind;

namespace {

const std::string kConfig = std::string(TISSUEQ_SOURCE_DIR) + "/configs/sim-c1.yaml";

}  // namespace

TEST(BackgroundKind, NamesRoundTrip) {
  for (BackgroundKind k :
       {BackgroundKind::kNone, BackgroundKind::kSim, BackgroundKind::kVision, BackgroundKind::kAll})
    EXPECT_EQ(system::background_from_string(system::to_string(k)), k);
  EXPECT_FALSE(system::background_from_string("bogus").has_value());
  EXPECT_FALSE(system::background_from_string("").has_value());
  EXPECT_FALSE(system::background_from_string("ALL").has_value());
}

TEST(Background, NoneBuildsAndRunsNothing) {
  system::BackgroundOptions o;
  o.kind = BackgroundKind::kNone;
  system::Background bg(system::RunConfig{}, o);
  bg.start();
  bg.cycle_io(0);
  bg.stop();
  EXPECT_EQ(bg.throughput().plant_steps, 0u);
  EXPECT_EQ(bg.throughput().frames, 0u);
}

TEST(Background, RefusesARunThatIsNotSimulated) {
  system::RunConfig c = system::load_run_config(kConfig);
  c.arm.backend = system::ArmBackend::kCan;
  system::BackgroundOptions o;
  o.kind = BackgroundKind::kSim;
  EXPECT_THROW(system::Background(c, o), std::runtime_error);
  o.frames_per_cycle = 65;
  EXPECT_THROW(system::Background(system::load_run_config(kConfig), o), std::runtime_error);
}

TEST(Background, SimStepsThePlantAndCycleIoDoesNotAllocate) {
  system::BackgroundOptions o;
  o.kind = BackgroundKind::kSim;
  system::Background bg(system::load_run_config(kConfig), o);
  bg.start();
  for (int i = 0; i < 50; ++i) {
    test::AllocGuard g;
    bg.cycle_io(rt::MonotonicClock::read_ns());
    EXPECT_EQ(g.count(), 0u);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  bg.stop();
  const system::BackgroundThroughput t = bg.throughput();
  EXPECT_GT(t.plant_steps, 0u);
  EXPECT_GT(t.seconds, 0.0);
  EXPECT_EQ(t.frames, 0u);  // sim: no renderer
}

TEST(Background, AllLogsTheCyclesFrames) {
  system::BackgroundOptions o;
  o.kind = BackgroundKind::kAll;
  o.frames_per_cycle = 4;
  o.log_path = testing::TempDir() + "background_all.log";
  system::Background bg(system::load_run_config(kConfig), o);
  bg.start();
  for (int i = 0; i < 20; ++i) {
    test::AllocGuard g;
    bg.cycle_io(rt::MonotonicClock::read_ns());
    EXPECT_EQ(g.count(), 0u);
  }
  bg.stop();
  const system::BackgroundThroughput t = bg.throughput();
  EXPECT_EQ(t.log_written, 80u);
  EXPECT_EQ(t.log_dropped, 0u);
}

TEST(ThreadSampler, AttributesSamplesToTheCyclesWindow) {
  system::ThreadSampler s(1'000'000, 1024);
  const std::int64_t t0 = rt::MonotonicClock::read_ns();
  s.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  s.stop();
  const std::int64_t t1 = rt::MonotonicClock::read_ns();
  ASSERT_GT(s.taken(), 0u);
  rt::CycleTrace trace(2);
  rt::CycleTraceRecord inside;
  inside.start_ns = t0;
  inside.woke_ns = t0;
  inside.task_ns = t1;
  trace.offer(inside);
  rt::CycleTraceRecord before;  // long before the sampler started: no samples
  before.start_ns = t0 - 10'000'000'000;
  before.woke_ns = before.start_ns;
  before.task_ns = before.start_ns + 1;
  trace.offer(before);
  const std::vector<system::SlowCycle> slow = s.attribute(trace, 1'000'000);
  ASSERT_EQ(slow.size(), 2u);
  EXPECT_EQ(slow[0].cycle.task_ns, t1);  // the later-ending first
  EXPECT_EQ(static_cast<std::uint64_t>(slow[0].samples), s.taken());
  EXPECT_GE(slow[0].max_machine_runnable, 1);  // the sampler itself was running
  EXPECT_EQ(slow[1].samples, 0);
}

TEST(Allocations, NoneInTracedRealtimeCycles) {
  struct Task final : rt::CycleTask {
    std::uint64_t allocations = UINT64_MAX;
    rt::CycleOutcome cycle(const rt::CycleContext& ctx) noexcept override {
      if (ctx.index == 10) test::alloc_guard_arm();
      if (ctx.index < 200) return rt::CycleOutcome::kContinue;
      allocations = test::alloc_guard_disarm();
      return rt::CycleOutcome::kFinished;
    }
  } task;
  rt::CycleTrace trace(16);
  control::RealtimeConfig cfg;
  cfg.period_ns = 500'000;
  cfg.priority = 0;
  cfg.lock_memory = false;
  cfg.trace = &trace;
  control::RealtimeExecutor ex(cfg);
  control::RealtimeResult r;
  ASSERT_TRUE(ex.run(task, r).is_ok());
  EXPECT_EQ(task.allocations, 0u);
  EXPECT_EQ(trace.offered(), 201u);
  EXPECT_EQ(trace.size(), 16);
}

TEST(LatencyFigures, MedianOfRoundsAndRatio) {
  const std::vector<system::LatencyFigures> odd = {
      {1, 10, 100, 1000}, {3, 30, 300, 3000}, {2, 20, 200, 2000}};
  const system::LatencyFigures m = system::median_of(odd);
  EXPECT_DOUBLE_EQ(m.p50_us, 2);
  EXPECT_DOUBLE_EQ(m.p99_us, 20);
  EXPECT_DOUBLE_EQ(m.p99_9_us, 200);
  EXPECT_DOUBLE_EQ(m.max_us, 2000);
  const system::LatencyFigures even = system::median_of({{1, 1, 1, 1}, {4, 2, 8, 3}});
  EXPECT_DOUBLE_EQ(even.p50_us, 2.5);
  EXPECT_DOUBLE_EQ(even.max_us, 2);
  EXPECT_DOUBLE_EQ(system::median_of({}).p99_us, 0);
  const system::LatencyFigures r = system::ratio({2, 3, 4, 5}, {1, 2, 0, -1});
  EXPECT_DOUBLE_EQ(r.p50_us, 2);
  EXPECT_DOUBLE_EQ(r.p99_us, 1.5);
  EXPECT_DOUBLE_EQ(r.p99_9_us, 0);  // no ratio to 0
  EXPECT_DOUBLE_EQ(r.max_us, 0);
}

TEST(LatencyFigures, FromAHistogram) {
  rt::LatencyHistogram h;
  EXPECT_DOUBLE_EQ(system::figures_of(h).max_us, 0);
  for (int i = 1; i <= 1000; ++i) h.record(i * 100);  // 0.1 .. 100 us
  const system::LatencyFigures f = system::figures_of(h);
  EXPECT_NEAR(f.p50_us, 50, 50 * 0.02);
  EXPECT_NEAR(f.p99_us, 99, 99 * 0.02);
  EXPECT_DOUBLE_EQ(f.max_us, 100);
}
