#include "tissueq/hal_sim/sim_camera.hpp"

namespace tissueq::hal_sim {

SimCamera::SimCamera(const SimPlant& plant, const hal::Clock& clock)
    : plant_(plant), clock_(clock), renderer_(plant.scene()) {}

hal::Status SimCamera::grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept {
  const hal::Status st = renderer_.render(plant_.tissue(), buf, sim::RenderOptions{});
  if (!st.is_ok()) return st;
  info.stamp_ns = clock_.now_ns();
  info.sequence = ++sequence_;
  return hal::Status::ok();
}

}  // namespace tissueq::hal_sim
