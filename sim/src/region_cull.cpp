// Region culling of the tissue's primitives (region_cull.hpp).
#include "region_cull.hpp"

#include <algorithm>

namespace tissueq::sim::detail {

void project_points(const PinholeCamera& camera, double near_m, const float* xyz, int n,
                    ScreenPoint* out) noexcept {
  // Twice the near plane: a vertex that close is (nearly) clipped by GL.
  const double sure_depth = 2.0 * near_m;
  for (int i = 0; i < n; ++i) {
    const Vec3 p{xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
    ScreenPoint& s = out[i];
    s.unsure = !(camera.depth(p) > sure_depth);
    const Pixel px = camera.project(p);
    s.u = static_cast<float>(px.u);
    s.v = static_cast<float>(px.v);
  }
}

void cull_to_region(const std::vector<std::uint32_t>& indices, int per,
                    const std::vector<ScreenPoint>& points, const PixelRect& r,
                    std::vector<std::uint32_t>& out) noexcept {
  out.clear();
  // Pixel centres of the region's columns and rows are at r.x .. r.x+w-1.
  const float u0 = static_cast<float>(r.x) - kCullMarginPx;
  const float v0 = static_cast<float>(r.y) - kCullMarginPx;
  const float u1 = static_cast<float>(r.x + r.width - 1) + kCullMarginPx;
  const float v1 = static_cast<float>(r.y + r.height - 1) + kCullMarginPx;
  const std::size_t n = indices.size() - indices.size() % static_cast<std::size_t>(per);
  for (std::size_t k = 0; k < n; k += static_cast<std::size_t>(per)) {
    bool unsure = false;
    float umin = points[indices[k]].u, umax = umin;
    float vmin = points[indices[k]].v, vmax = vmin;
    for (int c = 0; c < per; ++c) {
      const ScreenPoint& p = points[indices[k + static_cast<std::size_t>(c)]];
      unsure = unsure || p.unsure;
      umin = std::min(umin, p.u);
      umax = std::max(umax, p.u);
      vmin = std::min(vmin, p.v);
      vmax = std::max(vmax, p.v);
    }
    const bool misses = umax < u0 || umin > u1 || vmax < v0 || vmin > v1;
    if (unsure || !misses)
      out.insert(out.end(), indices.begin() + static_cast<std::ptrdiff_t>(k),
                 indices.begin() + static_cast<std::ptrdiff_t>(k) + per);
  }
}

}  // namespace tissueq::sim::detail
