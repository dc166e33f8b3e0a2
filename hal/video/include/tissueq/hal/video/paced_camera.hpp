#pragma once
// hal::Camera decorator for recorded media (a video file, an image folder)
// under the realtime executor: delivers the inner camera's frames at `fps` in
// wall time and restamps them with CLOCK_MONOTONIC, the clock the cycle
// compares frame times with (recorded stamps are on the file's own time line).
// After a stall (a grab that came later than one frame period) the pacing
// starts anew from now: no burst of frames to catch up. Not real-time (grab()
// sleeps); the vision thread owns it.
#include <cstdint>
#include <memory>

#include "tissueq/hal/camera.hpp"
#include "tissueq/rt/clock.hpp"

namespace tissueq::hal::video {

class PacedCamera final : public Camera {
 public:
  // `inner`: an opened camera; `fps` > 0.
  PacedCamera(std::unique_ptr<Camera> inner, double fps);

  int width() const noexcept override { return inner_->width(); }
  int height() const noexcept override { return inner_->height(); }
  // Sleeps until the next frame time, then the inner grab(). ok: as the inner
  // camera's, with info.stamp_ns = CLOCK_MONOTONIC after the grab (sequence as
  // the inner camera's). Any other status: the inner camera's, unchanged.
  rt::Status grab(FrameBuffer& buf, FrameInfo& info) noexcept override;

 private:
  std::unique_ptr<Camera> inner_;
  std::int64_t frame_ns_;
  std::int64_t next_ns_ = 0;  // 0: no frame yet
  rt::MonotonicClock clock_;
};

}  // namespace tissueq::hal::video
