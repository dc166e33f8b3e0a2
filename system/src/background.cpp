// Background (background.hpp): the plant, vision and log threads of a sim run.
#include "tissueq/system/background.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "sim_vision.hpp"
#include "thread_affinity.hpp"
#include "tissueq/hal_can/can_log_writer.hpp"
#include "tissueq/hal_sim/plant_camera.hpp"
#include "tissueq/hal_sim/plant_thread.hpp"
#include "tissueq/rt/mailbox.hpp"
#include "tissueq/rt/observation.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/system/scene_setup.hpp"
#include "tissueq/vision/ttp_tracker.hpp"
#include "tissueq/vision/vision_loop.hpp"

namespace tissueq::system {

std::optional<BackgroundKind> background_from_string(std::string_view s) noexcept {
  for (BackgroundKind k :
       {BackgroundKind::kNone, BackgroundKind::kSim, BackgroundKind::kVision, BackgroundKind::kAll})
    if (s == to_string(k)) return k;
  return std::nullopt;
}

const char* to_string(BackgroundKind k) noexcept {
  switch (k) {
    case BackgroundKind::kNone:
      return "none";
    case BackgroundKind::kSim:
      return "sim";
    case BackgroundKind::kVision:
      return "vision";
    case BackgroundKind::kAll:
      return "all";
  }
  return "?";
}

namespace {

std::string temp_log_path() {
  return (std::filesystem::temp_directory_path() /
          ("tissueq-bench-" + std::to_string(::getpid()) + ".log"))
      .string();
}

}  // namespace

struct Background::Parts {
  RunConfig config;
  BackgroundOptions options;
  sim::Scene scene;
  std::unique_ptr<hal_sim::PlantThread> plant;
  std::unique_ptr<hal_sim::ThreadedPlantPort> port;
  std::unique_ptr<hal_sim::PlantCamera> camera;
  std::unique_ptr<vision::TtpTracker> tracker;
  rt::LatestMailbox<rt::Observation> observations;
  std::unique_ptr<vision::VisionLoop> vision;
  std::unique_ptr<hal_can::FrameLog> frame_log;
  std::unique_ptr<hal_can::CanLogWriter> log_writer;
  std::array<hal::Vec2, rt::kGraspers> home{};
  rt::Observation last_obs{};
  hal_sim::PlantSample last_sample{};
  std::uint64_t cycles = 0;
  bool running = false;
  std::chrono::steady_clock::time_point t_start{}, t_stop{};
  hal_sim::PlantStats plant_at_start{};

