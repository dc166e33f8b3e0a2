#include <cmath>

#include "tissueq/sim/scene.hpp"

namespace tissueq::sim {

Scene default_scene() {
  Scene s;
  s.name = "default";
  s.graspers = {GrasperSpec{{8, 12}, 5.0}, GrasperSpec{{16, 12}, 5.0}};
  s.targets = {TargetSpec{{10, 6}, 0.002}, TargetSpec{{14, 18}, 0.002}};
  s.desired.from_offsets = true;
  s.desired.from_grasper_offsets_m = {{{0.006, -0.004}, {-0.005, 0.006}}};
  s.workspace.min_m = {0.004, 0.004};
  s.workspace.max_m = {0.092, 0.092};
  return s;
}

double shaft_azimuth_deg(const GrasperSpec& spec, int g) noexcept {
  if (!std::isnan(spec.shaft_azimuth_deg)) return spec.shaft_azimuth_deg;
  return g == 0 ? 180.0 : 0.0;  // away from each other along x
}

}  // namespace tissueq::sim
