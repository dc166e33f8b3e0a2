// Region culling of the tissue's primitives (region_cull.hpp).
#include "region_cull.hpp"

#include <algorithm>

namespace tissueq::sim::detail {

ScreenPoint project_point(const PinholeCamera& camera, double near_m, const Vec3& p) noexcept {
  // Twice the near plane: a vertex that close is (nearly) clipped by GL.
  ScreenPoint s;
  s.unsure = !(camera.depth(p) > 2.0 * near_m);
  const Pixel px = camera.project(p);
  s.u = static_cast<float>(px.u);
  s.v = static_cast<float>(px.v);
  return s;
}

void project_points(const PinholeCamera& camera, double near_m, const float* xyz, int n,
                    ScreenPoint* out) noexcept {
  for (int i = 0; i < n; ++i)
    out[i] = project_point(camera, near_m, {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
}

// Pixel centres of the region's columns and rows are at r.x .. r.x + w - 1.
RegionTest::RegionTest(const PixelRect& r) noexcept
    : u0_(static_cast<float>(r.x) - kCullMarginPx),
      v0_(static_cast<float>(r.y) - kCullMarginPx),
      u1_(static_cast<float>(r.x + r.width - 1) + kCullMarginPx),
      v1_(static_cast<float>(r.y + r.height - 1) + kCullMarginPx) {}

bool RegionTest::may_reach(std::initializer_list<const ScreenPoint*> points) const noexcept {
  const ScreenPoint& first = **points.begin();
  float umin = first.u, umax = first.u, vmin = first.v, vmax = first.v;
  for (const ScreenPoint* p : points) {
    if (p->unsure) return true;
    umin = std::min(umin, p->u);
    umax = std::max(umax, p->u);
    vmin = std::min(vmin, p->v);
    vmax = std::max(vmax, p->v);
  }
  // NaN pixels compare false everywhere: kept.
  if (umax < u0_ || umin > u1_ || vmax < v0_ || vmin > v1_) return false;
  if (points.size() != 3) return true;
  // A triangle whose box meets the region's may still pass beside it (long
  // thin ones: the shafts' quads): the other separating axes, its edges'
  // normals. The region's corners, grown by the margin, against the
  // triangle's extent on each normal.
  const ScreenPoint* p[3];
  std::copy(points.begin(), points.end(), p);
  for (int e = 0; e < 3; ++e) {
    const ScreenPoint& a = *p[e];
    const ScreenPoint& b = *p[(e + 1) % 3];
    const ScreenPoint& c = *p[(e + 2) % 3];
    const float nu = b.v - a.v, nv = a.u - b.u;  // normal of edge a-b
    const float side = nu * (c.u - a.u) + nv * (c.v - a.v);
    if (!(side != 0.0F)) continue;  // degenerate (or NaN): no axis here
    // Signed distance of the region's nearest corner toward the triangle.
    const float cu = side > 0 ? (nu > 0 ? u1_ : u0_) : (nu > 0 ? u0_ : u1_);
    const float cv = side > 0 ? (nv > 0 ? v1_ : v0_) : (nv > 0 ? v0_ : v1_);
    const float reach = nu * (cu - a.u) + nv * (cv - a.v);
    if (side > 0 ? reach < 0 : reach > 0) return false;  // the region lies beyond edge a-b
  }
  return true;
}

bool RegionTest::box_may_reach(const ScreenPoint* points, int n) const noexcept {
  if (n <= 0) return false;
  float umin = points[0].u, umax = points[0].u, vmin = points[0].v, vmax = points[0].v;
  for (int i = 0; i < n; ++i) {
    const ScreenPoint& p = points[i];
    if (p.unsure) return true;
    umin = std::min(umin, p.u);
    umax = std::max(umax, p.u);
    vmin = std::min(vmin, p.v);
    vmax = std::max(vmax, p.v);
  }
  return !(umax < u0_ || umin > u1_ || vmax < v0_ || vmin > v1_);  // NaN: kept
}

void cull_to_region(const std::vector<std::uint32_t>& indices, int per,
                    const std::vector<ScreenPoint>& points, const PixelRect& r,
                    std::vector<std::uint32_t>& out) noexcept {
  out.clear();
  const RegionTest test(r);
  const std::size_t step = static_cast<std::size_t>(per);
  const std::size_t n = indices.size() - indices.size() % step;
  for (std::size_t k = 0; k < n; k += step) {
    const ScreenPoint* a = &points[indices[k]];
    const ScreenPoint* b = &points[indices[k + 1]];
    const bool keep =
        per == 3 ? test.may_reach({a, b, &points[indices[k + 2]]}) : test.may_reach({a, b});
    if (keep)
      out.insert(out.end(), indices.begin() + static_cast<std::ptrdiff_t>(k),
                 indices.begin() + static_cast<std::ptrdiff_t>(k + step));
  }
}

void cell_boxes(const std::vector<ScreenPoint>& points, int nx, int ny,
                std::vector<CellBox>& boxes) noexcept {
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const ScreenPoint* q[4] = {&points[static_cast<std::size_t>(i + nx * j)],
                                 &points[static_cast<std::size_t>(i + 1 + nx * j)],
                                 &points[static_cast<std::size_t>(i + nx * (j + 1))],
                                 &points[static_cast<std::size_t>(i + 1 + nx * (j + 1))]};
      CellBox b{q[0]->u, q[0]->v, q[0]->u, q[0]->v, true};
      for (const ScreenPoint* p : q) {
        b.sure = b.sure && !p->unsure && p->u == p->u && p->v == p->v;  // NaN: not sure
        b.u0 = std::min(b.u0, p->u);
        b.u1 = std::max(b.u1, p->u);
        b.v0 = std::min(b.v0, p->v);
        b.v1 = std::max(b.v1, p->v);
      }
      boxes[static_cast<std::size_t>(i + (nx - 1) * j)] = b;
    }
}

void cull_cells_to_region(const std::vector<std::uint32_t>& triangles,
                          const std::vector<CellBox>& boxes, const std::vector<ScreenPoint>& points,
                          const PixelRect& r, std::vector<std::uint32_t>& out) noexcept {
  out.clear();
  const RegionTest test(r);
  const std::size_t cells = std::min(boxes.size(), triangles.size() / 6);
  for (std::size_t c = 0; c < cells; ++c) {
    if (boxes[c].sure && !test.box_meets(boxes[c])) continue;
    for (std::size_t k = 6 * c; k < 6 * c + 6; k += 3) {
      const std::uint32_t a = triangles[k], b = triangles[k + 1], d = triangles[k + 2];
      if (test.may_reach({&points[a], &points[b], &points[d]})) {
        out.push_back(a);
        out.push_back(b);
        out.push_back(d);
      }
    }
  }
}

}  // namespace tissueq::sim::detail
