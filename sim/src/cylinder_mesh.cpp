// The graspers' cylinders (cylinder_mesh.hpp).
#include "cylinder_mesh.hpp"

#include <GL/gl.h>

#include <cmath>

namespace tissueq::sim::detail {

void build_cylinder(Vec3 a, Vec3 b, double r, CylinderMesh& out) noexcept {
  Vec3 ax{b.x - a.x, b.y - a.y, b.z - a.z};
  const double len = std::sqrt(ax.x * ax.x + ax.y * ax.y + ax.z * ax.z);
  ax = {ax.x / len, ax.y / len, ax.z / len};
  // Two unit vectors perpendicular to the axis.
  Vec3 p = std::fabs(ax.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 e1{ax.y * p.z - ax.z * p.y, ax.z * p.x - ax.x * p.z, ax.x * p.y - ax.y * p.x};
  const double l1 = std::sqrt(e1.x * e1.x + e1.y * e1.y + e1.z * e1.z);
  e1 = {e1.x / l1, e1.y / l1, e1.z / l1};
  const Vec3 e2{ax.y * e1.z - ax.z * e1.y, ax.z * e1.x - ax.x * e1.z, ax.x * e1.y - ax.y * e1.x};
  out.a = a;
  out.b = b;
  out.axis = ax;
  for (int s = 0; s <= kCylinderSegments; ++s) {
    const auto k = static_cast<std::size_t>(s);
    const double th = 2 * M_PI * s / kCylinderSegments, c = std::cos(th), sn = std::sin(th);
    const Vec3 n{c * e1.x + sn * e2.x, c * e1.y + sn * e2.y, c * e1.z + sn * e2.z};
    out.normal[k] = n;
    out.ring_a[k] = {a.x + r * n.x, a.y + r * n.y, a.z + r * n.z};
    out.ring_b[k] = {b.x + r * n.x, b.y + r * n.y, b.z + r * n.z};
  }
}

void project_cylinder(const PinholeCamera& camera, double near_m, CylinderMesh& m) noexcept {
  m.screen_a_centre = project_point(camera, near_m, m.a);
  m.screen_b_centre = project_point(camera, near_m, m.b);
  for (std::size_t k = 0; k < m.ring_a.size(); ++k) {
    m.screen_a[k] = project_point(camera, near_m, m.ring_a[k]);
    m.screen_b[k] = project_point(camera, near_m, m.ring_b[k]);
  }
}

namespace {

void vertex(const Vec3& p) noexcept {
  glVertex3d(p.x, p.y, p.z);
}

// Runs of consecutive parts [s, e) of 0..kCylinderSegments-1 that pass
// `keep`, each handed to `emit(s, e)`; with no region, one run of all.
template <class Keep, class Emit>
void runs(const RegionTest* test, Keep keep, Emit emit) noexcept {
  int s = 0;
  while (s < kCylinderSegments) {
    if (test != nullptr && !keep(s)) {
      ++s;
      continue;
    }
    int e = s + 1;
    while (e < kCylinderSegments && (test == nullptr || keep(e))) ++e;
    emit(s, e);
    s = e;
  }
}

}  // namespace

void draw_cylinder(const CylinderMesh& m, const PixelRect* region) noexcept {
  RegionTest test_storage(region != nullptr ? *region : PixelRect{});
  const RegionTest* test = region != nullptr ? &test_storage : nullptr;
  const auto& sa = m.screen_a;
  const auto& sb = m.screen_b;
  auto u = [](int s) { return static_cast<std::size_t>(s); };
  // Side quad s: the vertex pairs s and s + 1 of one GL_QUAD_STRIP.
  runs(
      test,
      [&](int s) {
        return test->may_reach({&sa[u(s)], &sb[u(s)], &sa[u(s + 1)], &sb[u(s + 1)]});
      },
      [&](int s, int e) {
        glBegin(GL_QUAD_STRIP);
        for (int k = s; k <= e; ++k) {
          const Vec3& n = m.normal[u(k)];
          glNormal3d(n.x, n.y, n.z);
          vertex(m.ring_a[u(k)]);
          vertex(m.ring_b[u(k)]);
        }
        glEnd();
      });
  // Cap triangle s: the centre and ring points s and s + 1 of one GL_TRIANGLE_FAN.
  for (int end = 0; end < 2; ++end) {
    const Vec3& o = end == 0 ? m.a : m.b;
    const ScreenPoint& so = end == 0 ? m.screen_a_centre : m.screen_b_centre;
    const auto& ring = end == 0 ? m.ring_a : m.ring_b;
    const auto& sr = end == 0 ? sa : sb;
    const double sgn = end == 0 ? -1.0 : 1.0;
    runs(
        test,
        [&](int s) {
          return test->may_reach({&so, &sr[u(s)], &sr[u(s + 1)]});
        },
        [&](int s, int e) {
          glBegin(GL_TRIANGLE_FAN);
          glNormal3d(sgn * m.axis.x, sgn * m.axis.y, sgn * m.axis.z);
          vertex(o);
          for (int k = s; k <= e; ++k) vertex(ring[u(k)]);
          glEnd();
        });
  }
}

}  // namespace tissueq::sim::detail
