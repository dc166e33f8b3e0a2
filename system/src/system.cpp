// System::run and the stop signal (system.hpp).
#include "tissueq/system/system.hpp"

#include <signal.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "system_parts.hpp"

namespace tissueq::system {

namespace {

// The System SIGINT/SIGTERM stop; set between install and uninstall.
std::atomic<System*> g_system{nullptr};
static_assert(std::atomic<System*>::is_always_lock_free);
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int) {
  System* s = g_system.load(std::memory_order_relaxed);
  if (s != nullptr) s->request_stop();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void System::request_stop() noexcept {
  stop_requested_.store(true, std::memory_order_relaxed);
  p_->executor->request_stop();  // one relaxed atomic store
}

void System::install_stop_handler(System& system) {
  g_system.store(&system);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void System::uninstall_stop_handler() noexcept {
  // The handlers stay (a later signal finds no System and does nothing).
  g_system.store(nullptr);
}

const sim::Scene& System::scene() const noexcept {
  return p_->scene;
}
bool System::train() const noexcept {
  return p_->train;
}
std::int64_t System::period_ns() const noexcept {
  return p_->period_ns;
}
bool System::has_plant() const noexcept {
  return p_->plant != nullptr;
}
const std::array<hal::Vec2, rt::kGraspers>& System::rest_pose() const noexcept {
  return p_->limits.rest;
}
bool System::renders() const noexcept {
  return p_->config.camera.backend == CameraBackend::kSim;
}
std::uint64_t System::decision_budget() const noexcept {
  const sim::Scene& s = p_->scene;
  return p_->train ? static_cast<std::uint64_t>(s.training.episodes) *
                         static_cast<std::uint64_t>(s.training.actions_per_episode)
                   : static_cast<std::uint64_t>(p_->cc.test_actions);
}

// What the run leaves for the caller once every thread is stopped.
void System::Parts::collect(rt::Status ran_status, rt::Status off) {
  RunResult& r = result;
  Parts& p = *this;
  r.ran = ran_status;
  r.result = &p.rt_result;
  r.rt_config = &p.rt_config;
  r.summary = &p.controller->summary();
  r.safety = &p.controller->safety().counters();
  r.refusal = p.controller->safety().refused();
  r.learner = p.learner.get();
  r.image_width = p.camera->width();
  r.image_height = p.camera->height();
  r.vision = p.vision->stats();
  if (p.plant) r.plant = p.plant->stats();
  r.has_plant = p.plant != nullptr;
  r.success_reward = p.lc.features.success_reward;
  r.shutdown_ok = off.is_ok();
  if (p.can) {
    r.can = &p.can_arm->master();
    if (!off.is_ok()) r.shutdown_error = p.can_arm->last_error();
  } else if (!off.is_ok()) {
    r.shutdown_error = rt::to_string(off.reason);
  }
}

const RunResult& System::run(SystemObserver* observer) {
  Parts& p = *p_;
  if (p.ran) throw std::runtime_error(p.config.source + ": a System runs once");
  p.ran = true;
  RunResult& r = p.result;
  r.config = &p.config;
  r.scene = &p.scene;
  r.policy_path = p.policy_path;
  const auto t0 = std::chrono::steady_clock::now();
  const rt::Status enabled = p.arm->enable();  // CAN: boot-up, SDO set-up, CiA 402 enable
  r.startup_s = seconds_since(t0);
  if (!enabled.is_ok()) {
    const std::string why = p.can ? p.can_arm->last_error() : rt::to_string(enabled.reason);
    (void)p.arm->disable();
    if (p.can_arm) p.can_arm->set_frame_log(nullptr);
    throw std::runtime_error(p.config.source + ": arm start-up failed: " + why);
  }
  if (p.can && observer != nullptr) {
    std::vector<std::string> lines;
    for (std::size_t a = 0; a < p.can_arm->master().n_axes(); ++a) {
      char line[320];
      p.can_arm->master().describe_interop(a, line, sizeof line);
      lines.emplace_back(line);
    }
    observer->drives(lines);
  }
  if (p.plant) p.plant->start();
  (void)p.vision->start();
  if (observer != nullptr) observer->started(r.startup_s, p.period_ns);

  rt::Status ran = rt::Status::ok();
  std::atomic<bool> done{false};
  const auto t_run = std::chrono::steady_clock::now();
  std::thread waiter([&] {
    ran = p.executor->run(*p.controller, p.rt_result);
    done.store(true, std::memory_order_release);
  });
  control::DecisionRecord rec;
  while (!done.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    p.poll_checkpoint(observer);  // drains the records itself, snapshot first
    if (observer != nullptr) observer->progress(r.rows.size(), decision_budget());
    // RealtimeExecutor::run clears its stop flag when it starts: a request
    // that came before (during the arm's start-up) is passed on again here.
    if (stop_requested_.load(std::memory_order_relaxed)) p.executor->request_stop();
    if (p.options.seconds > 0 && seconds_since(t_run) > p.options.seconds && !r.budget_expired) {
      r.budget_expired = true;
      p.executor->request_stop();
    }
  }
  waiter.join();
  // Shut the drives down first: nothing is sent to them between here and disable().
  const rt::Status off = p.arm->disable();
  r.run_s = seconds_since(t_run);
  if (observer != nullptr) observer->stopped();
  if (p.log_writer) {
    p.can_arm->set_frame_log(nullptr);
    r.can_log_path = p.options.can_log;
    try {
      p.log_writer->stop();  // drains the ring, renames the file onto the log's path
    } catch (const std::exception& e) {
      r.can_log_error = e.what();
    }
    r.can_log_written = p.log_writer->written();
    r.can_log_dropped = p.log_writer->dropped();
  }
  p.vision->stop();
  if (p.plant) p.plant->stop();
  p.poll_checkpoint(observer);  // an episode that ended just before the stop
  while (p.records->pop(rec)) r.rows.push_back(rec);

  p.collect(ran, off);
  r.interrupted = stop_requested_.load(std::memory_order_relaxed);
  return r;
}

}  // namespace tissueq::system
