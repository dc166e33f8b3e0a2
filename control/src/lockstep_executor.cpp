#include "tissueq/control/lockstep_executor.hpp"

namespace tissueq::control {

LockstepResult LockstepExecutor::run(rt::CycleTask& task, std::uint64_t max_cycles) noexcept {
  LockstepResult r;
  for (std::uint64_t n = 0; n < max_cycles; ++n) {
    const rt::CycleContext ctx{clock_.now_ns(), period_ns_, index_++};
    r.outcome = task.cycle(ctx);
    ++r.cycles;
    if (plant_ != nullptr) {
      const rt::Status s = plant_->advance(period_ns_);
      if (!s.is_ok()) {
        r.status = s;
        r.outcome = rt::CycleOutcome::kDeactivate;
      }
    }
    clock_.advance(period_ns_);
    if (r.outcome != rt::CycleOutcome::kContinue) break;
  }
  r.end_ns = clock_.now_ns();
  return r;
}

}  // namespace tissueq::control
