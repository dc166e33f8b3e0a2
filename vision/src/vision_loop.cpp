#include "tissueq/vision/vision_loop.hpp"

#include <pthread.h>

#include <chrono>

namespace tissueq::vision {

VisionLoop::VisionLoop(hal::Camera& camera, TtpTracker& tracker,
                       rt::LatestMailbox<rt::Observation>& mailbox, const VisionLoopConfig& cfg)
    : camera_(camera), tracker_(tracker), mailbox_(mailbox), cfg_(cfg) {}

VisionLoop::~VisionLoop() {
  stop();
}

void VisionLoop::publish_error(rt::Reason why) {
  rt::Observation o{};
  for (auto& t : o.ttp) {
    t.valid = false;
    t.why = rt::TtpInvalid::kNoFrame;
  }
  // Keep the last good positions for display; they are flagged invalid.
  for (unsigned i = 0; i < 2; ++i) {
    o.ttp[i].u = last_.ttp[i].u;
    o.ttp[i].v = last_.ttp[i].v;
  }
  o.frame_stamp_ns = last_good_stamp_;
  o.sequence = last_good_sequence_;
  o.frame_error = why;
  last_ = o;
  mailbox_.publish(o);
  camera_errors_.fetch_add(1, std::memory_order_relaxed);
  last_error_.store(static_cast<std::uint16_t>(why), std::memory_order_relaxed);
  if (why == rt::Reason::kEndOfStream) ended_.store(true, std::memory_order_release);
}

rt::Status VisionLoop::step() {
  const std::size_t need =
      static_cast<std::size_t>(camera_.width()) * static_cast<std::size_t>(camera_.height()) * 3U;
  if (pixels_.size() < need) pixels_.resize(need);  // once per camera resolution
  hal::FrameBuffer buf;
  buf.data = pixels_.data();
  buf.capacity = pixels_.size();
  hal::FrameInfo info;
  const rt::Status grabbed = camera_.grab(buf, info);
  if (!grabbed.is_ok()) {
    publish_error(grabbed.reason);
    return grabbed;
  }
  frames_.fetch_add(1, std::memory_order_relaxed);
  rt::Observation o;
  const rt::Status tracked = tracker_.track(buf, info, o);
  if (tracked.is_ok()) {
    last_good_stamp_ = o.frame_stamp_ns;
    last_good_sequence_ = o.sequence;
  } else {
    tracker_errors_.fetch_add(1, std::memory_order_relaxed);
    last_error_.store(static_cast<std::uint16_t>(tracked.reason), std::memory_order_relaxed);
  }
  last_ = o;
  mailbox_.publish(o);
  return tracked;
}

rt::Status VisionLoop::start() {
  if (running()) return rt::Status::error(rt::Reason::kNotEnabled);
  if (thread_.joinable()) thread_.join();  // a previous run that ended by itself
  stop_.store(false, std::memory_order_release);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
  return rt::Status::ok();
}

void VisionLoop::run() {
  pthread_setname_np(pthread_self(), "tq-vision");
  while (!stop_.load(std::memory_order_acquire)) {
    const std::uint64_t failed_before = camera_errors_.load(std::memory_order_relaxed);
    const rt::Status st = step();
    if (st.reason == rt::Reason::kEndOfStream) break;
    if (camera_errors_.load(std::memory_order_relaxed) != failed_before) {
      // The camera gave nothing: do not spin on a stopped device.
      std::this_thread::sleep_for(std::chrono::nanoseconds(cfg_.retry_sleep_ns));
    }
  }
  running_.store(false, std::memory_order_release);
}

void VisionLoop::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

VisionStats VisionLoop::stats() const noexcept {
  VisionStats s;
  s.frames = frames_.load(std::memory_order_relaxed);
  s.tracker_errors = tracker_errors_.load(std::memory_order_relaxed);
  s.camera_errors = camera_errors_.load(std::memory_order_relaxed);
  s.last_error = static_cast<rt::Reason>(last_error_.load(std::memory_order_relaxed));
  s.ended = ended_.load(std::memory_order_acquire);
  return s;
}

}  // namespace tissueq::vision
