// The scene-to-controller derivation (scene_setup.hpp).
#include "tissueq/system/scene_setup.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/desired.hpp"
#include "tissueq/sim/tissue.hpp"

namespace tissueq::system {

std::string Bounds::text() const {
  char b[64];
  std::snprintf(b, sizeof b, "%c%g, %g%c", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
  return b;
}

void check_tuning(const SessionTuning& t) {
  namespace b = tuning_bounds;
  const struct {
    const char* field;
    double value;
    Bounds bounds;
  } numbers[] = {{"error_scale_px", t.error_scale_px, b::kErrorScalePx},
                 {"lr_gain", t.lr_gain, b::kLrGain},
                 {"lr_k", t.lr_k, b::kLrK},
                 {"max_stretch_m", t.max_stretch_m, b::kMaxStretchM},
                 {"min_area_fraction", t.min_area_fraction, b::kFraction},
                 {"min_fill_ratio", t.min_fill_ratio, b::kFraction}};
  for (const auto& n : numbers) {
    if (n.bounds.contains(n.value)) continue;
    char v[32];
    std::snprintf(v, sizeof v, "%g", n.value);
    throw ConfigError(std::string("tuning.") + n.field + ": " + v + " is outside " +
                      n.bounds.text());
  }
}

SceneGeometry scene_geometry(const sim::Scene& scene) {
  SceneGeometry g;
  g.idps = sim::desired_pixels(scene);
  // The rest configuration's true projections: what the renderer's
  // ttp_pixel() gives for a reset plant, through the same pinhole camera.
  sim::Tissue tissue(scene);
  tissue.reset();
  const sim::PinholeCamera camera(scene.camera);
  for (int t = 0; t < rt::kTtps; ++t)
    g.initial_ttp_px[static_cast<std::size_t>(t)] = camera.project(tissue.ttp_position(t));
  g.rest = {tissue.grasper_home(0), tissue.grasper_home(1)};
  g.plant_step_ns = static_cast<std::int64_t>(std::llround(scene.tissue.time_step_s * 1e9));
  return g;
}

control::ControllerConfig controller_config(const sim::Scene& scene, const SceneGeometry& geo,
                                            bool train, std::int64_t period_ns,
                                            const SessionTuning& tuning) {
  control::ControllerConfig c;
  c.train = train;
  c.episodes = scene.training.episodes;
  c.actions_per_episode = scene.training.actions_per_episode;
  c.test_actions = scene.training.actions_per_episode;
  c.step_m = scene.actions.step_m;
  c.move_s = scene.actions.move_s;
  c.settle_s = scene.actions.settle_s;
  c.idp_px = geo.idps;
  c.initial_ttp_px = geo.initial_ttp_px;
  const double period_s = static_cast<double>(period_ns) * 1e-9;
  c.shaper = control::limits_for_move(c.step_m, c.move_s, period_s);
  c.observation_timeout_ns =
      static_cast<std::int64_t>(std::llround(defaults::kObservationTimeoutS * 1e9));
  c.retreat_on_occlusion = tuning.retreat;
  c.mask_refused_moves = tuning.action_mask;
  return c;
}

double max_step_m(const control::ShaperLimits& shaper) noexcept {
  return defaults::kStepLimitOverShaper * shaper.max_speed_m_s * shaper.period_s;
}

control::SafetyLimits safety_limits(const sim::Scene& scene, const SceneGeometry& geo,
                                    const control::ShaperLimits& shaper,
                                    const SessionTuning& tuning) {
  control::SafetyLimits l;
  for (std::size_t k = 0; k < rt::kGraspers; ++k) {
    l.rest[k] = geo.rest[k];
    l.workspace[k].min = {scene.workspace.min_m[0], scene.workspace.min_m[1]};
    l.workspace[k].max = {scene.workspace.max_m[0], scene.workspace.max_m[1]};
  }
  l.max_stretch_m = tuning.max_stretch_m;
  l.max_step_m = max_step_m(shaper);
  // The scene's ports make the arm an RCM one: the supervisor gains its joint
  // limits and speeds (cartesian, without ports: nothing is checked).
  l.kinematics = sim::scene_kinematics(scene);
  l.joint_rate_period_s = shaper.period_s;
  return l;
}

learning::LearnerConfig learner_config(const sim::Scene& scene, std::uint64_t seed,
                                       const SessionTuning& tuning) {
  check_tuning(tuning);
  learning::LearnerConfig cfg;
  cfg.features.error_scale_px = tuning.error_scale_px;
  cfg.learning_rate.k = tuning.lr_k;
  cfg.learning_rate.gain = tuning.lr_gain;
  cfg.normalized_step = tuning.normalized_step;
  cfg.seed = seed;
  cfg.gamma = scene.training.gamma;
  cfg.features.success_reward = scene.training.success_reward;
  if (tuning.stop_prior) cfg.stop_weight_init = cfg.features.success_reward / (1.0 - cfg.gamma);
  cfg.set_budget(scene.training.episodes, scene.training.actions_per_episode);
  if (const char* bad = cfg.validate()) {
    throw std::runtime_error(scene.source + ": training: " + bad);
  }
  return cfg;
}

vision::TrackerConfig tracker_config(const std::array<rt::Pixel, rt::kTtps>& initial_px,
                                     double min_area_fraction, double min_fill_fraction) {
  vision::TrackerConfig cfg;
  cfg.assign.min_area_fraction = min_area_fraction;
  cfg.assign.min_fill_fraction = min_fill_fraction;
  cfg.assign.has_initial = true;
  cfg.assign.initial_px = initial_px;
  return cfg;
}

vision::TrackerConfig tracker_config(const std::array<rt::Pixel, rt::kTtps>& initial_px,
                                     const SessionTuning& t) {
  return tracker_config(initial_px, t.min_area_fraction, t.min_fill_ratio);
}

void check_policy_image(const learning::Policy& policy, const std::string& policy_path, int width,
                        int height, const std::string& source) {
  const learning::PolicyTraining& t = policy.training;
  if (t.image_width == 0 || (t.image_width == width && t.image_height == height)) return;
  throw std::runtime_error(policy_path + ": training.image: trained for " +
                           std::to_string(t.image_width) + "x" + std::to_string(t.image_height) +
                           " images, " + source + " gives " + std::to_string(width) + "x" +
                           std::to_string(height));
}

}  // namespace tissueq::system
