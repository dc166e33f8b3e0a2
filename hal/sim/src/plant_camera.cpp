#include "tissueq/hal_sim/plant_camera.hpp"

#include <cmath>

#include "thread_priority.hpp"

namespace tissueq::hal_sim {

PlantCamera::PlantCamera(PlantThread& plant, double fps)
    : plant_(plant),
      frame_ns_(static_cast<std::int64_t>(std::llround(1e9 / fps))),
      snapshot_(plant.scene()),
      renderer_(plant.scene()) {}

rt::Status PlantCamera::grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept {
  if (!lowered_ && sequence_ > 0) {  // the vision thread (the first grab is the warm-up)
    detail::lower_this_thread();
    lowered_ = true;
  }
  const std::int64_t now = clock_.now_ns();
  if (next_ns_ == 0 || now - next_ns_ > frame_ns_) next_ns_ = now;  // no bursts after a stall
  (void)clock_.sleep_until(next_ns_);
  next_ns_ += frame_ns_;
  const std::int64_t give_up = clock_.now_ns() + 200'000'000;
  for (;;) {
    std::int64_t stamp = 0;
    std::uint64_t epoch = 0;
    if (plant_.snapshot(snapshot_, stamp, epoch)) {
      const rt::Status st = renderer_.render(snapshot_, buf, sim::RenderOptions{});
      if (!st.is_ok()) return st;
      // A reset requested while rendering: this frame shows the old episode.
      if (plant_.requested_epoch() == epoch) {
        info.stamp_ns = stamp;
        info.sequence = ++sequence_;
        return rt::Status::ok();
      }
    }
    if (clock_.now_ns() > give_up) return rt::Status::error(rt::Reason::kTimeout);
    (void)clock_.sleep_until(clock_.now_ns() + 1'000'000);
  }
}

}  // namespace tissueq::hal_sim
