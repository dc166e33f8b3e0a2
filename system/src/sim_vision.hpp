#pragma once
// The camera sim of a run as System (camera sim) and Background (vision, all)
// both build it, private to tissueq::system: the plant rendered with OSMesa,
// the tracker for its image and the first frame rendered before anything is
// timed. Not real-time: each call allocates and throws std::runtime_error
// with one line naming the file and field at fault.
#include <array>
#include <memory>
#include <string>

#include "tissueq/hal/camera.hpp"
#include "tissueq/hal_sim/plant_camera.hpp"
#include "tissueq/rt/observation.hpp"
#include "tissueq/system/run_config.hpp"
#include "tissueq/vision/ttp_tracker.hpp"

namespace tissueq::system::detail {

// PlantCamera over `plant` at `fps`; throws "SCENE: camera sim: cannot create
// the OSMesa off-screen context" when Mesa gives no context.
std::unique_ptr<hal_sim::PlantCamera> open_plant_camera(hal_sim::PlantThread& plant, double fps,
                                                        const std::string& scene_source);

// The tracker told where the TTPs are in the first image, with the config's
// tracker thresholds, configured for a width x height image; throws
// "CONFIG: tracker: <why>" when it refuses them.
std::unique_ptr<vision::TtpTracker> open_tracker(const RunConfig& config,
                                                 const std::array<rt::Pixel, rt::kTtps>& initial_px,
                                                 int width, int height);

// One frame grabbed and dropped: the first render compiles Mesa's shaders
// (seconds under qemu), which must count neither against an observation
// timeout nor in a benchmark's rounds.
void render_first_frame(hal::Camera& camera);

}  // namespace tissueq::system::detail
