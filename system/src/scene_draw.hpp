#pragma once
// The generator's distributions (docs/simulation.md "Generated scenes") and
// the YAML text of a draw. Private to the generator (scene_generator.cpp).
#include <string>

#include "tissueq/learning/rng.hpp"
#include "tissueq/system/scene_generator.hpp"

namespace tissueq::system::scene_draw {

// One draw's scene in the generator's own terms, written by scene_yaml().
struct Drawn {
  SceneDraw draw;
  std::array<double, 3> look_at_m{}, position_m{}, up{};
  std::array<std::array<double, 2>, 2> offset_m{};
  double stiffness = 0, shear = 0, bending = 0, lean_deg = 0;
};

// Draws from the family's ranges (max_stretch_m caps the goal offsets).
Drawn draw(SceneFamily family, double max_stretch_m, learning::Rng& rng);

// The scene file of `d`, named `name`, with `header` (comment lines, each
// ending in '\n') first. Deterministic: fixed decimals, fixed field order.
std::string scene_yaml(const Drawn& d, const std::string& name, const std::string& header);

}  // namespace tissueq::system::scene_draw
