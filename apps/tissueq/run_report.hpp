#pragma once
// What `tissueq run` leaves in --out (summary.json, run.csv, error.png or
// reward.png), the closing line, and the exit code (docs/run.md):
//   0  ran, and the arm acknowledged the shutdown (interrupted or --seconds
//      runs too: summary.json has "partial": true)
//   3  a fail-safe stopped the run (fault on stderr and in summary.json)
//   4  the shutdown was not acknowledged (stderr names the drive); wins over 3
//   1  also when the --can-log file could not be written (after a clean run)
// (1 and 2 are the command line's: errors before the run, usage.)
#include <filesystem>
#include <string>
#include <vector>

#include "plant_link.hpp"
#include "run_config.hpp"
#include "tissueq/control/controller.hpp"
#include "tissueq/control/realtime_executor.hpp"
#include "tissueq/hal_can/can_master.hpp"
#include "tissueq/sim/scene.hpp"
#include "tissueq/vision/vision_loop.hpp"

namespace tissueq::cli {

inline constexpr int kExitFailSafe = 3;
inline constexpr int kExitShutdown = 4;

struct RunReport {
  const RunConfig* config = nullptr;
  const sim::Scene* scene = nullptr;
  std::string policy_path;
  std::vector<control::DecisionRecord> rows;
  rt::Status ran;  // RealtimeExecutor::run's status
  const control::RealtimeResult* result = nullptr;
  const control::RealtimeConfig* rt_config = nullptr;
  const control::ControllerSummary* summary = nullptr;
  const control::SafetyCounters* safety = nullptr;
  vision::VisionStats vision;
  PlantStats plant;
  bool has_plant = false;
  const hal_can::CanMaster* can = nullptr;  // arm can
  double success_reward = 0.0;
  double startup_s = 0.0;
  double run_s = 0.0;
  bool interrupted = false;
  bool budget_expired = false;
  bool shutdown_ok = false;
  std::string shutdown_error;
  bool policy_written = false;
  std::string can_log_path;  // --can-log ("" if not asked for)
  std::string can_log_error;
  std::uint64_t can_log_written = 0;
  std::uint64_t can_log_dropped = 0;

  bool fail_safe() const noexcept;
  bool partial() const noexcept { return interrupted || budget_expired || fail_safe(); }
};

// Writes the outputs atomically, prints the closing line (unless quiet) and
// any fault / shutdown failure on stderr; returns the exit code.
int write_run_outputs(const RunReport& r, const std::filesystem::path& out, bool quiet);

}  // namespace tissueq::cli
