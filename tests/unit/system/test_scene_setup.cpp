// The scene-to-controller derivation (system/scene_setup.hpp): the pixels it
// computes without rendering are the renderer's, the step-limit formula, the
// tuned defaults and their overrides, the policy image-size check.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "tissueq/hal_sim/sim_plant.hpp"
#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/tissue.hpp"
#include "tissueq/system/defaults.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/system/scene_setup.hpp"

namespace tissueq::system {
namespace {

sim::Scene scene(const char* name) {
  return load_scene(std::string(TISSUEQ_SCENES_DIR) + "/" + name);
}

TEST(SceneSetup, GeometryIsTheRenderersWithoutRendering) {
  for (const char* name : {"c1.yaml", "c4.yaml"}) {
    const sim::Scene s = scene(name);
    const SceneGeometry g = scene_geometry(s);
    // What SimSession used to read from the renderer of a reset plant.
    hal_sim::SimPlant plant(s);
    plant.reset();
    const sim::Renderer renderer(s);
    for (int t = 0; t < rt::kTtps; ++t) {
      const rt::Pixel p = renderer.ttp_pixel(plant.tissue(), t);
      EXPECT_EQ(g.initial_ttp_px[static_cast<std::size_t>(t)].u, p.u) << name;
      EXPECT_EQ(g.initial_ttp_px[static_cast<std::size_t>(t)].v, p.v) << name;
    }
    for (int k = 0; k < rt::kGraspers; ++k) {
      EXPECT_EQ(g.rest[static_cast<std::size_t>(k)].x, plant.tissue().grasper_home(k).x);
      EXPECT_EQ(g.rest[static_cast<std::size_t>(k)].y, plant.tissue().grasper_home(k).y);
    }
    EXPECT_EQ(g.plant_step_ns, plant.step_ns());
    // The IDPs differ from the start (a goal to reach) and lie in the image.
    EXPECT_GT(std::abs(g.idps[0].u - g.initial_ttp_px[0].u), 1.0) << name;
    EXPECT_TRUE(sim::PinholeCamera(s.camera).in_image(g.idps[1])) << name;
  }
}

TEST(SceneSetup, ShaperAndStepLimitFollowThePeriod) {
  const sim::Scene s = scene("c1.yaml");
  const SceneGeometry g = scene_geometry(s);
  for (const std::int64_t period_ns : {1'000'000LL, 10'000'000LL}) {
    const control::ControllerConfig c = controller_config(s, g, false, period_ns);
    EXPECT_DOUBLE_EQ(c.shaper.period_s, static_cast<double>(period_ns) * 1e-9);
    const control::SafetyLimits l = safety_limits(s, g, c.shaper);
    EXPECT_DOUBLE_EQ(l.max_step_m, 1.5 * c.shaper.max_speed_m_s * c.shaper.period_s);
    EXPECT_DOUBLE_EQ(l.max_step_m, max_step_m(c.shaper));
    EXPECT_DOUBLE_EQ(l.max_stretch_m, defaults::kMaxStretchM);
    EXPECT_DOUBLE_EQ(l.workspace[1].max.y, s.workspace.max_m[1]);
    EXPECT_EQ(c.test_actions, s.training.actions_per_episode);
    EXPECT_EQ(c.observation_timeout_ns, 1'000'000'000);
    EXPECT_TRUE(c.mask_refused_moves);
    EXPECT_FALSE(c.retreat_on_occlusion);
  }
}

TEST(SceneSetup, DefaultsAndTheirOverrides) {
  const sim::Scene s = scene("c2.yaml");
  const learning::LearnerConfig d = learner_config(s, 7);
  EXPECT_DOUBLE_EQ(d.features.error_scale_px, defaults::kErrorScalePx);
  EXPECT_DOUBLE_EQ(d.learning_rate.k, defaults::kLearningRateK);
  EXPECT_TRUE(d.normalized_step);
  EXPECT_DOUBLE_EQ(d.stop_weight_init, s.training.success_reward / (1.0 - s.training.gamma));
  EXPECT_EQ(d.seed, 7u);
  SessionTuning t;
  t.error_scale_px = 80;
  t.lr_k = 500;
  t.normalized_step = 0;
  t.stop_prior = 0;
  t.max_stretch_m = 0.012;
  t.action_mask = 0;
  t.min_area_fraction = 0.25;
  const learning::LearnerConfig o = learner_config(s, 7, t);
  EXPECT_DOUBLE_EQ(o.features.error_scale_px, 80);
  EXPECT_DOUBLE_EQ(o.learning_rate.k, 500);
  EXPECT_FALSE(o.normalized_step);
  EXPECT_TRUE(std::isnan(o.stop_weight_init));
  const SceneGeometry g = scene_geometry(s);
  const control::ControllerConfig c = controller_config(s, g, true, g.plant_step_ns, t);
  EXPECT_FALSE(c.mask_refused_moves);
  EXPECT_DOUBLE_EQ(safety_limits(s, g, c.shaper, t).max_stretch_m, 0.012);
  const vision::TrackerConfig tc = tracker_config(g.initial_ttp_px, t);
  EXPECT_DOUBLE_EQ(tc.assign.min_area_fraction, 0.25);
  EXPECT_DOUBLE_EQ(tc.assign.min_fill_fraction, defaults::kMinFillFraction);
  EXPECT_TRUE(tc.assign.has_initial);
  EXPECT_EQ(tc.assign.initial_px[1].v, g.initial_ttp_px[1].v);
}

TEST(SceneSetup, PolicyImageSizeCheck) {
  learning::Policy p;
  EXPECT_NO_THROW(check_policy_image(p, "p.json", 320, 240, "the camera"));  // not recorded
  p.training.image_width = 640;
  p.training.image_height = 480;
  EXPECT_NO_THROW(check_policy_image(p, "p.json", 640, 480, "the camera"));
  try {
    check_policy_image(p, "p.json", 320, 240, "the camera");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "p.json: training.image: trained for 640x480 images, the camera gives 320x240");
  }
}

}  // namespace
}  // namespace tissueq::system
