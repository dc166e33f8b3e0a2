#pragma once
// The goal: Image Desired Points (IDPs) of a scene.
#include <array>

#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/scene.hpp"
#include "tissueq/sim/tissue.hpp"

namespace tissueq::sim {

inline constexpr double kIdpRamp_s = 0.5;  // graspers reach their offsets in this time

// Drives `tissue` to the goal of desired.from_grasper_offsets_m: reset, move
// the graspers from home by the offsets along a straight ramp of kIdpRamp_s,
// then hold them for desired.settle_s. The tissue is left in that state.
// Not real-time (runs ~2 s of plant time). Works whatever desired holds.
void drive_to_goal(const Scene& scene, Tissue& tissue) noexcept;

// The scene's IDPs: desired.pixels as given, or (from_grasper_offsets_m) the
// true projections of the TTP marker centres after drive_to_goal() on a
// private copy of the tissue, so they are reachable by construction.
// Allocates (a Tissue); not real-time.
std::array<Pixel, rt::kTtps> desired_pixels(const Scene& scene);

}  // namespace tissueq::sim
