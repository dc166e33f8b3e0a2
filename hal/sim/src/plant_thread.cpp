#include "tissueq/hal_sim/plant_thread.hpp"

#include <pthread.h>

#include <algorithm>

#include "thread_priority.hpp"

namespace tissueq::hal_sim {

PlantThread::PlantThread(const sim::Scene& scene, GrasperSource source,
                         std::int64_t max_catch_up_ns)
    : plant_(scene),
      source_(source),
      max_catch_up_ns_(max_catch_up_ns),
      period_ns_(plant_.step_ns()) {
  plant_.reset();
  // Every node moving at 10 um/s: 0.5 * m * n * (1e-5)^2.
  const double mass = scene.tissue.node_mass_kg * plant_.tissue().node_count();
  rest_energy_j_ = 0.5 * mass * 1e-10;
  publish_sample();  // so the cycle's first read() has one
}

PlantThread::~PlantThread() {
  stop();
}

std::array<hal::Vec2, rt::kGraspers> PlantThread::home() const noexcept {
  return {plant_.tissue().grasper_home(0), plant_.tissue().grasper_home(1)};
}

void PlantThread::publish_sample() {
  PlantSample s;
  s.grasper_m = plant_.tissue().grasper_positions();
  s.stamp_ns = clock_.now_ns();
  s.failed = plant_.failed();
  samples_.publish(s);
}

void PlantThread::step_once(std::int64_t now_ns) {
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
    if (setpoints_.take(cmd)) {
      // Checked by the SimArm (finite, workspace); one that crossed the
      // plant's failure on the way is dropped.
      if (plant_.failed())
        ++stats_.rejected;
      else
        plant_.tissue().set_grasper_positions(cmd.position_m);
    }
  } else {
    hal::ArmState measured;
    if (arm_states_.take(measured)) plant_.tissue().set_grasper_positions(measured.position_m);
  }
  changed = changed || plant_.tissue().grasper_positions() != before;
  if (plant_clock_ns_ == 0) plant_clock_ns_ = now_ns - period_ns_;
  const std::int64_t lag = now_ns - plant_clock_ns_;
  if (lag > stats_.max_lag_ns) stats_.max_lag_ns = lag;
  if (lag > period_ns_ && !changed && plant_.tissue().kinetic_energy() < rest_energy_j_) {
    stats_.skipped_ns += lag;  // at rest: time changes nothing
    plant_clock_ns_ = now_ns;
  } else if (lag > 0) {
    const std::int64_t dt = std::min(lag, max_catch_up_ns_);
    if (plant_.advance(dt).is_fail_safe()) stats_.failed = true;
    plant_clock_ns_ += dt;
    stats_.simulated_ns += dt;
  }
  ++stats_.steps;
  failed_.store(plant_.failed(), std::memory_order_release);
  if (source_ == GrasperSource::kCommands) publish_sample();
}

bool PlantThread::behind(std::int64_t now_ns) const {
  std::lock_guard<std::mutex> lock(mu_);
  return now_ns - plant_clock_ns_ > period_ns_;
}

void PlantThread::run() {
  pthread_setname_np(pthread_self(), "tq-plant");
  detail::lower_this_thread();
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

}  // namespace tissueq::hal_sim
