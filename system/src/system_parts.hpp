#pragma once
// Everything a System owns (private to tissueq::system), declared in the order
// it is built: destroyed in reverse, the executor and controller before the
// arm, the vision loop before its camera and tracker, all before the plant.
#include <memory>
#include <string>

#include "run_hooks.hpp"
#include "tissueq/control/controller.hpp"
#include "tissueq/control/realtime_executor.hpp"
#include "tissueq/hal/arm_state_tap.hpp"
#include "tissueq/hal/camera.hpp"
#include "tissueq/hal_can/can_arm.hpp"
#include "tissueq/hal_can/can_log_writer.hpp"
#include "tissueq/hal_sim/plant_port.hpp"
#include "tissueq/hal_sim/plant_thread.hpp"
#include "tissueq/hal_sim/sim_arm.hpp"
#include "tissueq/learning/policy_file.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/system/checkpoint.hpp"
#include "tissueq/system/run_result.hpp"
#include "tissueq/system/scene_setup.hpp"
#include "tissueq/system/system.hpp"
#include "tissueq/vision/ttp_tracker.hpp"
#include "tissueq/vision/vision_loop.hpp"

namespace tissueq::system {

struct System::Parts {
  RunConfig config;
  SystemOptions options;
  sim::Scene scene;
  bool train = false;
  bool can = false;
  bool external = false;  // options.arm: the caller's own arm
  std::string policy_path;
  SceneGeometry geo;
  std::int64_t period_ns = 0;
  control::ControllerConfig cc;
  control::SafetyLimits limits;
  learning::Policy policy;
  learning::LearnerConfig lc;
  std::unique_ptr<learning::QLearner> learner;
  std::unique_ptr<hal_sim::PlantThread> plant;
  std::unique_ptr<hal::Camera> camera;
  std::unique_ptr<vision::TtpTracker> tracker;
  rt::LatestMailbox<rt::Observation> observations;
  std::unique_ptr<vision::VisionLoop> vision;
  std::unique_ptr<hal_can::CanArm> can_arm;
  std::unique_ptr<hal_can::FrameLog> frame_log;  // 256 KiB: on the heap
  std::unique_ptr<hal_can::CanLogWriter> log_writer;
  std::unique_ptr<hal_sim::ThreadedPlantPort> sim_port;
  std::unique_ptr<hal_sim::SimArm> sim_arm;
  std::unique_ptr<hal::ArmStateTap> tap;
  hal::Arm* arm = nullptr;
  std::unique_ptr<detail::RunHooks> hooks;
  std::unique_ptr<control::Controller::Records> records;
  std::unique_ptr<control::Controller> controller;
  control::RealtimeConfig rt_config;
  std::unique_ptr<control::RealtimeExecutor> executor;
  control::RealtimeResult rt_result;
  RunResult result;
  bool ran = false;
  // Train mode with SystemOptions::checkpoint or ::resume (system_checkpoint.cpp).
  std::uint64_t fingerprint = 0;
  std::unique_ptr<TrainingCheckpoint> resume_from;
  std::unique_ptr<CheckpointTap> checkpoints;

  // system_build.cpp: each builds its part from the ones before.
  void derive();
  void open_learner();
  void open_camera();
  void open_arm();
  void open_controller();
  // system_checkpoint.cpp: loads SystemOptions::resume (after open_learner),
  // then wires the checkpoints into the controller (after open_controller);
  // poll_checkpoint() writes the newest snapshot (run()'s thread).
  void open_checkpoint();
  void wire_checkpoint();
  void poll_checkpoint(SystemObserver* observer);
  // system.cpp: fills `result` from the parts once the run's threads are stopped.
  void collect(rt::Status ran_status, rt::Status off);
};

}  // namespace tissueq::system
