#pragma once
// hal::Camera over the plant thread (plant_thread.hpp): renders the plant at
// `fps` in wall time, in the vision thread only. It lowers that thread's
// priority to nice 10 from its second grab on, the first being the warm-up in
// the main thread (Mesa compiles its shaders then). Frames are stamped with
// the snapshot's plant clock (CLOCK_MONOTONIC line); a frame whose snapshot
// predates the newest requested reset is discarded, never delivered. Not
// real-time: grab() sleeps to the frame time and renders with OSMesa.
#include <cstdint>

#include "tissueq/hal/camera.hpp"
#include "tissueq/hal_sim/plant_thread.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/tissue.hpp"

namespace tissueq::hal_sim {

class PlantCamera final : public hal::Camera {
 public:
  // Creates the OSMesa context and the snapshot tissue (allocates; not
  // real-time). `plant` must outlive the camera; `fps` > 0. Check ok().
  PlantCamera(PlantThread& plant, double fps);

  // Whether the OSMesa context exists (else grab() is error(kNotConfigured)).
  bool ok() const noexcept { return renderer_.ok(); }
  int width() const noexcept override { return renderer_.camera().width(); }
  int height() const noexcept override { return renderer_.camera().height(); }
  // ok: a frame of the current episode, stamp = the plant's clock at the
  // snapshot, sequence from 1. error(kTimeout): no usable snapshot within
  // 200 ms (the plant is resetting). The errors of sim::Renderer::render
  // otherwise (kInvalidArgument: buf too small; kNotConfigured; kIoError).
  rt::Status grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept override;
  const sim::Renderer& renderer() const noexcept { return renderer_; }

 private:
  PlantThread& plant_;
  std::int64_t frame_ns_;
  std::int64_t next_ns_ = 0;
  rt::MonotonicClock clock_;
  sim::Tissue snapshot_;
  sim::Renderer renderer_;
  std::uint64_t sequence_ = 0;
  bool lowered_ = false;
};

}  // namespace tissueq::hal_sim
