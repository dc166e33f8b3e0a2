#pragma once
// Which of the tissue's triangles and grid lines can put a pixel into one
// region of a frame (Renderer's region passes, sim/src/renderer.cpp).
//
// A region pass draws with the scissor on, so a primitive none of whose
// fragments falls inside the region changes no byte of the frame there (no
// blending, no stencil, the depth test only compares fragments at the same
// pixel). Leaving such primitives out of the pass saves llvmpipe's vertex,
// clip and set-up work for them and keeps every pixel inside the region
// byte-identical (docs/simulation.md, "Training speed"). The test is
// conservative: a primitive is kept unless the screen box of its vertices,
// grown by kCullMarginPx, misses the region, and it is always kept when a
// vertex lies near or behind the camera (GL clips it; the pinhole projection
// of such a point says nothing about where its pieces land).
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "tissueq/sim/camera.hpp"

namespace tissueq::sim::detail {

// Pixels of slack around the region: far more than the difference between
// PinholeCamera::project (double) and GL's float transform (~1e-4 px), plus
// half a line width and the pixel-centre rule.
inline constexpr float kCullMarginPx = 2.0F;

// A vertex's pixel position and whether it can be trusted for culling.
struct ScreenPoint {
  float u = 0.0F;
  float v = 0.0F;
  bool unsure = true;  // near or behind the camera: keep its primitives
};

// One point's pixel with `camera`; near_m is the GL near plane.
ScreenPoint project_point(const PinholeCamera& camera, double near_m, const Vec3& p) noexcept;

// Projects n vertices (x, y, z triples) with `camera`; `near_m` is the GL
// near plane. out must hold n points. Real-time safe: yes.
void project_points(const PinholeCamera& camera, double near_m, const float* xyz, int n,
                    ScreenPoint* out) noexcept;

// The screen box of the four corner points of each quad cell of an nx x ny
// grid of points (cell (i, j) at i + (nx - 1) j), and whether all four are
// sure (and not NaN: a cell that is not is never passed over).
struct CellBox {
  float u0 = 0.0F, v0 = 0.0F, u1 = 0.0F, v1 = 0.0F;
  bool sure = false;
};

// The test against one region (clipped to the image), grown by kCullMarginPx.
class RegionTest {
 public:
  explicit RegionTest(const PixelRect& r) noexcept;
  // False only when every point is sure and the region lies outside their
  // screen box or, for three points, beyond one of the triangle's edges.
  bool may_reach(std::initializer_list<const ScreenPoint*> points) const noexcept;
  // False only when all n points are sure and the region lies outside their
  // screen box (a convex primitive drawn from them: the markers' fans).
  bool box_may_reach(const ScreenPoint* points, int n) const noexcept;
  // False when the sure box [u0, u1] x [v0, v1] misses the region.
  bool box_meets(const CellBox& b) const noexcept {
    return !(b.u1 < u0_ || b.u0 > u1_ || b.v1 < v0_ || b.v0 > v1_);
  }

 private:
  float u0_, v0_, u1_, v1_;
};

// Appends to `out` (cleared first) every primitive of `indices` (groups of
// `per` = 2 or 3 indices into `points`) that may reach region r (clipped to
// the image already). No allocation once out has reserved indices.size().
void cull_to_region(const std::vector<std::uint32_t>& indices, int per,
                    const std::vector<ScreenPoint>& points, const PixelRect& r,
                    std::vector<std::uint32_t>& out) noexcept;

// boxes must hold (nx - 1) (ny - 1). Real-time safe: yes.
void cell_boxes(const std::vector<ScreenPoint>& points, int nx, int ny,
                std::vector<CellBox>& boxes) noexcept;

// cull_to_region() of a grid's triangles laid out two per cell, cell by cell
// (6 indices each, boxes[c] their cell's box): the same triangles, in the
// same order, but a cell whose sure box misses r is passed over whole (a
// triangle's box lies in its cell's, so may_reach() would refuse both).
void cull_cells_to_region(const std::vector<std::uint32_t>& triangles,
                          const std::vector<CellBox>& boxes, const std::vector<ScreenPoint>& points,
                          const PixelRect& r, std::vector<std::uint32_t>& out) noexcept;

}  // namespace tissueq::sim::detail