  bool steps_plant() const {
    return options.kind == BackgroundKind::kSim || options.kind == BackgroundKind::kAll;
  }
  bool tracks() const {
    return options.kind == BackgroundKind::kVision || options.kind == BackgroundKind::kAll;
  }
  void build();
};

void Background::Parts::build() {
  scene = load_scene(config.scene);
  plant = std::make_unique<hal_sim::PlantThread>(scene, hal_sim::GrasperSource::kCommands);
  port = std::make_unique<hal_sim::ThreadedPlantPort>(*plant);
  home = plant->home();
  if (tracks()) {
    camera = detail::open_plant_camera(*plant, config.camera.fps, scene.source);
    tracker = detail::open_tracker(config, scene_geometry(scene).initial_ttp_px, camera->width(),
                                   camera->height());
    detail::render_first_frame(*camera);
    vision = std::make_unique<vision::VisionLoop>(*camera, *tracker, observations);
  }
  if (options.kind == BackgroundKind::kAll) {
    if (options.log_path.empty()) options.log_path = temp_log_path();
    frame_log = std::make_unique<hal_can::FrameLog>();
    log_writer = std::make_unique<hal_can::CanLogWriter>(*frame_log, "vcan0", options.log_path);
  }
}

Background::Background(const RunConfig& config, const BackgroundOptions& options)
    : p_(std::make_unique<Parts>()) {
  p_->config = config;
  p_->options = options;
  if (options.kind == BackgroundKind::kNone) return;
  if (config.arm.backend != ArmBackend::kSim || config.camera.backend != CameraBackend::kSim)
    throw std::runtime_error(config.source + ": background: needs arm sim and camera sim");
  if (options.frames_per_cycle < 0 || options.frames_per_cycle > 64)
    throw std::runtime_error("background: frames_per_cycle: 0..64");
  const detail::ScopedAffinity on(options.cpus);  // OSMesa's context and its threads too
  p_->build();
}

Background::~Background() {
  try {
    stop();
  } catch (const std::exception&) {
    // The log file could not be written: nothing to report from a destructor
    // (stop() called by the owner throws it instead).
  }
}

BackgroundKind Background::kind() const noexcept {
  return p_->options.kind;
}

void Background::start() {
  Parts& p = *p_;
  if (p.running || p.options.kind == BackgroundKind::kNone) return;
  const detail::ScopedAffinity on(p.options.cpus);
  p.plant_at_start = p.plant->stats();
  if (p.steps_plant()) p.plant->start();
  if (p.tracks() && !p.vision->start().is_ok())
    throw std::runtime_error("background: the vision thread did not start");
  if (p.log_writer) p.log_writer->start();
  p.t_start = std::chrono::steady_clock::now();
  p.running = true;
}

void Background::stop() {
  Parts& p = *p_;
  if (!p.running) return;
  p.running = false;
  p.t_stop = std::chrono::steady_clock::now();
  if (p.vision) p.vision->stop();
  if (p.plant) p.plant->stop();
  if (p.log_writer) {
    p.log_writer->stop();
    if (p.options.log_path == temp_log_path()) std::filesystem::remove(p.options.log_path);
  }
}

BackgroundThroughput Background::throughput() const {
  const Parts& p = *p_;
  BackgroundThroughput t;
  if (p.options.kind == BackgroundKind::kNone) return t;
  const auto end = p.running ? std::chrono::steady_clock::now() : p.t_stop;
  t.seconds = std::chrono::duration<double>(end - p.t_start).count();
  if (p.vision) {
    const vision::VisionStats v = p.vision->stats();
    t.frames = v.frames;
    t.tracker_errors = v.tracker_errors;
    t.frames_per_s = t.seconds > 0 ? static_cast<double>(v.frames) / t.seconds : 0;
  }
  const hal_sim::PlantStats s = p.plant->stats();
  t.plant_steps = s.steps - p.plant_at_start.steps;
  const auto advanced = static_cast<double>(s.simulated_ns - p.plant_at_start.simulated_ns +
                                            s.skipped_ns - p.plant_at_start.skipped_ns);
  t.plant_real_time_factor = t.seconds > 0 && p.steps_plant() ? advanced * 1e-9 / t.seconds : 0;
  t.plant_max_lag_ms = static_cast<double>(s.max_lag_ns) * 1e-6;
  if (p.log_writer) {
    t.log_written = p.log_writer->written();
    t.log_dropped = p.log_writer->dropped();
  }
  return t;
}

void Background::cycle_io(std::int64_t now_ns) noexcept {
  Parts& p = *p_;
  if (p.options.kind == BackgroundKind::kNone) return;
  (void)p.observations.take(p.last_obs);
  (void)p.port->sample(p.last_sample);
  // +-1 mm in x with a 2 s period, the two graspers in opposition.
  const double phase = static_cast<double>(now_ns % 2'000'000'000) * (M_PI / 1e9);
  const double dx = 1e-3 * std::sin(phase);
  std::array<hal::Vec2, rt::kGraspers> target = p.home;
  target[0].x += dx;
  target[1].x -= dx;
  p.port->move_graspers(target);
  if (!p.frame_log) return;
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  hal_can::LoggedFrame f;
  f.realtime_us = static_cast<std::uint64_t>(ts.tv_sec) * 1000000u +
                  static_cast<std::uint64_t>(ts.tv_nsec / 1000);
  f.frame.id = 0x80;  // SYNC, then the RPDO1s and TPDO1s of four drives
  for (int i = 0; i < p.options.frames_per_cycle; ++i) {
    f.tx = i < 5;
    f.frame.len = i == 0 ? 0 : 8;
    f.frame.id = i == 0 ? 0x80u
                        : (i < 5 ? 0x200u + static_cast<std::uint32_t>(i)
                                 : 0x180u + static_cast<std::uint32_t>(i - 4));
    f.frame.data[0] = static_cast<std::uint8_t>(p.cycles);
    (void)p.frame_log->push(f);
  }
  ++p.cycles;
}

}  // namespace tissueq::system
