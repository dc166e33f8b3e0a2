// `tissueq run --config F [--out DIR] [--policy P] [--can-log FILE] [--seconds S]`:
// the controller on the realtime executor ("tq-rt") with the arm and camera the
// configuration names (run_config.hpp; docs/run.md). Threads:
//   tq-rt      Controller::cycle: arm read, learner, shaper, safety, arm write
//   tq-vision  camera -> TtpTracker -> LatestMailbox<Observation>
//   tq-plant   the sim plant in wall time (arm sim and/or camera sim)
//   main       drains the decision records, watches --seconds, then shuts down
// SIGINT/SIGTERM: executor.request_stop() (async-signal-safe), then arm.disable().
// Exit codes (docs/run.md): 0 ran and every drive acknowledged the shutdown
// (also when interrupted: summary.json says partial), 1 error before/while
// starting, 2 usage, 3 fail-safe during the run, 4 shutdown not acknowledged.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "plant_link.hpp"
#include "run_config.hpp"
#include "run_hooks.hpp"
#include "run_output.hpp"
#include "run_report.hpp"
#include "sim_session.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/control/realtime_executor.hpp"
#include "tissueq/firmware_if/bus_load.hpp"
#include "tissueq/hal/video/image_sequence_camera.hpp"
#include "tissueq/hal/video/video_capture_camera.hpp"
#include "tissueq/hal_can/can_arm.hpp"
#include "tissueq/hal_can/can_log_writer.hpp"
#include "tissueq/learning/policy_file.hpp"
#include "tissueq/sim/scene_io.hpp"
#include "tissueq/vision/vision_loop.hpp"

