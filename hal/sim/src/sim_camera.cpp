#include "tissueq/hal_sim/sim_camera.hpp"

#include <new>

#include "render_worker.hpp"

namespace tissueq::hal_sim {

SimCamera::SimCamera(const SimPlant& plant, const rt::Clock& clock)
    : plant_(plant), clock_(clock), renderer_(plant.scene()) {}

SimCamera::~SimCamera() = default;  // joins the render thread before renderer_ goes

rt::Status SimCamera::start_render_thread() noexcept {
  if (worker_) return rt::Status::ok();
  auto worker =
      std::unique_ptr<detail::RenderWorker>(new (std::nothrow) detail::RenderWorker(renderer_));
  if (!worker) return rt::Status::error(rt::Reason::kIoError);
  if (const rt::Status st = worker->start(); !st.is_ok()) return st;
  worker_ = std::move(worker);
  return rt::Status::ok();
}

void SimCamera::prepare_regions(const std::array<sim::PixelRect, sim::kMaxRenderRegions>& regions,
                                int count) noexcept {
  prepare_regions_at(plant_.tissue().grasper_positions(), regions, count);
}

void SimCamera::prepare_regions_at(
    const std::array<hal::Vec2, rt::kGraspers>& xy,
    const std::array<sim::PixelRect, sim::kMaxRenderRegions>& regions, int count) noexcept {
  if (!worker_ || count < 1 || count > sim::kMaxRenderRegions) return;
  sim::RenderOptions opt;
  opt.regions = regions;
  opt.region_count = count;
  sim::InstrumentPose pose = renderer_.instrument_pose(plant_.tissue());
  pose.xy = xy;
  worker_->prepare(pose, opt);
}

rt::Status SimCamera::grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept {
  return grab_regions(buf, info, {}, 0);
}

rt::Status SimCamera::grab_regions(
    hal::FrameBuffer& buf, hal::FrameInfo& info,
    const std::array<sim::PixelRect, sim::kMaxRenderRegions>& regions, int count) noexcept {
  hal::FrameInfo next;
  const rt::Status st = begin_grab_regions(buf, next, regions, count);
  if (!st.is_ok()) return st;
  const rt::Status done = end_grab();
  if (done.is_ok()) info = next;  // as documented: info only for a frame
  return done;
}

rt::Status SimCamera::begin_grab_regions(
    hal::FrameBuffer& buf, hal::FrameInfo& info,
    const std::array<sim::PixelRect, sim::kMaxRenderRegions>& regions, int count) noexcept {
  if (grabbing_) (void)end_grab();  // a caller that forgot: finish that one first
  if (count < 0 || count > sim::kMaxRenderRegions)
    return rt::Status::error(rt::Reason::kInvalidArgument);
  sim::RenderOptions opt;
  opt.regions = regions;
  opt.region_count = count;
  info.stamp_ns = clock_.now_ns();
  info.sequence = sequence_ + 1;  // counted by end_grab() if the frame is whole
  grab_count_ = count;
  grabbing_ = true;
  if (worker_) {
    worker_->begin_render(plant_.tissue(), buf, opt);
    grab_status_ = rt::Status::ok();
  } else {
    grab_status_ = renderer_.render(plant_.tissue(), buf, opt);
  }
  return rt::Status::ok();
}

bool SimCamera::await_region(int k) noexcept {
  if (!grabbing_) return false;
  if (!worker_) return grab_status_.is_ok();
  return worker_->await_region(grab_count_ == 0 ? 0 : k);
}

rt::Status SimCamera::end_grab() noexcept {
  if (!grabbing_) return rt::Status::error(rt::Reason::kInvalidArgument);
  grabbing_ = false;
  const rt::Status st = worker_ ? worker_->end_render() : grab_status_;
  if (st.is_ok()) ++sequence_;
  return st;
}

}  // namespace tissueq::hal_sim
