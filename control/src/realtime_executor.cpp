#include "tissueq/control/realtime_executor.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "tissueq/rt/clock.hpp"

namespace tissueq::control {

namespace {

constexpr std::size_t kPrefaultStackBytes = 256 * 1024;

// Touch the stack the loop will use so that no page fault happens in the loop.
__attribute__((noinline)) void prefault_stack() noexcept {
  volatile unsigned char buf[kPrefaultStackBytes];
  for (std::size_t i = 0; i < sizeof(buf); i += 4096) buf[i] = 0;
}

}  // namespace

rt::Status RealtimeExecutor::run(rt::CycleTask& task, RealtimeResult& out) noexcept {
  if (cfg_.period_ns <= 0 || cfg_.priority < 0 || cfg_.priority > 99 || cfg_.phase_ns < -1 ||
      cfg_.phase_ns >= cfg_.period_ns) {
    return rt::Status::error(rt::Reason::kInvalidArgument);
  }
  out = RealtimeResult{};
  task_ = &task;
  out_ = &out;
  stop_.store(false, std::memory_order_relaxed);

  if (cfg_.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      out.grants.memory_locked = true;
    } else {
      out.grants.mlock_errno = errno;
    }
  }

  // The PM QoS request lasts as long as the file stays open.
  int dma_fd = -1;
  if (cfg_.cpu_dma_latency_us >= 0) {
    dma_fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    if (dma_fd >= 0) {
      const std::int32_t v = cfg_.cpu_dma_latency_us;
      out.grants.dma_latency_held = write(dma_fd, &v, sizeof(v)) == sizeof(v);
    }
  }

  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, 2 * kPrefaultStackBytes + 256 * 1024);
  if (cfg_.priority > 0) {
    // Ask for SCHED_FIFO at creation; if refused, start as SCHED_OTHER.
    sched_param sp{};
    sp.sched_priority = cfg_.priority;
    pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
    pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
    pthread_attr_setschedparam(&attr, &sp);
  }
  pthread_t th{};
  int rc = pthread_create(&th, &attr, &RealtimeExecutor::thread_main, this);
  if (rc == EPERM && cfg_.priority > 0) {
    out.grants.fifo_errno = EPERM;
    pthread_attr_setinheritsched(&attr, PTHREAD_INHERIT_SCHED);
    rc = pthread_create(&th, &attr, &RealtimeExecutor::thread_main, this);
  }
  pthread_attr_destroy(&attr);
  if (rc == 0) pthread_join(th, nullptr);
  if (dma_fd >= 0) close(dma_fd);
  if (out.grants.memory_locked) munlockall();
  return rc == 0 ? out.status : rt::Status::error(rt::Reason::kIoError);
}

void* RealtimeExecutor::thread_main(void* self) noexcept {
  static_cast<RealtimeExecutor*>(self)->loop();
  return nullptr;
}

void RealtimeExecutor::loop() noexcept {
  RealtimeResult& out = *out_;
  pthread_setname_np(pthread_self(), "tq-rt");
  // Read the policy the thread really runs with (the creator must not write
  // the grants while this thread reads them).
  int policy = SCHED_OTHER;
  sched_param sp{};
  if (cfg_.priority > 0 && pthread_getschedparam(pthread_self(), &policy, &sp) == 0) {
    out.grants.fifo = policy == SCHED_FIFO && sp.sched_priority == cfg_.priority;
  }
  if (cfg_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cfg_.cpu, &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc == 0) {
      out.grants.affinity = true;
    } else {
      out.grants.affinity_errno = rc;
    }
  }
  if (cfg_.require_realtime && !out.grants.all_requested_granted(cfg_)) {
    out.status = rt::Status::error(rt::Reason::kPermission);
    return;
  }
  prefault_stack();

  RealtimeStats& st = out.stats;
  const std::int64_t period = cfg_.period_ns;
  // Start on a period boundary (plus the phase) two periods ahead: room for
  // the first sleep.
  const std::int64_t phase = cfg_.phase();
  std::int64_t next = ((rt::MonotonicClock::read_ns() - phase) / period + 2) * period + phase;
  rt::ThreadUsage usage;
  if (cfg_.trace != nullptr) (void)rt::read_thread_usage(usage);
  while (!stop_.load(std::memory_order_relaxed) &&
         (cfg_.max_cycles == 0 || st.cycles < cfg_.max_cycles)) {
    (void)rt::MonotonicClock::wait_until(next);  // a failed sleep: the cycle runs late, measured
    const std::int64_t woke = rt::MonotonicClock::read_ns();
    st.wakeup.record(woke - next);
    const rt::CycleContext ctx{next, period, st.cycles};
    std::int64_t done = 0;
    rt::CycleOutcome outcome;
    if (cfg_.trace == nullptr) {
      outcome = task_->cycle(ctx);
      done = rt::MonotonicClock::read_ns();
    } else {
      outcome = traced_cycle(ctx, woke, usage, done);
    }
    st.compute.record(done - woke);
    ++st.cycles;
    if (outcome != rt::CycleOutcome::kContinue) {
      out.outcome = outcome;
      break;
    }
    next += period;
    if (done >= next) {
      // Overrun: this cycle ran into the next period. Skip every period whose
      // start has passed; never run cycles back to back to catch up.
      ++st.overruns;
      const std::int64_t behind = (done - next) / period + 1;
      st.skipped_periods += static_cast<std::uint64_t>(behind);
      next += behind * period;
    }
  }
}

