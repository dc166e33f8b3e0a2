#pragma once
// The controller cycle: one noexcept function over preallocated state, run by an
// executor (lockstep in simulation, realtime on a robot). The same task object
// runs under both.
#include <cstdint>

#include "tissueq/rt/status.hpp"

namespace tissueq::rt {

// What one cycle tells its executor (as libfranka's "finished" flag and
// ros2_control's third "deactivate" outcome).
enum class CycleOutcome : std::uint8_t {
  kContinue = 0,    // run the next cycle at the next period
  kFinished = 1,    // the job is done; stop cleanly
  kDeactivate = 2,  // a fail-safe stop was commanded; stop the loop and hold
};

struct CycleContext {
  std::int64_t now_ns = 0;     // the cycle's nominal start (sim time or CLOCK_MONOTONIC)
  std::int64_t period_ns = 0;  // servo period
  std::uint64_t index = 0;     // cycles run so far
};

class CycleTask {
 public:
  virtual ~CycleTask() = default;
  // One servo cycle. Real-time safe: must not allocate, throw, lock or block.
  virtual CycleOutcome cycle(const CycleContext& ctx) noexcept = 0;
};

// Something that advances with simulated time (the sim plant behind hal/sim).
// The lockstep executor calls advance() once per cycle, after the task.
class SimulatedTime {
 public:
  virtual ~SimulatedTime() = default;
  // Advances the simulation by dt_ns. Real-time safe: yes (bounded work).
  // ok, or fail_safe if the simulation became invalid (NaN, blow-up).
  virtual rt::Status advance(std::int64_t dt_ns) noexcept = 0;
};

}  // namespace tissueq::rt
