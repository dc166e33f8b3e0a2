// System's construction (system.hpp): the parts in order, each error one line.
#include <sched.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "sim_vision.hpp"
#include "system_parts.hpp"
#include "tissueq/hal/video/image_sequence_camera.hpp"
#include "tissueq/hal/video/paced_camera.hpp"
#include "tissueq/hal/video/video_capture_camera.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::system {

namespace {

// realtime.cpu must be one this process may run on: else the executor's
// pinning would be refused only in summary.json, after the arm was enabled.
void check_cpu(const RunConfig& c) {
  if (c.realtime.cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return;  // cannot know: the executor says
  if (c.realtime.cpu < CPU_SETSIZE && CPU_ISSET(c.realtime.cpu, &set)) return;
  // "0-3,6": the allowed CPUs as ranges (snprintf: GCC 12 warns falsely on
  // chains of std::string +).
  std::string allowed;
  for (int k = 0; k < CPU_SETSIZE; ++k) {
    if (!CPU_ISSET(k, &set) || (k > 0 && CPU_ISSET(k - 1, &set))) continue;
    int end = k;
    while (end + 1 < CPU_SETSIZE && CPU_ISSET(end + 1, &set)) ++end;
    char range[32];
    if (end > k)
      std::snprintf(range, sizeof range, "%s%d-%d", allowed.empty() ? "" : ",", k, end);
    else
      std::snprintf(range, sizeof range, "%s%d", allowed.empty() ? "" : ",", k);
    allowed += range;
  }
  char what[256];
  std::snprintf(what, sizeof what, "CPU %d is not one this process may run on (CPUs %s)",
                c.realtime.cpu, allowed.c_str());
  fail_at_field(c.source, c.lines, "realtime.cpu", what);
}

// camera.initial_ttp_px must lie inside the camera's image.
void check_initial_px(const RunConfig& c, int width, int height) {
  if (!c.camera.initial_ttp_px) return;
  for (std::size_t t = 0; t < rt::kTtps; ++t) {
    const auto& p = (*c.camera.initial_ttp_px)[t];
    if (p[0] >= 0 && p[0] <= width - 1 && p[1] >= 0 && p[1] <= height - 1) continue;
    char what[160];
    std::snprintf(what, sizeof what, "(%g, %g) is outside the camera's %d x %d image", p[0], p[1],
                  width, height);
    fail_at_field(c.source, c.lines, "camera.initial_ttp_px[" + std::to_string(t) + "]", what);
  }
}

}  // namespace

// The controller's and safety's settings exactly as `tissueq train/test` use
// them, at this run's period, and what the config says of the camera.
void System::Parts::derive() {
  train = config.policy.mode == PolicyMode::kTrain;
  external = options.arm != nullptr;
  can = !external && config.arm.backend == ArmBackend::kCan;
  policy_path = options.policy.empty() ? config.policy.file : options.policy;
  check_cpu(config);
  if (!train && policy_path.empty())
    throw std::runtime_error(config.source + ": policy.file: mode greedy needs a policy");
  if (train) {
    if (config.policy.episodes) scene.training.episodes = *config.policy.episodes;
    if (config.policy.actions) scene.training.actions_per_episode = *config.policy.actions;
  }
  geo = scene_geometry(scene);
  period_ns = config.realtime.period_us ? std::int64_t{*config.realtime.period_us} * 1000
                                        : geo.plant_step_ns;
  cc = controller_config(scene, geo, train, period_ns);
  limits = safety_limits(scene, geo, cc.shaper);
  if (can) {
    // The supervisor gains the instruments' joint limits (cartesian: none).
    limits.kinematics = config.arm.can.kinematics;
    limits.joint_rate_period_s = static_cast<double>(period_ns) * 1e-9;
  }
  if (!train && config.policy.actions) cc.test_actions = *config.policy.actions;
  cc.observation_timeout_ns =
      static_cast<std::int64_t>(std::llround(config.camera.observation_timeout_s * 1e9));
  if (config.camera.initial_ttp_px) {
    for (std::size_t t = 0; t < rt::kTtps; ++t)
      cc.initial_ttp_px[t] = {(*config.camera.initial_ttp_px)[t][0],
                              (*config.camera.initial_ttp_px)[t][1]};
  }
}

// The learner: the policy's weights (greedy) or a fresh one (train).
void System::Parts::open_learner() {
  if (train) {
    lc = learner_config(scene, config.policy.seed);
  } else {
    policy = learning::load_policy(policy_path);
    lc = learning::config_for(policy, learner_config(scene, policy.training.seed));
  }
  learner = std::make_unique<learning::QLearner>(lc);
  if (!train) learner->set_weights(policy.weights);
}

// The plant thread (arm sim, or camera sim: a plant watching the arm), the
// camera and the tracker.
void System::Parts::open_camera() {
  const CameraSection& c = config.camera;
  const bool sim_camera = c.backend == CameraBackend::kSim;
  const bool real_arm = can || external;  // the plant follows its measured positions
  if (!real_arm || sim_camera)
    plant = std::make_unique<hal_sim::PlantThread>(
        scene, real_arm ? hal_sim::GrasperSource::kArmState : hal_sim::GrasperSource::kCommands);
  if (sim_camera) {
    camera = detail::open_plant_camera(*plant, c.fps, scene.source);
  } else if (c.backend == CameraBackend::kImages) {
    auto cam = std::make_unique<hal::video::ImageSequenceCamera>();
    if (!cam->open(c.source, c.fps).is_ok())
      throw std::runtime_error(config.source + ": camera.path: " + cam->last_error());
    camera = std::make_unique<hal::video::PacedCamera>(std::move(cam), c.fps);
  } else {
    auto cam = std::make_unique<hal::video::VideoCaptureCamera>();
    if (!cam->open(c.source).is_ok())
      throw std::runtime_error(config.source + ": camera." +
                               (c.backend == CameraBackend::kV4l2 ? "device: " : "path: ") +
                               c.source + ": cannot be opened");
    // A device's frames come at its own rate, stamped on CLOCK_MONOTONIC.
    if (c.backend == CameraBackend::kVideo)
      camera = std::make_unique<hal::video::PacedCamera>(std::move(cam), c.fps);
    else
      camera = std::move(cam);
  }
  check_initial_px(config, camera->width(), camera->height());
  if (!train)
    check_policy_image(policy, policy_path, camera->width(), camera->height(), "the camera");
  tracker = detail::open_tracker(config, cc.initial_ttp_px, camera->width(), camera->height());
  if (sim_camera) detail::render_first_frame(*camera);
  vision = std::make_unique<vision::VisionLoop>(*camera, *tracker, observations);
}

// The arm: the caller's own or CAN drives, behind a tap that shows the plant
// where they are, or the one SimArm over the plant thread's port.
void System::Parts::open_arm() {
  if (external) {
    tap = std::make_unique<hal::ArmStateTap>(*options.arm, plant ? &plant->arm_states() : nullptr);
    arm = tap.get();
    return;
  }
  if (!can) {
    sim_port = std::make_unique<hal_sim::ThreadedPlantPort>(*plant);
    sim_arm =
        std::make_unique<hal_sim::SimArm>(*sim_port, 100'000'000, sim::scene_kinematics(scene));
    arm = sim_arm.get();
    return;
  }
  can_arm = std::make_unique<hal_can::CanArm>();
  if (!can_arm->configure(config.arm.iface.c_str(), config.arm.can).is_ok())
    throw std::runtime_error(config.source + ": arm: " + config.arm.iface + ": " +
                             can_arm->last_error());
  if (!options.can_log.empty()) {
    // From the start-up on: the SDO set-up and the shutdown are in the log too.
    frame_log = std::make_unique<hal_can::FrameLog>();
    log_writer =
        std::make_unique<hal_can::CanLogWriter>(*frame_log, config.arm.iface, options.can_log);
    log_writer->start();
    can_arm->set_frame_log(frame_log.get());
  }
  tap = std::make_unique<hal::ArmStateTap>(*can_arm, plant ? &plant->arm_states() : nullptr);
  arm = tap.get();
}

void System::Parts::open_controller() {
  hooks = std::make_unique<detail::RunHooks>(tap ? nullptr : plant.get(), tap.get(), limits);
  records = std::make_unique<control::Controller::Records>();
  controller =
      std::make_unique<control::Controller>(*arm, observations, *learner, *hooks, *records);
  if (!controller->configure(cc, limits).is_ok())
    throw std::runtime_error(config.source +
                             ": the controller refused the scene's settings at period " +
                             std::to_string(period_ns / 1000) + " us");
  rt_config.period_ns = period_ns;
  rt_config.priority = config.realtime.priority;
  rt_config.cpu = config.realtime.cpu;
  rt_config.lock_memory = config.realtime.lock_memory;
  rt_config.require_realtime = config.realtime.require_realtime;
  executor = std::make_unique<control::RealtimeExecutor>(rt_config);
}

System::System(const RunConfig& config, const SystemOptions& options)
    : p_(std::make_unique<Parts>()) {
  if (!(options.seconds > 0))  // NaN too
    throw ConfigError("SystemOptions.seconds: must be > 0 (infinity: no budget)");
  p_->config = config;
  p_->options = options;
  p_->scene = load_scene(config.scene);
  p_->derive();
  p_->open_learner();
  p_->open_checkpoint();
  p_->open_camera();
  p_->open_arm();
  p_->open_controller();
  p_->wire_checkpoint();
}

System::~System() {
  uninstall_stop_handler();
  if (p_ && p_->can_arm) p_->can_arm->set_frame_log(nullptr);
}

}  // namespace tissueq::system