rt::CycleOutcome RealtimeExecutor::traced_cycle(const rt::CycleContext& ctx, std::int64_t woke,
                                                rt::ThreadUsage& last,
                                                std::int64_t& done) noexcept {
  rt::CycleTraceRecord rec;
  rec.index = ctx.index;
  rec.start_ns = ctx.now_ns;
  rec.woke_ns = woke;
  rt::ThreadUsage at_wake;
  (void)rt::read_thread_usage(at_wake);
  const std::int64_t read = rt::MonotonicClock::read_ns();
  rec.usage_ns = read - woke;
  const rt::CycleOutcome outcome = task_->cycle(ctx);
  done = rt::MonotonicClock::read_ns();
  rec.task_ns = done;
  rt::ThreadUsage at_end;
  (void)rt::read_thread_usage(at_end);
  rec.sleep = at_wake - last;
  rec.work = at_end - at_wake;
  last = at_end;
  cfg_.trace->offer(rec);
  return outcome;
}

const char* describe_grants(const RealtimeConfig& cfg, const RealtimeGrants& g, char* buf,
                            int size) noexcept {
  char fifo[96];
  char aff[96];
  char mem[96];
  if (cfg.priority == 0) {
    std::snprintf(fifo, sizeof(fifo), "SCHED_OTHER (not asked)");
  } else if (g.fifo) {
    std::snprintf(fifo, sizeof(fifo), "SCHED_FIFO %d granted", cfg.priority);
  } else if (g.fifo_errno == 0) {
    // No refusal was seen (the thread did not run, or ran without it): never "(Success)".
    std::snprintf(fifo, sizeof(fifo), "SCHED_FIFO %d not in effect", cfg.priority);
  } else {
    std::snprintf(fifo, sizeof(fifo), "SCHED_FIFO %d refused (%s; need CAP_SYS_NICE or rtprio)",
                  cfg.priority, std::strerror(g.fifo_errno));
  }
  if (cfg.cpu < 0) {
    std::snprintf(aff, sizeof(aff), "no CPU pinning");
  } else if (g.affinity) {
    std::snprintf(aff, sizeof(aff), "pinned to CPU %d", cfg.cpu);
  } else {
    std::snprintf(aff, sizeof(aff), "CPU %d pinning refused (%s)", cfg.cpu,
                  std::strerror(g.affinity_errno));
  }
  if (!cfg.lock_memory) {
    std::snprintf(mem, sizeof(mem), "memory not locked (not asked)");
  } else if (g.memory_locked) {
    std::snprintf(mem, sizeof(mem), "memory locked");
  } else {
    std::snprintf(mem, sizeof(mem), "mlockall refused (%s; need CAP_IPC_LOCK or memlock limit)",
                  std::strerror(g.mlock_errno));
  }
  std::snprintf(buf, static_cast<std::size_t>(size), "%s, %s, %s", fifo, aff, mem);
  return buf;
}

}  // namespace tissueq::control