namespace tissueq::cli {

namespace {

struct RunOptions {
  std::string config;
  std::string out = "tissueq-run";
  std::string policy;
  std::string can_log;   // arm can: every frame, can-utils log format
  double seconds = 0.0;  // 0: no budget
  bool quiet = false;
};

// The executor the signal handler stops; set while it runs.
std::atomic<control::RealtimeExecutor*> g_executor{nullptr};
volatile sig_atomic_t g_signalled = 0;
static_assert(std::atomic<control::RealtimeExecutor*>::is_always_lock_free);

extern "C" void on_stop_signal(int) {
  g_signalled = 1;
  control::RealtimeExecutor* ex = g_executor.load(std::memory_order_relaxed);
  if (ex != nullptr) ex->request_stop();  // one relaxed atomic store
}

void install_stop_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::unique_ptr<hal::Camera> open_camera(const RunConfig& cfg, PlantThread* plant) {
  const CameraSection& c = cfg.camera;
  if (c.backend == CameraBackend::kSim) return std::make_unique<PlantCamera>(*plant, c.fps);
  if (c.backend == CameraBackend::kImages) {
    auto cam = std::make_unique<hal::video::ImageSequenceCamera>();
    if (!cam->open(c.source, c.fps).is_ok())
      throw std::runtime_error(cfg.source + ": camera.path: " + cam->last_error());
    return std::make_unique<PacedCamera>(std::move(cam), c.fps);
  }
  auto cam = std::make_unique<hal::video::VideoCaptureCamera>();
  if (!cam->open(c.source).is_ok())
    throw std::runtime_error(cfg.source + ": camera." +
                             (c.backend == CameraBackend::kV4l2 ? "device: " : "path: ") +
                             c.source + ": cannot be opened");
  if (c.backend == CameraBackend::kVideo)
    return std::make_unique<PacedCamera>(std::move(cam), c.fps);
  return cam;  // a device: frames come at its own rate, stamped on CLOCK_MONOTONIC
}

// What start-up found per drive: identity, the PDOs used, optional objects
// absent (e.g. no 0x1016: the drive does not supervise this controller).
void print_interop(const hal_can::CanArm& arm) {
  for (std::size_t a = 0; a < hal::kAxes; ++a) {
    char line[320];
    arm.master().describe_interop(a, line, sizeof line);
    std::fprintf(stderr, "run: arm %s\n", line);
  }
}

int run_run(const RunOptions& o) {
  const RunConfig cfg = load_run_config(o.config);
  sim::Scene scene = sim::load_scene(cfg.scene);
  const bool train = cfg.policy.mode == PolicyMode::kTrain;
  const std::string policy_path = o.policy.empty() ? cfg.policy.file : o.policy;
  if (!train && policy_path.empty())
    throw UsageError("--policy: mode greedy needs a policy (--policy or policy.file in " +
                     o.config + ")");
  if (o.seconds < 0) throw UsageError("--seconds: must be >= 0");
  if (!o.can_log.empty() && cfg.arm.backend != ArmBackend::kCan)
    throw UsageError("--can-log: only with arm backend can (" + o.config + " has sim)");
  if (train) {
    if (cfg.policy.episodes > 0) scene.training.episodes = cfg.policy.episodes;
    if (cfg.policy.actions > 0) scene.training.actions_per_episode = cfg.policy.actions;
  }
  const bool can = cfg.arm.backend == ArmBackend::kCan;
  if (can) {
    const auto load =
        firmware_if::bus_load(hal::kAxes, 1e6 / cfg.arm.can.period_us, cfg.arm.can.bitrate);
    std::printf("run: %s: %s\n", cfg.arm.iface.c_str(), load.message);
    if (!load.fits) throw std::runtime_error(o.config + ": arm.period_us: " + load.message);
  }
  apps::ensure_dir(o.out);
  const std::filesystem::path out(o.out);

  // The scene's reference session: IDPs, the TTPs' initial pixels, and the
  // controller's and safety's settings exactly as `tissueq train/test` use them.
  SimSession ref(scene);
  control::ControllerConfig cc = ref.controller_config(train);
  control::SafetyLimits limits = ref.safety_limits();
  const std::int64_t period_ns = cfg.realtime.period_us != 0
                                     ? std::int64_t{cfg.realtime.period_us} * 1000
                                     : ref.plant().step_ns();
  const double period_s = static_cast<double>(period_ns) * 1e-9;
  cc.shaper = control::limits_for_move(cc.step_m, cc.move_s, period_s);
  limits.max_step_m = 1.5 * cc.shaper.max_speed_m_s * period_s;
  if (!train && cfg.policy.actions > 0) cc.test_actions = cfg.policy.actions;
  cc.observation_timeout_ns =
      static_cast<std::int64_t>(std::llround(cfg.camera.observation_timeout_s * 1e9));
  if (cfg.camera.initial_ttp_px) {
    for (std::size_t t = 0; t < 2; ++t)
      cc.initial_ttp_px[t] = {(*cfg.camera.initial_ttp_px)[t][0],
                              (*cfg.camera.initial_ttp_px)[t][1]};
  }

  // The learner: the policy's weights (greedy) or a fresh one (train).
  learning::Policy policy;
  learning::LearnerConfig lc;
  if (train) {
    lc = learner_config_for(scene, cfg.policy.seed);
  } else {
    policy = learning::load_policy(policy_path);
    lc = learning::config_for(policy, learner_config_for(scene, policy.training.seed));
  }
  learning::QLearner learner(lc);
  if (!train) learner.set_weights(policy.weights);

  // Plant thread (arm sim or camera sim), arm, camera, tracker.
  std::unique_ptr<PlantThread> plant;
  if (!can || cfg.camera.backend == CameraBackend::kSim)
    plant = std::make_unique<PlantThread>(
        scene, can ? GrasperSource::kArmState : GrasperSource::kCommands);
  std::unique_ptr<hal::Camera> camera = open_camera(cfg, plant.get());
  if (!train && policy.training.image_width != 0 &&
      (policy.training.image_width != camera->width() ||
       policy.training.image_height != camera->height())) {
    throw std::runtime_error(policy_path + ": training.image: trained for " +
                             std::to_string(policy.training.image_width) + "x" +
                             std::to_string(policy.training.image_height) +
                             " images, the camera gives " + std::to_string(camera->width()) + "x" +
                             std::to_string(camera->height()));
  }
  vision::TrackerConfig tc;
  tc.assign.min_area_fraction = cfg.tracker.min_area_fraction;
  tc.assign.min_fill_fraction = cfg.tracker.min_fill_fraction;
  tc.assign.has_initial = true;
  for (std::size_t t = 0; t < 2; ++t) tc.assign.initial_px[t] = cc.initial_ttp_px[t];
  vision::TtpTracker tracker(tc);
  if (!tracker.configure(camera->width(), camera->height()).is_ok())
    throw std::runtime_error(o.config + ": tracker: " + tracker.last_error());
  if (cfg.camera.backend == CameraBackend::kSim) {
    // One frame now: the first render compiles Mesa's shaders (seconds under
    // qemu), which must not count against the observation timeout.
    std::vector<std::uint8_t> px(static_cast<std::size_t>(camera->width()) *
                                 static_cast<std::size_t>(camera->height()) * 3U);
    hal::FrameBuffer fb;
    fb.data = px.data();
    fb.capacity = px.size();
    hal::FrameInfo fi;
    (void)camera->grab(fb, fi);
  }
  rt::LatestMailbox<rt::Observation> observations;
  vision::VisionLoop vision(*camera, tracker, observations);

  std::unique_ptr<hal_can::CanArm> can_arm;
  std::unique_ptr<hal_can::FrameLog> frame_log;  // 256 KiB: on the heap
  std::unique_ptr<hal_can::CanLogWriter> log_writer;
  std::unique_ptr<SimLinkArm> sim_arm;
  std::unique_ptr<ArmStateTap> tap;
  hal::Arm* arm = nullptr;
  if (can) {
    can_arm = std::make_unique<hal_can::CanArm>();
    if (!can_arm->configure(cfg.arm.iface.c_str(), cfg.arm.can).is_ok())
      throw std::runtime_error(o.config + ": arm: " + cfg.arm.iface + ": " + can_arm->last_error());
    if (!o.can_log.empty()) {
      // From the start-up on: the SDO set-up and the shutdown are in the log too.
      frame_log = std::make_unique<hal_can::FrameLog>();
      log_writer = std::make_unique<hal_can::CanLogWriter>(*frame_log, cfg.arm.iface, o.can_log);
      log_writer->start();
      can_arm->set_frame_log(frame_log.get());
    }
    tap = std::make_unique<ArmStateTap>(*can_arm, plant ? &plant->arm_states() : nullptr);
    arm = tap.get();
  } else {
    sim_arm = std::make_unique<SimLinkArm>(*plant);
    arm = sim_arm.get();
  }
  RunHooks hooks(can ? nullptr : plant.get(), tap.get(), limits);
  auto records = std::make_unique<control::Controller::Records>();
  control::Controller ctl(*arm, observations, learner, hooks, *records);
  if (!ctl.configure(cc, limits).is_ok())
    throw std::runtime_error(o.config + ": the controller refused the scene's settings at period " +
                             std::to_string(period_ns / 1000) + " us");

  control::RealtimeConfig rc;
  rc.period_ns = period_ns;
  rc.priority = cfg.realtime.priority;
  rc.cpu = cfg.realtime.cpu;
  rc.lock_memory = cfg.realtime.lock_memory;
  rc.require_realtime = cfg.realtime.require_realtime;
  control::RealtimeExecutor ex(rc);

  install_stop_handler();
  g_executor.store(&ex);
  RunReport rep;
  rep.config = &cfg;
  rep.scene = &scene;
  rep.policy_path = policy_path;
  const auto t0 = std::chrono::steady_clock::now();
  const rt::Status enabled = arm->enable();  // CAN: boot-up, SDO set-up, CiA 402 enable
  rep.startup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!enabled.is_ok()) {
    const std::string why = can ? can_arm->last_error() : rt::to_string(enabled.reason);
    (void)arm->disable();
    g_executor.store(nullptr);
    if (can_arm) can_arm->set_frame_log(nullptr);
    throw std::runtime_error(o.config + ": arm start-up failed: " + why);
  }
  if (can_arm) print_interop(*can_arm);
  if (plant) plant->start();
  (void)vision.start();
  // Scripts wait for this line before they interrupt a run.
  std::printf("run: %s arm enabled in %.2f s; running at %lld us\n", to_string(cfg.arm.backend),
              rep.startup_s, static_cast<long long>(period_ns / 1000));
  std::fflush(stdout);

