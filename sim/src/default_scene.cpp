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

kinematics::ArmKinematicsConfig scene_kinematics(const Scene& s) noexcept {
  kinematics::ArmKinematicsConfig k;
  if (!s.graspers[0].has_port || !s.graspers[1].has_port) return k;
  k.mode = kinematics::Mode::kRcm;
  for (std::size_t g = 0; g < k.graspers.size(); ++g) {
    k.graspers[g].instrument = s.graspers[g].instrument;
    k.graspers[g].plane_z_m = s.workspace.grasper_height_m;  // the top layer rests at z = 0
  }
  return k;
}

double shaft_azimuth_deg(const GrasperSpec& spec, int g) noexcept {
  if (!std::isnan(spec.shaft_azimuth_deg)) return spec.shaft_azimuth_deg;
  return g == 0 ? 180.0 : 0.0;  // away from each other along x
}

}  // namespace tissueq::sim
