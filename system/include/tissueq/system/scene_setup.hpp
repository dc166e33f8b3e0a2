#pragma once
// The scene-to-controller derivation: from a scene (and the method's tuned
// defaults, defaults.hpp, with SessionTuning's overrides) the controller's
// configuration, the safety limits, the learner's and the tracker's
// configurations, exactly as `tissueq train/test/baseline/sweep/run` use them.
// Nothing here renders: the IDPs and the TTPs' first pixels come from the
// scene's pinhole camera (sim::PinholeCamera, sim::desired_pixels), so a robot
// run builds no OSMesa context. Not real-time (allocates, throws at bring-up).
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "tissueq/control/controller.hpp"
#include "tissueq/learning/policy_file.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/learning/schedules.hpp"
#include "tissueq/rt/task.hpp"
#include "tissueq/sim/scene.hpp"
#include "tissueq/system/config_error.hpp"
#include "tissueq/system/defaults.hpp"
#include "tissueq/vision/tracker_config.hpp"

namespace tissueq::system {

// An admissible range of a number: finite and within (lo|[lo, hi)|hi].
struct Bounds {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = true;  // lo itself excluded
  bool hi_open = false;
  bool contains(double v) const noexcept {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  // "(0, 1]", "[0, 1e+06)" (%g).
  std::string text() const;
};

// The closed loop's tuning for experiments, each field starting at the
// method's default (defaults.hpp): an override names its value explicitly,
// there is no "0 means default". The options exist so that each row of
// docs/reproduction.md is one command (apps: add_tuning_options).
struct SessionTuning {
  double error_scale_px = defaults::kErrorScalePx;         // learner's feature scale
  double lr_gain = learning::LearningRateSchedule{}.gain;  // learning-rate gain
  double lr_k = defaults::kLearningRateK;                  // learning-rate K of K / (K + n)
  double max_stretch_m = defaults::kMaxStretchM;           // safety stretch cap
  bool normalized_step = defaults::kNormalizedStep;        // TD step / max(1, |f|^2)
  double min_area_fraction = defaults::kMinAreaFraction;   // tracker: least visible fraction
  double min_fill_ratio = defaults::kMinFillFraction;      // tracker: least roundness of a blob
  bool retreat = defaults::kRetreatOnOcclusion;            // undo a move that hid a TTP
  bool stop_prior = defaults::kStopPrior;          // w_17 starts at success_reward / (1 - gamma)
  bool action_mask = defaults::kMaskRefusedMoves;  // offer only the moves safety leaves whole
  // Render whole frames even when no frame sink looks at them (by default only
  // the tracker's search windows are rendered then; same results, faster).
  bool full_frames = false;
};

// What each number of SessionTuning may be (the apps' options check the same).
namespace tuning_bounds {
inline constexpr Bounds kErrorScalePx{0.0, 1e6};
inline constexpr Bounds kLrGain{0.0, 1e6, true, true};  // LearningRateSchedule::valid()
inline constexpr Bounds kLrK{0.0, 1e9};
inline constexpr Bounds kMaxStretchM{0.0, 1.0};
inline constexpr Bounds kFraction{0.0, 1.0};  // min_area_fraction, min_fill_ratio
}  // namespace tuning_bounds

// Throws ConfigError "tuning.<field>: <value> is outside <bounds>" for the
// first field out of its bounds (SimSession and learner_config call it).
void check_tuning(const SessionTuning& tuning);

// What the controller is told of a scene, computed without rendering.
struct SceneGeometry {
  std::array<rt::Pixel, rt::kTtps> idps{};            // the goal (sim::desired_pixels)
  std::array<rt::Pixel, rt::kTtps> initial_ttp_px{};  // rest pose's true projections
  std::array<hal::Vec2, rt::kGraspers> rest{};        // the graspers' rest (home) points
  std::int64_t plant_step_ns = 0;                     // the sim plant's step
};
SceneGeometry scene_geometry(const sim::Scene& scene);

// The controller's configuration at servo period `period_ns`: the scene's
// budget, action step / move / settle, its IDPs and first TTP pixels, the
// shaper limits for that period, the 1 s watchdog and the move mask.
control::ControllerConfig controller_config(const sim::Scene& scene, const SceneGeometry& geo,
                                            bool train, std::int64_t period_ns,
                                            const SessionTuning& tuning = {});

// The supervisor's per-cycle step limit for a shaper: 1.5 x its max speed x
// its period (defaults::kStepLimitOverShaper).
double max_step_m(const control::ShaperLimits& shaper) noexcept;

// Safety limits: the stretch cap around the rest points, the scene's
// workspace box, and max_step_m(shaper) for the shaper the controller runs.
control::SafetyLimits safety_limits(const sim::Scene& scene, const SceneGeometry& geo,
                                    const control::ShaperLimits& shaper,
                                    const SessionTuning& tuning = {});

// The learner's configuration for a scene's training section and a seed.
// Throws std::runtime_error naming the scene when the learner refuses it.
learning::LearnerConfig learner_config(const sim::Scene& scene, std::uint64_t seed,
                                       const SessionTuning& tuning = {});

// The tracker's configuration: told where the TTPs are in the first image
// (as a surgeon would click them), with the validity thresholds given.
vision::TrackerConfig tracker_config(const std::array<rt::Pixel, rt::kTtps>& initial_px,
                                     double min_area_fraction = defaults::kMinAreaFraction,
                                     double min_fill_fraction = defaults::kMinFillFraction);
// The tuned thresholds with SessionTuning's overrides.
vision::TrackerConfig tracker_config(const std::array<rt::Pixel, rt::kTtps>& initial_px,
                                     const SessionTuning& tuning);

// A policy trained on images of another size than `width` x `height` (which
// `source` gives: "scene F" or "the camera") cannot run: throws
// std::runtime_error "P: training.image: trained for WxH images, <source> gives wxh".
// Policies that do not record their image size pass.
void check_policy_image(const learning::Policy& policy, const std::string& policy_path, int width,
                        int height, const std::string& source);

}  // namespace tissueq::system
