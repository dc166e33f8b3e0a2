#include "tissueq/sim/desired.hpp"

#include <cmath>

namespace tissueq::sim {

void drive_to_goal(const Scene& scene, Tissue& tissue) noexcept {
  tissue.reset();
  const double dt = tissue.time_step_s();
  const auto ramp = static_cast<int>(std::lround(kIdpRamp_s / dt));
  const auto settle = static_cast<int>(std::lround(scene.desired.settle_s / dt));
  const std::array<hal::Vec2, rt::kGraspers> home{tissue.grasper_home(0), tissue.grasper_home(1)};
  const auto& off = scene.desired.from_grasper_offsets_m;
  for (int s = 1; s <= ramp + settle; ++s) {
    const double a = s >= ramp ? 1.0 : static_cast<double>(s) / ramp;
    std::array<hal::Vec2, rt::kGraspers> g{};
    for (std::size_t i = 0; i < rt::kGraspers; ++i)
      g[i] = {home[i].x + a * off[i][0], home[i].y + a * off[i][1]};
    tissue.set_grasper_positions(g);
    tissue.step();
  }
}

std::array<Pixel, rt::kTtps> desired_pixels(const Scene& scene) {
  std::array<Pixel, rt::kTtps> idp{};
  if (!scene.desired.from_offsets) {
    for (std::size_t t = 0; t < rt::kTtps; ++t)
      idp[t] = {scene.desired.pixels[t][0], scene.desired.pixels[t][1]};
    return idp;
  }
  Tissue tissue(scene);
  drive_to_goal(scene, tissue);
  const PinholeCamera cam(scene.camera);
  for (int t = 0; t < rt::kTtps; ++t)
    idp[static_cast<std::size_t>(t)] = cam.project(tissue.ttp_position(t));
  return idp;
}

}  // namespace tissueq::sim
