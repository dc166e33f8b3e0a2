#pragma once
// The background of a `tissueq run` on the simulated plant, without its
// controller: what the real-time loop shares the machine with (`tissueq bench
// loop --background ...`, docs/timing.md). Built from a run configuration with
// arm sim and camera sim (configs/sim-c1.yaml), from the same library parts
// System builds, in the same way:
//   sim     the plant thread "tq-plant" (hal_sim::PlantThread, nice 10)
//           stepping the scene's tissue every 1 ms in wall time, its graspers
//           driven by the cycle through hal_sim::ThreadedPlantPort;
//   vision  hal_sim::PlantCamera rendering the plant with OSMesa (llvmpipe) at
//           camera.fps, vision::TtpTracker on every frame, published through a
//           LatestMailbox ("tq-vision"); the plant is built but not stepped;
//   all     both, plus the run's log writer: hal_can::CanLogWriter draining a
//           FrameLog into a can-utils log file (the `--can-log` of a CAN run),
//           fed by the cycle with frames_per_cycle frames (10: a 4-axis bus).
// cycle_io() is what the cycle does with the background each period: take the
// newest observation, take the plant's sample, send the graspers' setpoint (a
// +-1 mm, 2 s sway around their rest points, so the plant never rests and
// never skips a step) and log the frames.
//
// Not real-time: construction (renders the first frame), start(), stop() and
// throughput() allocate and throw std::runtime_error; cycle_io() is
// real-time safe.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tissueq/system/run_config.hpp"

namespace tissueq::system {

enum class BackgroundKind : std::uint8_t { kNone, kSim, kVision, kAll };

// "none", "sim", "vision", "all"; nullopt for anything else.
std::optional<BackgroundKind> background_from_string(std::string_view s) noexcept;
const char* to_string(BackgroundKind k) noexcept;

struct BackgroundOptions {
  BackgroundKind kind = BackgroundKind::kAll;
  int frames_per_cycle = 10;  // log records the cycle pushes (kAll)
  // The log writer's file; empty: a temporary file, removed by stop().
  std::string log_path;
  // CPUs the background's threads (and every thread they create: OpenCV's
  // pool) may run on; empty: inherited from the caller (no restriction).
  std::vector<int> cpus;
};

// What the background got done while it ran (a fix that starves it shows here).
struct BackgroundThroughput {
  double seconds = 0;        // start() to stop() (or to now)
  std::uint64_t frames = 0;  // rendered and tracked
  double frames_per_s = 0;
  std::uint64_t tracker_errors = 0;
  std::uint64_t plant_steps = 0;
  // Plant time advanced (plus time skipped at rest) over wall time: 1 when the
  // plant keeps up, below 1 when it is starved.
  double plant_real_time_factor = 0;
  double plant_max_lag_ms = 0;
  std::uint64_t log_written = 0;
  std::uint64_t log_dropped = 0;
};

class Background {
 public:
  // Throws std::runtime_error (one line) when the config is not arm sim and
  // camera sim, or the OSMesa context cannot be made.
  Background(const RunConfig& config, const BackgroundOptions& options);
  ~Background();  // stops (a log write error is then dropped: call stop() to see it)
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  void start();  // starts the threads of the kind; no-op for kNone or when running
  void stop();   // joins them; the log file is written (and removed if temporary);
                 // throws std::runtime_error (naming the file) if it could not be
  BackgroundThroughput throughput() const;
  BackgroundKind kind() const noexcept;

  // The cycle's exchanges with the background at `now_ns` (CLOCK_MONOTONIC).
  // Real-time safe: mailboxes, one CLOCK_REALTIME read and the log ring; no
  // allocation, no lock, no system call.
  void cycle_io(std::int64_t now_ns) noexcept;

 private:
  struct Parts;
  std::unique_ptr<Parts> p_;
};

}  // namespace tissueq::system