  control::RealtimeResult result;
  rt::Status ran = rt::Status::ok();
  std::atomic<bool> done{false};
  const auto t_run = std::chrono::steady_clock::now();
  std::thread waiter([&] {
    ran = ex.run(ctl, result);
    done.store(true, std::memory_order_release);
  });
  const std::uint64_t total =
      train ? static_cast<std::uint64_t>(scene.training.episodes) *
                  static_cast<std::uint64_t>(scene.training.actions_per_episode)
            : static_cast<std::uint64_t>(cc.test_actions);
  apps::ProgressBar bar("run " + scene.name, total);
  control::DecisionRecord rec;
  while (!done.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    while (records->pop(rec)) rep.rows.push_back(rec);
    bar.update(rep.rows.size());
    // RealtimeExecutor::run clears its stop flag when it starts: a signal that
    // came before (during the arm's start-up) is passed on again here.
    if (g_signalled != 0) ex.request_stop();
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
    if (o.seconds > 0 && t > o.seconds && !rep.budget_expired) {
      rep.budget_expired = true;
      ex.request_stop();
    }
  }
  waiter.join();
  g_executor.store(nullptr);
  // Shut the drives down first: nothing is sent to them between here and disable().
  const rt::Status off = arm->disable();
  rep.run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
  if (log_writer) {
    can_arm->set_frame_log(nullptr);
    rep.can_log_path = o.can_log;
    try {
      log_writer->stop();  // drains the ring, renames the file onto --can-log
    } catch (const std::exception& e) {
      rep.can_log_error = e.what();
    }
    rep.can_log_written = log_writer->written();
    rep.can_log_dropped = log_writer->dropped();
  }
  vision.stop();
  if (plant) plant->stop();
  bar.finish();
  while (records->pop(rec)) rep.rows.push_back(rec);

