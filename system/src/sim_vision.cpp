// The camera sim of a run (sim_vision.hpp).
#include "sim_vision.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "tissueq/system/scene_setup.hpp"

namespace tissueq::system::detail {

std::unique_ptr<hal_sim::PlantCamera> open_plant_camera(hal_sim::PlantThread& plant, double fps,
                                                        const std::string& scene_source) {
  auto camera = std::make_unique<hal_sim::PlantCamera>(plant, fps);
  if (!camera->ok())
    throw std::runtime_error(scene_source +
                             ": camera sim: cannot create the OSMesa off-screen context");
  return camera;
}

std::unique_ptr<vision::TtpTracker> open_tracker(const RunConfig& config,
                                                 const std::array<rt::Pixel, rt::kTtps>& initial_px,
                                                 int width, int height) {
  auto tracker = std::make_unique<vision::TtpTracker>(tracker_config(
      initial_px, config.tracker.min_area_fraction, config.tracker.min_fill_fraction));
  if (!tracker->configure(width, height).is_ok())
    throw std::runtime_error(config.source + ": tracker: " + tracker->last_error());
  return tracker;
}

void render_first_frame(hal::Camera& camera) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(camera.width()) *
                               static_cast<std::size_t>(camera.height()) * 3U);
  hal::FrameBuffer fb;
  fb.data = px.data();
  fb.capacity = px.size();
  hal::FrameInfo fi;
  (void)camera.grab(fb, fi);
}

}  // namespace tissueq::system::detail
