#include "tissueq/system/sim_session.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace tissueq::system {

namespace {

// The pixels the tracker's next track() reads: its search rects grown by the
// blur's reach (cv::GaussianBlur on a sub-matrix reads the parent image up to
// kernel / 2 outside the rect), plus one pixel of margin (the renderer clips
// them to the image). 0 (render the whole frame) while the tracker searches
// the whole frame anyway (no tracks yet, after a reset, or kFullFrame mode).
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point from, Clock::time_point to) noexcept {
  return std::chrono::duration<double>(to - from).count();
}

int render_regions(const vision::TtpTracker& tracker, int width, int height,
                   std::array<sim::PixelRect, sim::kMaxRenderRegions>& out) noexcept {
  std::array<vision::SearchRect, 2> rects{};
  const int n = tracker.plan_search(rects);
  const int grow = tracker.config().blur_kernel / 2 + 1;
  static_assert(sim::kMaxRenderRegions >= 2, "the tracker searches up to two rects");
  for (int k = 0; k < n; ++k) {
    const vision::SearchRect& r = rects[static_cast<std::size_t>(k)];
    if (r.x - grow <= 0 && r.y - grow <= 0 && r.x + r.width + grow >= width &&
        r.y + r.height + grow >= height)
      return 0;
    out[static_cast<std::size_t>(k)] = {r.x - grow, r.y - grow, r.width + 2 * grow,
                                        r.height + 2 * grow};
  }
  return n;
}

}  // namespace

SimSession::SimSession(const sim::Scene& scene, const SessionTuning& tuning)
    : scene_(scene),
      tuning_(tuning),
      plant_(scene_),
      port_(plant_, clock_),
      arm_(port_, 100'000'000, sim::scene_kinematics(scene_)),
      camera_(plant_, clock_) {
  check_tuning(tuning_);
  if (!camera_.renderer().ok()) {
    throw std::runtime_error(scene_.source + ": cannot create the OSMesa off-screen context");
  }
  geo_ = scene_geometry(scene_);
  plant_.reset();
  tracker_ = std::make_unique<vision::TtpTracker>(tracker_config(geo_.initial_ttp_px, tuning_));
  const int w = camera_.width();
  const int h = camera_.height();
  if (!tracker_->configure(w, h).is_ok()) {
    throw std::runtime_error(scene_.source + ": tracker: " + tracker_->last_error());
  }
  pixels_.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3U, 0);
  frame_.data = pixels_.data();
  frame_.width = w;
  frame_.height = h;
  frame_.capacity = pixels_.size();
  if (!arm_.enable().is_ok())
    throw std::runtime_error(scene_.source + ": sim arm refused to enable");
  if (!tuning_.full_frames && !camera_.start_render_thread().is_ok())
    throw std::runtime_error(scene_.source + ": cannot start the render thread");
  held_xy_ = plant_.tissue().grasper_positions();
  gate_.camera = &camera_;
  tracker_->set_rect_gate(&gate_);
}

// The coming frame's instruments are drawn on the render thread while the
// plant moves and settles: at the pose the controller aims for
// (motion_target), and again at the pose the graspers hold if that is
// another one (the supervisor limited the move). A wrong guess only costs the
// render thread's time: the frame is the same (sim::Renderer::prepare_regions).
void SimSession::prepare_frame_at(const std::array<hal::Vec2, rt::kGraspers>& xy) noexcept {
  if (sink_ || tuning_.full_frames) return;
  if (prepared_ && std::memcmp(xy.data(), prepared_xy_.data(), sizeof(xy)) == 0) return;
  std::array<sim::PixelRect, sim::kMaxRenderRegions> regions{};
  const int n = render_regions(*tracker_, frame_.width, frame_.height, regions);
  if (n == 0) return;
  camera_.prepare_regions_at(xy, regions, n);
  prepared_ = true;
  prepared_xy_ = xy;
}

bool SimSession::Gate::await_rect(int k) noexcept {
  const Clock::time_point t0 = Clock::now();
  const bool there = camera->await_region(k);
  waited_s += seconds(t0, Clock::now());
  return there;
}

void SimSession::motion_target(const control::GrasperTargets& target) noexcept {
  prepare_frame_at(target);
}

void SimSession::prepare_next_frame() noexcept {
  const std::array<hal::Vec2, rt::kGraspers> xy = plant_.tissue().grasper_positions();
  held_steps_ = std::memcmp(xy.data(), held_xy_.data(), sizeof(xy)) == 0 ? held_steps_ + 1 : 0;
  held_xy_ = xy;
  if (held_steps_ >= kHeldSteps) prepare_frame_at(xy);
}

rt::Status SimSession::begin_episode(int, control::GrasperTargets& start) noexcept {
  plant_.reset();
  tracker_->reset();
  start = home();
  pending_ = false;
  return rt::Status::ok();
}

void SimSession::request_observation(std::int64_t) noexcept {
  pending_ = true;
}

rt::Status SimSession::advance(std::int64_t dt_ns) noexcept {
  const bool framed = pending_;
  if (pending_) {
    pending_ = false;
    const Clock::time_point t0 = Clock::now();
    times_.between_s += seconds(tracked_, t0);
    hal::FrameInfo info;
    rt::Observation obs;
    std::array<sim::PixelRect, sim::kMaxRenderRegions> regions{};
    const int n = sink_ || tuning_.full_frames
                      ? 0
                      : render_regions(*tracker_, frame_.width, frame_.height, regions);
    // The tracker reads each window as soon as the render thread has drawn
    // it (gate_); the time it waits for pixels counts as rendering.
    gate_.waited_s = 0.0;
    const bool begun = camera_.begin_grab_regions(frame_, info, regions, n).is_ok();
    const Clock::time_point t1 = Clock::now();
    const rt::Status tracked = begun ? tracker_->track(frame_, info, obs) : rt::Status::ok();
    const Clock::time_point t2 = Clock::now();
    const bool grabbed = begun && camera_.end_grab().is_ok();
    if (grabbed) {
      ++frames_;
      if (n > 0) ++region_frames_;
      if (!tracked.is_ok()) ++tracker_errors_;
      mailbox_.publish(obs);
      if (sink_) sink_(frame_, obs);
    }
    // A failed grab publishes nothing: the controller's watchdog sees it.
    tracked_ = Clock::now();
    times_.grab_s += seconds(t0, t1) + gate_.waited_s + seconds(t2, tracked_);
    times_.track_s += seconds(t1, t2) - gate_.waited_s;
    prepared_ = false;
    held_steps_ = 0;  // the next action's move starts now: wait for its hold
  }
  const rt::Status st = plant_.advance(dt_ns);
  prepare_next_frame();
  if (observer_) observer_(framed);
  return st;
}

control::ControllerConfig SimSession::controller_config(bool train) const {
  return system::controller_config(scene_, geo_, train, plant_.step_ns(), tuning_);
}

control::SafetyLimits SimSession::safety_limits() const {
  return system::safety_limits(scene_, geo_, controller_config(true).shaper, tuning_);
}

double SimSession::true_error_px() const {
  double err2 = 0.0;
  for (int t = 0; t < rt::kTtps; ++t) {
    const sim::Pixel p = camera_.renderer().ttp_pixel(plant_.tissue(), t);
    const sim::Pixel d = geo_.idps[static_cast<std::size_t>(t)];
    err2 += (p.u - d.u) * (p.u - d.u) + (p.v - d.v) * (p.v - d.v);
  }
  return std::sqrt(err2);
}

}  // namespace tissueq::system
