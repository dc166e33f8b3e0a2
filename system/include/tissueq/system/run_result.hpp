#pragma once
// What one System::run() (system.hpp) leaves for the caller's outputs
// (`tissueq run`: summary.json, run.csv, plots; docs/run.md). The pointers
// point into the System, which must outlive the result.
#include <cstdint>
#include <string>
#include <vector>

#include "tissueq/control/controller.hpp"
#include "tissueq/control/realtime_executor.hpp"
#include "tissueq/hal_can/can_master.hpp"
#include "tissueq/hal_sim/plant_thread.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/sim/scene.hpp"
#include "tissueq/system/run_config.hpp"
#include "tissueq/vision/vision_loop.hpp"

namespace tissueq::system {

struct RunResult {
  const RunConfig* config = nullptr;
  const sim::Scene* scene = nullptr;  // with the policy section's budget applied
  std::string policy_path;            // greedy: the policy executed
  std::vector<control::DecisionRecord> rows;
  rt::Status ran;  // RealtimeExecutor::run's status
  const control::RealtimeResult* result = nullptr;
  const control::RealtimeConfig* rt_config = nullptr;
  const control::ControllerSummary* summary = nullptr;
  const control::SafetyCounters* safety = nullptr;
  kinematics::Refused refusal{};                // a kJointLimit safe stop: which grasper and limit
  const learning::QLearner* learner = nullptr;  // train: what to save
  int image_width = 0;                          // the camera's frames
  int image_height = 0;
  vision::VisionStats vision;
  hal_sim::PlantStats plant;
  bool has_plant = false;
  const hal_can::CanMaster* can = nullptr;  // arm can
  double success_reward = 0.0;
  double startup_s = 0.0;
  double run_s = 0.0;
  bool interrupted = false;  // request_stop() (SIGINT/SIGTERM)
  bool budget_expired = false;
  bool shutdown_ok = false;
  std::string shutdown_error;
  std::string can_log_path;  // the frame log asked for ("" if none)
  std::string can_log_error;
  std::uint64_t can_log_written = 0;
  std::uint64_t can_log_dropped = 0;
  std::string checkpoint_path;   // SystemOptions::checkpoint ("" if none)
  int checkpoint_episode = -1;   // episodes in the last checkpoint written (-1: none)
  std::string checkpoint_error;  // the last checkpoint write's failure
  double checkpoint_write_ms_max = 0.0;
  std::string resumed_from;  // SystemOptions::resume

  // The loop ended by a safe stop (CycleOutcome::kDeactivate).
  bool fail_safe() const noexcept {
    return result != nullptr && result->outcome == rt::CycleOutcome::kDeactivate;
  }
  bool partial() const noexcept { return interrupted || budget_expired || fail_safe(); }
  // Training finished whole and did not diverge: the weights are worth saving.
  bool policy_complete() const noexcept {
    return config != nullptr && config->policy.mode == PolicyMode::kTrain && !partial() &&
           summary != nullptr && !summary->diverged;
  }
};

}  // namespace tissueq::system
