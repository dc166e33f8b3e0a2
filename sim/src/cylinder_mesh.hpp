#pragma once
// The graspers' capped cylinders (jaw heads and shafts) for Renderer: built
// once per frame, drawn in immediate mode once per pass. In a region pass only
// the side quads and cap triangles that can reach the region are sent, as
// sub-strips and sub-fans of the same vertices in the same order, so every
// pixel inside the region is byte-identical to the whole frame (the argument
// of region_cull.hpp; docs/simulation.md, "Training speed"). Measured: the
// shafts, which run far out of the image, were a third of a region frame's
// rasterising time (clipping and setting up triangles no region shows).
#include <array>

#include "region_cull.hpp"
#include "tissueq/sim/camera.hpp"

namespace tissueq::sim::detail {

inline constexpr int kCylinderSegments = 24;

struct CylinderMesh {
  Vec3 a{}, b{}, axis{};                             // end centres and the unit axis a -> b
  std::array<Vec3, kCylinderSegments + 1> normal{};  // side normal at segment s
  std::array<Vec3, kCylinderSegments + 1> ring_a{}, ring_b{};
  // Pixels of the above for region passes (project_cylinder).
  ScreenPoint screen_a_centre, screen_b_centre;
  std::array<ScreenPoint, kCylinderSegments + 1> screen_a{}, screen_b{};
};

// The cylinder of radius r from a to b. Real-time safe: yes.
void build_cylinder(Vec3 a, Vec3 b, double r, CylinderMesh& out) noexcept;
// Fills out's screen points; near_m is the GL near plane. Real-time safe: yes.
void project_cylinder(const PinholeCamera& camera, double near_m, CylinderMesh& m) noexcept;
// Side, then the cap at a, then the cap at b; in a region pass (region not
// null) only what can reach *region (clipped to the image). Needs a current
// GL context with the scene's matrices.
void draw_cylinder(const CylinderMesh& m, const PixelRect* region) noexcept;

}  // namespace tissueq::sim::detail
