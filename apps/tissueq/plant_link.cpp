#include "plant_link.hpp"

#include <pthread.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace tissueq::cli {

// ---- PlantThread ----

PlantThread::PlantThread(const sim::Scene& scene, GrasperSource source,
                         std::int64_t max_catch_up_ns)
    : plant_(scene),
      sim_arm_(plant_, clock_),
      source_(source),
      max_catch_up_ns_(max_catch_up_ns),
      period_ns_(plant_.step_ns()) {
  plant_.reset();
  // Every node moving at 10 um/s: 0.5 * m * n * (1e-5)^2.
  const double mass = scene.tissue.node_mass_kg * plant_.tissue().node_count();
  rest_energy_j_ = 0.5 * mass * 1e-10;
  (void)sim_arm_.enable();
  // The first state, so the cycle's first read() has one.
  hal::ArmState st;
  (void)sim_arm_.read(st);
  plant_states_.publish(st);
}

PlantThread::~PlantThread() {
  stop();
}

std::array<hal::Vec2, rt::kGraspers> PlantThread::home() const noexcept {
  return {plant_.tissue().grasper_home(0), plant_.tissue().grasper_home(1)};
}

void PlantThread::step_once(std::int64_t now_ns) {
  hal::ArmState st;
  bool publish = false;
  {
    std::lock_guard<std::mutex> lock(mu_);
    const std::uint64_t want = reset_requested_.load(std::memory_order_acquire);
    bool changed = false;
    if (want != reset_done_) {
      plant_.reset();
      reset_done_ = want;
      ++stats_.resets;
      changed = true;
    }
    const auto before = plant_.tissue().grasper_positions();
    if (source_ == GrasperSource::kCommands) {
      hal::ArmCommand cmd;
      if (commands_.take(cmd) && !sim_arm_.write(cmd).is_ok()) ++stats_.rejected;
    } else {
      hal::ArmState measured;
      if (arm_states_.take(measured)) plant_.tissue().set_grasper_positions(measured.position_m);
    }
    changed = changed || plant_.tissue().grasper_positions() != before;
    if (plant_clock_ns_ == 0) plant_clock_ns_ = now_ns - period_ns_;
    const std::int64_t behind = now_ns - plant_clock_ns_;
    if (behind > stats_.max_lag_ns) stats_.max_lag_ns = behind;
    if (behind > period_ns_ && !changed && plant_.tissue().kinetic_energy() < rest_energy_j_) {
      stats_.skipped_ns += behind;  // at rest: time changes nothing
      plant_clock_ns_ = now_ns;
    } else if (behind > 0) {
      const std::int64_t dt = std::min(behind, max_catch_up_ns_);
      if (plant_.advance(dt).is_fail_safe()) stats_.failed = true;
      plant_clock_ns_ += dt;
    }
    ++stats_.steps;
    if (source_ == GrasperSource::kCommands) {
      (void)sim_arm_.read(st);  // fail_safe is carried by the axes' fault bits
      publish = true;
    }
  }
  if (publish) plant_states_.publish(st);
}

bool PlantThread::behind(std::int64_t now_ns) const {
  std::lock_guard<std::mutex> lock(mu_);
  return now_ns - plant_clock_ns_ > period_ns_;
}

namespace {

// The sim plant and its renderer are the lowest priority of the run: on a
// small machine (the HIL VM) the drive emulator and the vision tracker must
// not starve behind them (tq-rt is SCHED_FIFO anyway). Per-thread nice.
void lower_this_thread() noexcept {
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
}

}  // namespace

void PlantThread::run() {
  pthread_setname_np(pthread_self(), "tq-plant");
  lower_this_thread();
  std::int64_t next = clock_.now_ns();
  while (!stop_.load(std::memory_order_acquire)) {
    next += period_ns_;
    const std::int64_t now = clock_.now_ns();
    // Behind (a slow machine): step again at once; start the schedule anew
    // from now instead of bursting once caught up.
    if (now - next > 10 * period_ns_ || behind(now)) {
      next = now;
    } else {
      (void)clock_.sleep_until(next);
    }
    step_once(clock_.now_ns());
  }
}

void PlantThread::start() {
  if (thread_.joinable()) return;
  stop_.store(false, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(mu_);
    plant_clock_ns_ = clock_.now_ns();
  }
  thread_ = std::thread([this] { run(); });
}

