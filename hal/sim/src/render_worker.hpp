#pragma once
// SimCamera's render thread ("tq-render"): every GL call of one sim::Renderer
// runs on it, so that the instruments' part of a region frame
// (Renderer::prepare_regions) can be drawn while the caller's thread steps
// the plant, and the frame itself (Renderer::render) while the caller waits.
// One job at a time, in the order posted; a prepare not yet started is
// replaced by a newer one. What a frame shows does not depend on the timing:
// render() reuses a prepare only when its pose and regions are the frame's
// (Renderer::render), and draws the same bytes either way.
//
// Hand-offs: each side polls for about a millisecond (kSpins checks, most
// with a sched_yield between, 1.2 us each here) before it sleeps on a futex
// (std::atomic::wait): in training a frame or the next job comes well within
// that, and a wake-up from the futex cost ~0.04 ms a frame here
// (docs/simulation.md, "Training speed").
#include <pthread.h>

#include <atomic>
#include <cstdint>
#include <mutex>

#include "tissueq/sim/camera.hpp"

namespace tissueq::hal_sim::detail {

class RenderWorker {
 public:
  explicit RenderWorker(sim::Renderer& renderer) noexcept : renderer_(renderer) {}
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  // Starts the thread (the renderer is unbound from the calling thread first).
  // ok: running (also when it already was). error(kIoError): the thread could
  // not be created (pthread_create's error; nothing changed). Not real-time.
  rt::Status start() noexcept;
  // Queues Renderer::prepare_regions(pose, opt) and returns at once; its
  // status is not reported (a failed prepare only means render() draws it all).
  void prepare(const sim::InstrumentPose& pose, const sim::RenderOptions& opt) noexcept;
  // Renderer::render(tissue, out, opt) on the thread, begun: returns at once.
  // tissue and out must not change, and no other job be posted, until
  // end_render(). opt.region_ready is the worker's own (the caller's is not
  // called).
  void begin_render(const sim::Tissue& tissue, hal::FrameBuffer& out,
                    const sim::RenderOptions& opt) noexcept;
  // After begin_render(): returns once region k's pixels are in out (k >=
  // the region count, or a whole frame: once the render is over). true: they
  // are; false: the render failed before it drew them.
  bool await_region(int k) noexcept;
  // After begin_render(): the render's status, once it is over.
  rt::Status end_render() noexcept;
  // begin_render() and end_render() together.
  rt::Status render(const sim::Tissue& tissue, hal::FrameBuffer& out,
                    const sim::RenderOptions& opt) noexcept;

  static constexpr int kSpins = 1024;

 private:
  static void* entry(void* self) noexcept;
  static void region_ready(void* self, int k) noexcept;
  void run() noexcept;
  void post() noexcept;

  sim::Renderer& renderer_;
  pthread_t thread_{};
  bool started_ = false;
  // Bumped (release) after each job is posted / each render is done; the
  // other side waits for a change.
  std::atomic<std::uint32_t> posted_{0};
  std::atomic<std::uint32_t> rendered_{0};
  // Regions of the current render whose pixels are in out; kAllReady once
  // the render is over. Reset by begin_render.
  std::atomic<std::uint32_t> ready_{0};
  static constexpr std::uint32_t kAllReady = 1U << 30;
  std::uint32_t rendered_before_ = 0;  // rendered_ when the current render was posted
  std::mutex mu_;                      // guards the job fields below
  bool stop_ = false;
  bool has_prepare_ = false;
  sim::InstrumentPose pose_{};
  sim::RenderOptions prepare_opt_{};
  bool has_render_ = false;
  const sim::Tissue* tissue_ = nullptr;
  hal::FrameBuffer* out_ = nullptr;
  sim::RenderOptions render_opt_{};
  rt::Status result_ = rt::Status::ok();
};

}  // namespace tissueq::hal_sim::detail
