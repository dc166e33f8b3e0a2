#pragma once
// The bring-up of one real-time run (cactus-rt's App is the model): from a
// loaded RunConfig, System builds the arm (CAN drives or the threaded sim
// plant), the camera (sim, v4l2, video, images), the tracker, the controller
// and the realtime executor; run() enables the arm, starts the plant, vision
// and real-time threads in that order, drains the decision records, honours
// the seconds budget and a stop request, then shuts the arm down first, stops
// vision and the plant, and returns what happened (run_result.hpp).
//
// What is built follows the config only: the scene's IDPs and the TTPs' first
// pixels come from its pinhole camera (scene_setup.hpp), so a CAN run builds no
// OSMesa context unless its camera is `sim`, and no plant thread either.
//
// Not real-time: construction and run() allocate and throw
// (std::runtime_error, one line naming the file / field / drive at fault);
// only the controller's cycle on "tq-rt" is, and nothing here runs inside it.
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tissueq/hal/arm.hpp"
#include "tissueq/sim/scene.hpp"
#include "tissueq/system/run_config.hpp"
#include "tissueq/system/run_result.hpp"

namespace tissueq::system {

struct SystemOptions {
  std::string policy;   // greedy: overrides policy.file
  std::string can_log;  // arm can: every CAN frame to this can-utils log file
  // Stop after this long running; > 0 (NaN is refused), infinity (the
  // default) is no budget.
  double seconds = std::numeric_limits<double>::infinity();
  // Your own arm (not owned; it must outlive the System), in place of the
  // config's arm section. It is run as a real arm: each episode starts where
  // it measures itself (within the safety stretch of rest_pose(), else the
  // run stops with error(kOutOfRange)), and a sim camera's plant follows its
  // measured positions. Its cycle calls (read, write, quick_stop) run on
  // "tq-rt" and must be real-time safe (docs/backends.md).
  hal::Arm* arm = nullptr;
  // Train mode: after every whole episode the training's state goes to this
  // file (system/checkpoint.hpp; written on run()'s thread, never on "tq-rt").
  std::string checkpoint;
  // Train mode: continue from this checkpoint file (refused, one line, when it
  // was written for another config, scene or binary).
  std::string resume;
  // The build's identity for the checkpoints' fingerprint (the git revision).
  std::string binary_id;
};

// What a caller is told while run() runs (on run()'s thread).
class SystemObserver {
 public:
  virtual ~SystemObserver() = default;
  // Arm can, once enabled, before any thread starts: what start-up found per
  // drive (CanMaster::describe_interop: identity, PDOs, optional objects absent).
  virtual void drives(const std::vector<std::string>& /*per_axis*/) {}
  // The arm is enabled and the plant, vision and real-time threads run.
  virtual void started(double /*startup_s*/, std::int64_t /*period_ns*/) {}
  // Every 20 ms: the decisions drained so far, of at most `budget`.
  virtual void progress(std::size_t /*decisions*/, std::uint64_t /*budget*/) {}
  // The loop ended; the arm is shut down, vision and plant not yet stopped.
  virtual void stopped() {}
  // A checkpoint of `episodes` whole episodes is about to be written.
  virtual void checkpointing(int /*episodes*/) {}
};

class System {
 public:
  // Loads the scene and the policy, derives the controller's settings and
  // builds every part (the CAN arm is configured, its frame log started; the
  // sim camera renders its first frame). Throws std::runtime_error.
  System(const RunConfig& config, const SystemOptions& options);
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  // Runs once. Throws std::runtime_error when the arm does not start (then
  // nothing else started); otherwise the result says how the run ended.
  const RunResult& run(SystemObserver* observer = nullptr);

  // Stops the run: async-signal-safe (two lock-free atomic stores), callable
  // from any thread or a signal handler, before or during run().
  void request_stop() noexcept;
  // SIGINT and SIGTERM call request_stop() of `system` (sigaction, SA_RESTART)
  // until uninstall_stop_handler().
  static void install_stop_handler(System& system);
  static void uninstall_stop_handler() noexcept;

  const sim::Scene& scene() const noexcept;
  bool train() const noexcept;
  std::int64_t period_ns() const noexcept;
  // Decisions the run makes at most (train: episodes x actions).
  std::uint64_t decision_budget() const noexcept;
  // Whether this run built a plant thread / an OSMesa renderer.
  bool has_plant() const noexcept;
  // The graspers' rest points (robot base frame, m): where an episode starts.
  const std::array<hal::Vec2, rt::kGraspers>& rest_pose() const noexcept;
  bool renders() const noexcept;

 private:
  struct Parts;
  std::unique_ptr<Parts> p_;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace tissueq::system
