#pragma once
// Runs a CycleTask on the wall clock in a dedicated thread named "tq-rt":
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to each period's start,
// SCHED_FIFO, CPU affinity and mlockall when the OS grants them, and per-cycle
// measurements into fixed histograms. On an overrun the schedule skips to the
// next period boundary still ahead instead of bursting to catch up (as
// cactus-rt does).
#include <atomic>
#include <cstdint>

#include "tissueq/rt/cycle.hpp"
#include "tissueq/rt/cycle_trace.hpp"
#include "tissueq/rt/latency_histogram.hpp"
#include "tissueq/rt/status.hpp"

namespace tissueq::control {

struct RealtimeConfig {
  std::int64_t period_ns = 1'000'000;
  int priority = 80;              // SCHED_FIFO priority 1..99; 0 keeps SCHED_OTHER
  int cpu = -1;                   // pin the loop to this CPU; -1: no pinning
  bool lock_memory = true;        // mlockall(MCL_CURRENT | MCL_FUTURE)
  bool require_realtime = false;  // a refused right is an error, not a warning
  std::uint64_t max_cycles = 0;   // 0: until the task ends or stop is requested
  // Hold /dev/cpu_dma_latency at this many microseconds while running (keeps
  // the CPUs out of deep idle states, as cyclictest does); -1 leaves it alone.
  int cpu_dma_latency_us = 0;
  // Period starts are phase + k * period_ns on CLOCK_MONOTONIC, phase =
  // phase_ns (0 <= phase_ns < period_ns) or, for -1, half a period but at most
  // 500 us. The kernel's scheduler tick fires on the multiples of 1/CONFIG_HZ
  // of the same clock (on every CPU at once): with phase 0 a 1 ms loop wakes
  // together with the tick on every 4th cycle at HZ 250 and on every cycle at
  // HZ 1000. The default keeps whole-millisecond periods, and their divisors,
  // off the ticks of HZ 100, 250 and 1000 (docs/timing.md).
  std::int64_t phase_ns = -1;
  // The phase in use: phase_ns, or min(period_ns / 2, 500 us) for -1.
  std::int64_t phase() const noexcept {
    if (phase_ns >= 0) return phase_ns;
    return period_ns / 2 < 500'000 ? period_ns / 2 : 500'000;
  }
  // Not owned; when set, every cycle is offered to it (the N slowest are kept,
  // rt/cycle_trace.hpp): two getrusage calls per cycle, no allocation. Read it
  // after run() returned.
  rt::CycleTrace* trace = nullptr;
};

// What the OS granted. errno values are 0 when granted or not asked for.
struct RealtimeGrants {
  bool fifo = false;
  bool affinity = false;
  bool memory_locked = false;
  bool dma_latency_held = false;
  int fifo_errno = 0;
  int affinity_errno = 0;
  int mlock_errno = 0;
  bool all_requested_granted(const RealtimeConfig& cfg) const noexcept {
    return (cfg.priority == 0 || fifo) && (cfg.cpu < 0 || affinity) &&
           (!cfg.lock_memory || memory_locked);
  }
};

struct RealtimeStats {
  rt::LatencyHistogram wakeup;   // actual wake-up minus the period's start
  rt::LatencyHistogram compute;  // time spent in task.cycle()
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;         // cycles that ended after the next period began
  std::uint64_t skipped_periods = 0;  // periods dropped to get back on schedule
};

struct RealtimeResult {
  rt::Status status;  // error(kPermission) when require_realtime and a right was refused
  rt::CycleOutcome outcome = rt::CycleOutcome::kContinue;  // kContinue: stopped by max_cycles/stop
  RealtimeGrants grants;
  RealtimeStats stats;
};

class RealtimeExecutor {
 public:
  explicit RealtimeExecutor(const RealtimeConfig& cfg) noexcept : cfg_(cfg) {}

  // Starts the "tq-rt" thread, runs the loop and waits for it to end; fills
  // `out`. Not real-time: creates a thread and may lock memory.
  // ok: ran and ended (see out.outcome); error(kPermission): require_realtime and a
  // right was refused (nothing ran); error(kIoError): the thread could not start;
  // error(kInvalidArgument): period_ns <= 0, priority outside 0..99 or phase_ns
  // outside -1..period_ns - 1.
  rt::Status run(rt::CycleTask& task, RealtimeResult& out) noexcept;

  // Asks the loop to stop after the current cycle. Async-signal-safe.
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }

  const RealtimeConfig& config() const noexcept { return cfg_; }

 private:
  static void* thread_main(void* self) noexcept;
  void loop() noexcept;
  // One cycle after the wake-up at `woke`; the trace's counters when tracing.
  rt::CycleOutcome traced_cycle(const rt::CycleContext& ctx, std::int64_t woke,
                                rt::ThreadUsage& last, std::int64_t& done) noexcept;

  RealtimeConfig cfg_;
  rt::CycleTask* task_ = nullptr;
  RealtimeResult* out_ = nullptr;
  std::atomic<bool> stop_{false};
};

// One line for a person: what was granted and what was not, and why.
// Writes into buf (always NUL-terminated) and returns it.
const char* describe_grants(const RealtimeConfig& cfg, const RealtimeGrants& g, char* buf,
                            int size) noexcept;

}  // namespace tissueq::control
