#include "tissueq/hal/video/paced_camera.hpp"

#include <cmath>
#include <utility>

namespace tissueq::hal::video {

PacedCamera::PacedCamera(std::unique_ptr<Camera> inner, double fps)
    : inner_(std::move(inner)), frame_ns_(static_cast<std::int64_t>(std::llround(1e9 / fps))) {}

rt::Status PacedCamera::grab(FrameBuffer& buf, FrameInfo& info) noexcept {
  const std::int64_t now = clock_.now_ns();
  if (next_ns_ == 0 || now - next_ns_ > frame_ns_) next_ns_ = now;
  (void)clock_.sleep_until(next_ns_);
  next_ns_ += frame_ns_;
  const rt::Status st = inner_->grab(buf, info);
  if (st.is_ok()) info.stamp_ns = clock_.now_ns();
  return st;
}

}  // namespace tissueq::hal::video
