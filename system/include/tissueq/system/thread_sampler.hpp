#pragma once
// What else ran while a cycle was late: a non-real-time thread ("tq-sample",
// SCHED_OTHER) that every `interval` reads /proc/self/task/*/stat (which of
// this process's threads are runnable, state R, and on which CPU they last ran)
// and /proc/loadavg (how many tasks the whole machine has runnable), into a
// ring of samples preallocated at start(). attribute() then lists, for each of
// the slowest cycles of an rt::CycleTrace, the samples taken while it was due
// (`tissueq bench loop --trace N`, docs/timing.md). Reading /proc is
// off the cycle: the cycle thread never waits for the sampler. Not real-time:
// start() allocates; the sampler's own reads are load on the machine (it is
// only started in trace mode).
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "tissueq/rt/cycle_trace.hpp"

namespace tissueq::system {

struct ThreadSample {
  static constexpr int kMaxRunnable = 8;
  std::int64_t t_ns = 0;     // CLOCK_MONOTONIC when the sample was read
  int machine_runnable = 0;  // /proc/loadavg's running tasks (all processes, the sampler too)
  int runnable = 0;          // of this process's threads (the sampler not counted)
  std::array<std::int16_t, kMaxRunnable> slot{};  // index into ThreadSampler::names()
  std::array<std::int16_t, kMaxRunnable> cpu{};   // the CPU each last ran on
};

// One slow cycle with what was runnable while it was due.
struct SlowCycle {
  rt::CycleTraceRecord cycle;
  int samples = 0;                    // samples taken in [start - period, task end]
  int max_machine_runnable = 0;       // the most tasks runnable on the machine in them
  std::vector<std::string> runnable;  // "name/tid@cpu" of this process's runnable threads
};

class ThreadSampler {
 public:
  // `capacity` samples are kept (the newest; older ones are overwritten).
  explicit ThreadSampler(std::int64_t interval_ns = 1'000'000, std::size_t capacity = 65536);
  ~ThreadSampler();  // stops
  ThreadSampler(const ThreadSampler&) = delete;
  ThreadSampler& operator=(const ThreadSampler&) = delete;

  void start();  // starts "tq-sample"; throws std::runtime_error if /proc cannot be read
  void stop();   // joins; idempotent

  // After stop(): the samples in time order, and the thread names by slot.
  std::vector<ThreadSample> samples() const;
  const std::vector<std::string>& names() const noexcept { return names_; }
  std::uint64_t taken() const noexcept { return taken_; }
  // Mean time one sample took to read, ns (the sampler's own cost).
  double mean_sample_ns() const noexcept;

  // The slowest cycles of `trace`, slowest first, each with the samples taken
  // while it was due. Call after stop().
  std::vector<SlowCycle> attribute(const rt::CycleTrace& trace, std::int64_t period_ns) const;

 private:
  void run();
  void take(ThreadSample& s);
  int slot_of(int tid, const char* name);

  std::int64_t interval_ns_;
  std::vector<ThreadSample> ring_;
  std::vector<std::string> names_;  // "name/tid", by slot (sampler thread only while running)
  std::vector<int> tids_;
  int self_tid_ = 0;
  std::uint64_t taken_ = 0;
  std::int64_t busy_ns_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace tissueq::system
