#pragma once
// hal::Camera over the simulated plant: each grab() renders the plant's
// current state with OSMesa (sim::Renderer) from the scene's camera. Tracker
// frames never show the IDPs. Not real-time (a few ms per frame); see
// sim_plant.hpp for which thread may call grab().
#include <array>
#include <cstdint>
#include <memory>

#include "tissueq/hal/camera.hpp"
#include "tissueq/hal_sim/sim_plant.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/sim/camera.hpp"

namespace tissueq::hal_sim {

namespace detail {
class RenderWorker;  // hal/sim/src/render_worker.hpp
}  // namespace detail

class SimCamera final : public hal::Camera {
 public:
  // Creates the OSMesa context (not real-time). `plant` and `clock` must
  // outlive the camera.
  SimCamera(const SimPlant& plant, const rt::Clock& clock);
  ~SimCamera() override;
  SimCamera(const SimCamera&) = delete;
  SimCamera& operator=(const SimCamera&) = delete;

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

  // grab_regions() in three steps, so that the caller can read each region
  // as soon as it is drawn: begin_grab_regions() starts the frame (same
  // arguments and argument checks as grab_regions(); info is set now, the
  // sequence counted only if end_grab() is ok), await_region(k) waits until
  // regions[k] is in buf (for a whole frame, count 0: until it all is),
  // end_grab() returns the frame's status as
  // grab_regions() would (ok: the frame is whole and counted). Without the
  // render thread the frame is drawn whole in begin_grab_regions(). buf must
  // not be touched outside the regions awaited, and no other grab or prepare
  // be made, until end_grab(). Not real-time (as grab()).
  rt::Status begin_grab_regions(hal::FrameBuffer& buf, hal::FrameInfo& info,
                                const std::array<sim::PixelRect, sim::kMaxRenderRegions>& regions,
                                int count) noexcept;
  // true: regions[k] is there; false: the frame failed before it (end_grab()
  // says why) or no grab is begun.
  bool await_region(int k) noexcept;
  rt::Status end_grab() noexcept;

  // Renders on a thread of the camera's own ("tq-render") from now on:
  // grab() and grab_regions() hand their frame to it and wait, and
  // prepare_regions() lets it draw the instruments of the next region frame
  // ahead. The frames are byte for byte those of the calling thread's
  // rendering (sim::Renderer::prepare_regions). Worth it when the caller has
  // plant steps to run meanwhile (system::SimSession, lockstep training):
  // docs/simulation.md, "Training speed". ok: running (or already was).
  // error(kIoError): no thread could be started (the camera renders on the
  // caller's thread as before). Not real-time; call before grabbing from
  // another thread.
  rt::Status start_render_thread() noexcept;
  // A hint that the graspers stay where they are now until the next
  // grab_regions() of these regions: with the render thread running, it draws
  // their part of that frame now (sim::Renderer::prepare_regions) while the
  // caller goes on. count outside [1, sim::kMaxRenderRegions], or no render
  // thread: nothing happens. The next frame is the same either way; a stale
  // hint (the graspers moved after all) costs only the time it took.
  // Not real-time: takes the render thread's job lock (held there only to
  // copy a job), but returns without waiting for the drawing.
  void prepare_regions(const std::array<sim::PixelRect, sim::kMaxRenderRegions>& regions,
                       int count) noexcept;
  // The same hint for graspers that will stand at `xy` (a move's target).
  void prepare_regions_at(const std::array<hal::Vec2, rt::kGraspers>& xy,
                          const std::array<sim::PixelRect, sim::kMaxRenderRegions>& regions,
                          int count) noexcept;
  // The ground truth the learner never sees (for tests, logs and plots).
  const sim::Renderer& renderer() const noexcept { return renderer_; }

 private:
  const SimPlant& plant_;
  const rt::Clock& clock_;
  sim::Renderer renderer_;
  std::unique_ptr<detail::RenderWorker> worker_;  // null: render on the caller's thread
  std::uint64_t sequence_ = 0;
  // The grab begun and not yet ended: its status so far and region count.
  bool grabbing_ = false;
  rt::Status grab_status_ = rt::Status::ok();
  int grab_count_ = 0;
};

}  // namespace tissueq::hal_sim
