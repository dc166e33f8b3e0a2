#include "tissueq/control/action_mapper.hpp"

#include <cmath>

namespace tissueq::control {

rt::Status ActionMapper::configure(double step_m) noexcept {
  if (!(step_m > 0.0) || !std::isfinite(step_m)) {
    return rt::Status::error(rt::Reason::kInvalidArgument);
  }
  step_m_ = step_m;
  return rt::Status::ok();
}

rt::Status ActionMapper::apply(const ActionMoves& moves, const GrasperTargets& current,
                               GrasperTargets& out) const noexcept {
  for (const GrasperMove& m : moves) {
    const bool bad_x = m.ax < -1 || m.ax > 1;
    const bool bad_y = m.ay < -1 || m.ay > 1;
    if (bad_x || bad_y || (m.ax != 0 && m.ay != 0)) {
      return rt::Status::error(rt::Reason::kInvalidArgument);
    }
  }
  for (int k = 0; k < rt::kGraspers; ++k) {
    out[k].x = current[k].x + step_m_ * moves[k].ax;
    out[k].y = current[k].y + step_m_ * moves[k].ay;
  }
  return rt::Status::ok();
}

}  // namespace tissueq::control
