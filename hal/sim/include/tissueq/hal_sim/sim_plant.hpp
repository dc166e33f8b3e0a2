#pragma once
// The simulated plant behind the sim backend: one mass-spring tissue advanced
// by the executor's simulated time.
//
// Threads: the plant, its SimArm and its SimCamera share the tissue state
// without locks. Under the lockstep executor everything runs on one thread.
// Under the realtime executor, call SimCamera::grab() only from the thread
// that runs the cycle (or serialise it with the cycle yourself).
#include <cstdint>

#include "tissueq/rt/cycle.hpp"
#include "tissueq/rt/status.hpp"
#include "tissueq/sim/scene.hpp"
#include "tissueq/sim/tissue.hpp"

namespace tissueq::hal_sim {

class SimPlant final : public rt::SimulatedTime {
 public:
  // Builds the tissue of a validated scene (allocates; not real-time).
  explicit SimPlant(const sim::Scene& scene);

  // Advances by dt_ns: as many fixed plant steps as fit, the remainder carried
  // to the next call (so any executor period works; a 1 ms period with the
  // default 1 ms step is exactly one step). Real-time safe: yes, bounded by
  // dt_ns / step. ok, or fail_safe(kOutOfRange) once the state is not finite
  // (latched until reset()). error(kInvalidArgument) for dt_ns < 0.
  rt::Status advance(std::int64_t dt_ns) noexcept override;

  // Back to the rest configuration (start of an episode). Real-time safe: yes.
  void reset() noexcept;

  const sim::Scene& scene() const noexcept { return scene_; }
  sim::Tissue& tissue() noexcept { return tissue_; }
  const sim::Tissue& tissue() const noexcept { return tissue_; }
  std::int64_t step_ns() const noexcept { return step_ns_; }
  std::int64_t sim_time_ns() const noexcept { return sim_time_ns_; }
  bool failed() const noexcept { return failed_; }

 private:
  bool healthy() noexcept;

  sim::Scene scene_;
  sim::Tissue tissue_;
  std::int64_t step_ns_;
  std::int64_t carry_ns_ = 0;
  std::int64_t sim_time_ns_ = 0;
  std::uint64_t advances_ = 0;
  bool failed_ = false;
};

}  // namespace tissueq::hal_sim