void PlantThread::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

bool PlantThread::snapshot(sim::Tissue& out, std::int64_t& stamp_ns, std::uint64_t& epoch) {
  std::lock_guard<std::mutex> lock(mu_);
  if (reset_done_ != reset_requested_.load(std::memory_order_acquire)) return false;
  out = plant_.tissue();  // same grid: the vectors keep their storage
  stamp_ns = plant_clock_ns_;
  epoch = reset_done_;
  return true;
}

PlantStats PlantThread::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

// ---- SimLinkArm ----

SimLinkArm::SimLinkArm(PlantThread& plant, std::int64_t stale_ns) noexcept
    : plant_(plant), stale_ns_(stale_ns) {}

rt::Status SimLinkArm::enable() noexcept {
  enabled_ = true;
  quick_stopped_ = false;
  return rt::Status::ok();
}

rt::Status SimLinkArm::disable() noexcept {
  enabled_ = false;
  return rt::Status::ok();
}

rt::Status SimLinkArm::quick_stop() noexcept {
  quick_stopped_ = true;
  return rt::Status::ok();
}

rt::Status SimLinkArm::read(hal::ArmState& out) noexcept {
  hal::ArmState st;
  const bool fresh = plant_.plant_states().take(st);
  if (fresh) {
    last_ = st;
    have_state_ = true;
  }
  if (!have_state_) return rt::Status::error(rt::Reason::kNotEnabled);
  out = last_;
  bool fault = false;
  for (auto& a : out.axes) {
    a.feedback_fresh = fresh;
    a.enabled = a.enabled && enabled_;
    fault = fault || a.fault;
  }
  if (fault) return rt::Status::fail_safe(rt::Reason::kDeviceFault);
  if (clock_.now_ns() - last_.stamp_ns > stale_ns_)
    return rt::Status::error(rt::Reason::kMissingFeedback);
  return rt::Status::ok();
}

rt::Status SimLinkArm::write(const hal::ArmCommand& cmd) noexcept {
  if (!enabled_ || quick_stopped_) return rt::Status::error(rt::Reason::kNotEnabled);
  const auto& w = plant_.scene().workspace;
  for (const hal::Vec2& p : cmd.position_m) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return rt::Status::error(rt::Reason::kInvalidArgument);
    if (p.x < w.min_m[0] || p.x > w.max_m[0] || p.y < w.min_m[1] || p.y > w.max_m[1])
      return rt::Status::error(rt::Reason::kOutOfRange);
  }
  plant_.commands().publish(cmd);
  return rt::Status::ok();
}

// ---- ArmStateTap ----

rt::Status ArmStateTap::read(hal::ArmState& out) noexcept {
  const rt::Status st = inner_.read(out);
  last_ = out;
  has_state_ = true;
  if (out_ != nullptr) out_->publish(out);
  return st;
}

// ---- PlantCamera ----

PlantCamera::PlantCamera(PlantThread& plant, double fps)
    : plant_(plant),
      frame_ns_(static_cast<std::int64_t>(std::llround(1e9 / fps))),
      snapshot_(plant.scene()),
      renderer_(plant.scene()) {
  if (!renderer_.ok()) {
    throw std::runtime_error(plant.scene().source +
                             ": camera sim: cannot create the OSMesa off-screen context");
  }
}

rt::Status PlantCamera::grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept {
  if (!lowered_ && sequence_ > 0) {  // the vision thread (the first grab is the warm-up)
    lower_this_thread();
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

// ---- PacedCamera ----

PacedCamera::PacedCamera(std::unique_ptr<hal::Camera> inner, double fps)
    : inner_(std::move(inner)), frame_ns_(static_cast<std::int64_t>(std::llround(1e9 / fps))) {}

rt::Status PacedCamera::grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept {
  const std::int64_t now = clock_.now_ns();
  if (next_ns_ == 0 || now - next_ns_ > frame_ns_) next_ns_ = now;
  (void)clock_.sleep_until(next_ns_);
  next_ns_ += frame_ns_;
  const rt::Status st = inner_->grab(buf, info);
  if (st.is_ok()) info.stamp_ns = clock_.now_ns();
  return st;
}

}  // namespace tissueq::cli
