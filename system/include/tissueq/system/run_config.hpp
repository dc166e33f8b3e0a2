#pragma once
// The configuration of `tissueq run --config F`: which scene, which arm
// (`can` or `sim`), which camera (`sim`, `v4l2`, `video`, `images`), which
// policy and mode, and the real-time settings. docs/run.md is the reference.
//
// Loading is not real-time (yaml-cpp; allocates, throws). It reads the file
// with the scene loader's field reader: every error is one line
// "file:line: field: what" (config_error.hpp), e.g.
//   configs/robot-vcan.yaml:14: arm.axes[2].sign: expected -1..1, got 2
// Relative paths (scene, camera path, policy file) are taken relative to the
// folder of the configuration file, so a config works from any directory.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tissueq/hal_can/axis_config.hpp"
#include "tissueq/system/config_error.hpp"
#include "tissueq/system/defaults.hpp"

namespace tissueq::system {

using RunConfigError = ConfigError;

enum class ArmBackend : std::uint8_t { kSim, kCan };
enum class CameraBackend : std::uint8_t { kSim, kV4l2, kVideo, kImages };
enum class PolicyMode : std::uint8_t { kGreedy, kTrain };

const char* to_string(ArmBackend b) noexcept;
const char* to_string(CameraBackend b) noexcept;
const char* to_string(PolicyMode m) noexcept;

struct ArmSection {
  ArmBackend backend = ArmBackend::kSim;
  std::string iface = "can0";   // can: SocketCAN interface
  hal_can::CanArmConfig can{};  // can: bus, timing and the four axes
};

struct CameraSection {
  CameraBackend backend = CameraBackend::kSim;
  std::string source;  // v4l2: device (/dev/video0); video: file; images: folder
  double fps = 30.0;   // sim/video/images: frames per second delivered (wall time)
  // No fresh observation this long after the controller asked: safe stop.
  // Default 1 s, as `tissueq train/test`; the qemu VM needs far more (docs/run.md).
  double observation_timeout_s = defaults::kObservationTimeoutS;
  // Where the TTPs are in the first frame (a surgeon's clicks). Optional with
  // camera sim (then the rendered rest configuration's true pixels).
  std::optional<std::array<std::array<double, 2>, 2>> initial_ttp_px;
};

struct PolicySection {
  std::string file;  // greedy: the policy to execute (--policy overrides)
  PolicyMode mode = PolicyMode::kGreedy;
  std::uint64_t seed = 1;       // train
  std::optional<int> episodes;  // train: N_episode (absent: the scene's)
  std::optional<int> actions;   // decisions per episode (absent: the scene's N_action)
};

struct RealtimeSection {
  int priority = 80;
  int cpu = -1;
  bool lock_memory = true;
  bool require_realtime = false;
  // Servo period. Arm can: must equal arm.period_us (the SYNC period), which
  // is the default; arm sim: default the plant's step (1 ms in the scenes).
  // After loading, set for arm can (arm.period_us); absent for arm sim.
  std::optional<std::uint32_t> period_us;
};

struct TrackerSection {
  // Defaults: the values `tissueq train`/`test` use (defaults.hpp).
  double min_area_fraction = defaults::kMinAreaFraction;
  double min_fill_fraction = defaults::kMinFillFraction;
};

struct RunConfig {
  std::string source;  // the file it came from
  std::string scene;   // resolved path of the scene file
  ArmSection arm;
  CameraSection camera;
  PolicySection policy;
  RealtimeSection realtime;
  TrackerSection tracker;
  // Warnings the loader printed on stderr ("arm.axes[1].eds: file:line:
  // [section] key: text": the EDS reader's, not fatal), for callers and tests.
  std::vector<std::string> warnings;
  // Field path -> line, for the checks System makes once it knows the
  // machine and the camera (realtime.cpu, camera.initial_ttp_px).
  FieldLines lines;
};

// Reads and checks a run configuration. Throws RunConfigError (one line).
RunConfig load_run_config(const std::string& path);
// Parses YAML text; `source` names it in errors and its folder resolves
// relative paths. Throws RunConfigError.
RunConfig parse_run_config(const std::string& yaml_text, const std::string& source);

}  // namespace tissueq::system
