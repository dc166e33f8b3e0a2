// SimCamera's render thread (render_worker.hpp).
#include "render_worker.hpp"

#include <sched.h>

namespace tissueq::hal_sim::detail {

namespace {

// Until `a` differs from `seen`: kSpins checks (a few pauses, then
// sched_yield between them, so that a core shared with the other side goes
// to it), then a futex wait.
std::uint32_t await_change(const std::atomic<std::uint32_t>& a, std::uint32_t seen) noexcept {
  for (int i = 0; i < RenderWorker::kSpins; ++i) {
    const std::uint32_t now = a.load(std::memory_order_acquire);
    if (now != seen) return now;
    if (i < 64)
      __builtin_ia32_pause();
    else
      sched_yield();
  }
  a.wait(seen, std::memory_order_acquire);
  return a.load(std::memory_order_acquire);
}

}  // namespace

RenderWorker::~RenderWorker() {
  if (!started_) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  post();
  (void)pthread_join(thread_, nullptr);
}

rt::Status RenderWorker::start() noexcept {
  if (started_) return rt::Status::ok();
  renderer_.release_thread();
  if (pthread_create(&thread_, nullptr, &RenderWorker::entry, this) != 0)
    return rt::Status::error(rt::Reason::kIoError);
  started_ = true;
  return rt::Status::ok();
}

void* RenderWorker::entry(void* self) noexcept {
  pthread_setname_np(pthread_self(), "tq-render");
  static_cast<RenderWorker*>(self)->run();
  return nullptr;
}

void RenderWorker::post() noexcept {
  posted_.fetch_add(1, std::memory_order_release);
  posted_.notify_one();
}

void RenderWorker::prepare(const sim::InstrumentPose& pose,
                           const sim::RenderOptions& opt) noexcept {
  {
    std::lock_guard<std::mutex> lock(mu_);
    pose_ = pose;
    prepare_opt_ = opt;
    has_prepare_ = true;
  }
  post();
}

void RenderWorker::region_ready(void* self, int k) noexcept {
  auto* w = static_cast<RenderWorker*>(self);
  w->ready_.store(static_cast<std::uint32_t>(k) + 1, std::memory_order_release);
  w->ready_.notify_one();
}

void RenderWorker::begin_render(const sim::Tissue& tissue, hal::FrameBuffer& out,
                                const sim::RenderOptions& opt) noexcept {
  rendered_before_ = rendered_.load(std::memory_order_acquire);
  ready_.store(0, std::memory_order_relaxed);  // the worker is not rendering now
  {
    std::lock_guard<std::mutex> lock(mu_);
    tissue_ = &tissue;
    out_ = &out;
    render_opt_ = opt;
    render_opt_.region_ready = &RenderWorker::region_ready;
    render_opt_.region_ready_context = this;
    has_render_ = true;
  }
  post();
}

bool RenderWorker::await_region(int k) noexcept {
  const auto want = static_cast<std::uint32_t>(k < 0 ? 0 : k) + 1;
  std::uint32_t now = ready_.load(std::memory_order_acquire);
  while (now < want) now = await_change(ready_, now);
  if (now != kAllReady) return true;
  std::lock_guard<std::mutex> lock(mu_);  // over: ready only if it went well
  return result_.is_ok();
}

rt::Status RenderWorker::end_render() noexcept {
  std::uint32_t now = rendered_.load(std::memory_order_acquire);
  while (now == rendered_before_) now = await_change(rendered_, now);
  std::lock_guard<std::mutex> lock(mu_);
  return result_;
}

rt::Status RenderWorker::render(const sim::Tissue& tissue, hal::FrameBuffer& out,
                                const sim::RenderOptions& opt) noexcept {
  begin_render(tissue, out, opt);
  return end_render();
}

void RenderWorker::run() noexcept {
  std::uint32_t seen = 0;
  for (;;) {
    std::unique_lock<std::mutex> lock(mu_);
    if (stop_) break;
    if (has_prepare_) {  // posted before any render still waiting
      const sim::InstrumentPose pose = pose_;
      const sim::RenderOptions opt = prepare_opt_;
      has_prepare_ = false;
      lock.unlock();
      (void)renderer_.prepare_regions(pose, opt);
      continue;
    }
    if (has_render_) {
      const sim::Tissue& tissue = *tissue_;
      hal::FrameBuffer& out = *out_;
      const sim::RenderOptions opt = render_opt_;
      has_render_ = false;
      lock.unlock();
      const rt::Status st = renderer_.render(tissue, out, opt);
      lock.lock();
      result_ = st;
      lock.unlock();
      ready_.store(kAllReady, std::memory_order_release);
      ready_.notify_one();
      rendered_.fetch_add(1, std::memory_order_release);
      rendered_.notify_one();
      continue;
    }
    lock.unlock();
    // Nothing queued: wait for the next post. A post made after the checks
    // above has changed posted_ since `seen` was read, so this cannot sleep
    // through it (at worst it returns at once and the loop looks again).
    seen = await_change(posted_, seen);
  }
  renderer_.release_thread();
}

}  // namespace tissueq::hal_sim::detail
