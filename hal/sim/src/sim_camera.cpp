#include "tissueq/hal_sim/sim_camera.hpp"

namespace tissueq::hal_sim {

SimCamera::SimCamera(const SimPlant& plant, const rt::Clock& clock)
    : plant_(plant), clock_(clock), renderer_(plant.scene()) {}

rt::Status SimCamera::grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept {
  return grab_regions(buf, info, {}, 0);
}

rt::Status SimCamera::grab_regions(
    hal::FrameBuffer& buf, hal::FrameInfo& info,
    const std::array<sim::PixelRect, sim::kMaxRenderRegions>& regions, int count) noexcept {
  sim::RenderOptions opt;
  opt.regions = regions;
  opt.region_count = count;
  const rt::Status st = renderer_.render(plant_.tissue(), buf, opt);
  if (!st.is_ok()) return st;
  info.stamp_ns = clock_.now_ns();
  info.sequence = ++sequence_;
  return rt::Status::ok();
}

}  // namespace tissueq::hal_sim
