#pragma once
// Runs a CycleTask on simulated time: each cycle the task runs at the current
// sim time, then the plant advances one servo period. No wall clock, no
// threads: as fast as the machine allows and deterministic for a seed.
#include <cstdint>

#include "tissueq/rt/clock.hpp"
#include "tissueq/rt/cycle.hpp"

namespace tissueq::control {

struct LockstepResult {
  rt::CycleOutcome outcome = rt::CycleOutcome::kContinue;  // kContinue: stopped by max_cycles
  rt::Status status;                                       // fail_safe if the plant failed
  std::uint64_t cycles = 0;
  std::int64_t end_ns = 0;
};

class LockstepExecutor {
 public:
  // period_ns > 0. `clock` is the SimClock the backends read; `plant` may be
  // null for a task without a simulated plant.
  LockstepExecutor(rt::SimClock& clock, rt::SimulatedTime* plant, std::int64_t period_ns) noexcept
      : clock_(clock), plant_(plant), period_ns_(period_ns) {}

  // Runs up to max_cycles cycles, fewer if the task finishes or deactivates or
  // the plant fails. Real-time safe: yes (no allocation; bounded by max_cycles).
  LockstepResult run(rt::CycleTask& task, std::uint64_t max_cycles) noexcept;

  std::int64_t period_ns() const noexcept { return period_ns_; }

 private:
  rt::SimClock& clock_;
  rt::SimulatedTime* plant_;
  std::int64_t period_ns_;
  std::uint64_t index_ = 0;
};

}  // namespace tissueq::control
