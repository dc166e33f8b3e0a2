#pragma once
// hal::Camera over the simulated plant: each grab() renders the plant's
// current state with OSMesa (sim::Renderer) from the scene's camera. Tracker
// frames never show the IDPs. Not real-time (a few ms per frame); see
// sim_plant.hpp for which thread may call grab().
#include <array>
#include <cstdint>

#include "tissueq/hal/camera.hpp"
#include "tissueq/hal_sim/sim_plant.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/sim/camera.hpp"

namespace tissueq::hal_sim {

class SimCamera final : public hal::Camera {
 public:
  // Creates the OSMesa context (not real-time). `plant` and `clock` must
  // outlive the camera.
  SimCamera(const SimPlant& plant, const rt::Clock& clock);

  int width() const noexcept override { return renderer_.camera().width(); }
  int height() const noexcept override { return renderer_.camera().height(); }

  // ok: the plant's current view is in buf, info.stamp_ns = clock.now_ns(),
  // info.sequence counts from 1. error(kInvalidArgument): buf too small.
  // error(kNotConfigured): no OSMesa context. error(kIoError): OSMesa failed.
  rt::Status grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept override;

  // grab() drawing only `regions[0, count)` of the frame (clipped to the image,
  // empty ones skipped; count 0: the whole frame). A real camera's analogue is
  // a sensor area of interest (AOI) set per frame: fewer pixels read out, the
  // same pixels where it reads. Bytes of buf outside the regions are left as
  // they were; inside, they are byte-identical to grab()'s frame of the same
  // state. Same returns as grab(), plus error(kInvalidArgument) for a count
  // outside [0, sim::kMaxRenderRegions] (nothing written, sequence unchanged).
  // Not real-time (as grab()).
  rt::Status grab_regions(hal::FrameBuffer& buf, hal::FrameInfo& info,
                          const std::array<sim::PixelRect, sim::kMaxRenderRegions>& regions,
                          int count) noexcept;

  // The ground truth the learner never sees (for tests, logs and plots).
  const sim::Renderer& renderer() const noexcept { return renderer_; }

 private:
  const SimPlant& plant_;
  const rt::Clock& clock_;
  sim::Renderer renderer_;
  std::uint64_t sequence_ = 0;
};

}  // namespace tissueq::hal_sim