  rep.ran = ran;
  rep.result = &result;
  rep.rt_config = &rc;
  rep.summary = &ctl.summary();
  rep.safety = &ctl.safety().counters();
  rep.vision = vision.stats();
  if (plant) rep.plant = plant->stats();
  rep.has_plant = plant != nullptr;
  rep.interrupted = g_signalled != 0;
  rep.success_reward = lc.features.success_reward;
  rep.shutdown_ok = off.is_ok();
  if (can) {
    rep.can = &can_arm->master();
    if (!off.is_ok()) rep.shutdown_error = can_arm->last_error();
  } else if (!off.is_ok()) {
    rep.shutdown_error = rt::to_string(off.reason);
  }
  if (train && !rep.partial() && !ctl.summary().diverged) {
    learning::save_policy(
        out / "policy.json",
        learning::policy_of(learner, {scene.name, cfg.policy.seed, scene.training.episodes,
                                      scene.training.actions_per_episode, git_revision(),
                                      camera->width(), camera->height()}));
    rep.policy_written = true;
  }
  return write_run_outputs(rep, out, o.quiet);
}

}  // namespace

void register_run(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* sub = root.add_subcommand(
      "run", "Run the controller in real time on the arm and camera a configuration names");
  sub->add_option("--config", o->config, "run configuration (YAML, see docs/run.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "output folder (default tissueq-run)");
  sub->add_option("--policy", o->policy, "policy.json to execute (overrides policy.file)")
      ->check(CLI::ExistingFile);
  sub->add_option(
      "--can-log", o->can_log,
      "arm can: record every CAN frame in can-utils' log format (canplayer replays it)");
  sub->add_option("--seconds", o->seconds, "stop after this many seconds of running (partial)");
  sub->add_flag("--quiet", o->quiet, "no closing line");
  reg.add(sub, [o] { return run_run(*o); });
}

}  // namespace tissueq::cli
