#pragma once
// Time for the cycle: the wall clock (CLOCK_MONOTONIC) on a robot, simulated
// time in lockstep simulation. Both calls are real-time safe.
#include <cstdint>
#include <ctime>

#include "tissueq/rt/status.hpp"

namespace tissueq::rt {

class Clock {
 public:
  virtual ~Clock() = default;
  // Nanoseconds on a monotonic time line. Real-time safe: yes.
  virtual std::int64_t now_ns() const noexcept = 0;
  // Returns once now_ns() >= t_ns. ok: reached (or t_ns already past).
  // error(kIoError): the sleep failed (interrupted and could not resume).
  // Real-time safe: yes (blocks only until t_ns).
  virtual Status sleep_until(std::int64_t t_ns) noexcept = 0;
};

// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME). The static read_ns()
// and wait_until() are the same calls without a virtual dispatch, for a timing
// path that knows its clock (the realtime executor); the Clock methods call them.
class MonotonicClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override { return read_ns(); }
  Status sleep_until(std::int64_t t_ns) noexcept override { return wait_until(t_ns); }

  // CLOCK_MONOTONIC in nanoseconds. Real-time safe: yes. Inline: the
  // executor's wake-up and compute stamps are one clock_gettime, no call.
  static std::int64_t read_ns() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  }
  // clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to t_ns, resuming after up to
  // 16 EINTRs. ok: reached (or already past); error(kIoError): the sleep failed
  // or was interrupted 16 times. Real-time safe: yes (blocks only until t_ns).
  static Status wait_until(std::int64_t t_ns) noexcept;
};

// Simulated time: advanced by the lockstep executor; sleep_until jumps to t.
class SimClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override { return now_; }
  Status sleep_until(std::int64_t t_ns) noexcept override {
    if (t_ns > now_) now_ = t_ns;
    return Status::ok();
  }
  void advance(std::int64_t dt_ns) noexcept { now_ += dt_ns; }
  void set(std::int64_t t_ns) noexcept { now_ = t_ns; }

 private:
  std::int64_t now_ = 0;
};

}  // namespace tissueq::rt
