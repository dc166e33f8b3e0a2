// Physics sanity: a symmetric pull gives a symmetric deformation, and the
// equilibrium under a known pull matches a hand calculation on a 3 x 3 sheet.
#include <gtest/gtest.h>

#include <cmath>

#include "tissueq/sim/tissue.hpp"

namespace tissueq::sim {
namespace {

TEST(TissuePhysics, SymmetricPullGivesSymmetricDeformation) {
  Scene s = default_scene();  // graspers at (8, 12) and (16, 12): mirror images about i = 12
  s.tissue.stiffness_n_per_m = 10;
  s.tissue.shear_stiffness_n_per_m = 10;
  s.tissue.bending_stiffness_n_per_m = 2;
  s.tissue.damping = 20;
  s.graspers[0].spring_n_per_m = 60;
  s.graspers[1].spring_n_per_m = 60;
  Tissue t(s);
  const double d = 0.005;
  t.set_grasper_positions({{{t.grasper_home(0).x - d, t.grasper_home(0).y},
                            {t.grasper_home(1).x + d, t.grasper_home(1).y}}});
  t.step_n(3000);
  double umax = 0;
  for (int j = 0; j < 25; ++j)
    for (int i = 0; i < 25; ++i) {
      const Vec3 p = t.position(t.node_index(i, j)), r = t.rest_position(t.node_index(i, j));
      umax = std::max(umax, std::fabs(p.x - r.x));
    }
  ASSERT_GT(umax, 1e-3);
  const double tol = 1e-5 * umax;
  for (int j = 0; j < 25; ++j)
    for (int i = 0; i < 25; ++i) {
      const int a = t.node_index(i, j), b = t.node_index(24 - i, j), c = t.node_index(i, 24 - j);
      const Vec3 pa = t.position(a), ra = t.rest_position(a);
      const Vec3 pb = t.position(b), rb = t.rest_position(b);
      const Vec3 pc = t.position(c), rc = t.rest_position(c);
      // mirror about i = 12: ux flips, uy equal; mirror about j = 12: uy flips.
      EXPECT_NEAR(pa.x - ra.x, -(pb.x - rb.x), tol) << i << "," << j;
      EXPECT_NEAR(pa.y - ra.y, pb.y - rb.y, tol) << i << "," << j;
      EXPECT_NEAR(pa.x - ra.x, pc.x - rc.x, tol) << i << "," << j;
      EXPECT_NEAR(pa.y - ra.y, -(pc.y - rc.y), tol) << i << "," << j;
      EXPECT_NEAR(pa.z, 0.0, 1e-9);
    }
  // The grasped nodes follow their graspers outward, short of them (the spring gap).
  const double ug = t.tgp_position(1).x - t.rest_position(t.tgp_node(1)).x;
  EXPECT_GT(ug, 0.0);
  EXPECT_LT(ug, d);
}

// 3 x 3 sheet, lateral faces fixed: only node (1, 1) moves. Its grasper pulls it
// by a distance X along x with stiffness kg. At displacement u the links give
//   x-links (length s + u, s - u):   -2 k u
//   y-links (length r = sqrt(s^2 + u^2)): -2 k (r - s) u / r
//   diagonals to (0, *): length a = sqrt((s+u)^2 + s^2): -2 ks (a - L)(s + u)/a
//   diagonals to (2, *): length b = sqrt((s-u)^2 + s^2): +2 ks (b - L)(s - u)/b
// with L = sqrt(2) s; equilibrium where these plus kg (X - u) sum to zero.
TEST(TissuePhysics, EquilibriumMatchesHandCalculation) {
  const double s = 0.004, k = 10, ks = 6, kg = 5, X = 0.003;
  Scene sc = default_scene();
  sc.tissue.nodes = {3, 3, 1};
  sc.tissue.spacing_m = s;
  sc.tissue.stiffness_n_per_m = k;
  sc.tissue.shear_stiffness_n_per_m = ks;
  sc.tissue.bending_stiffness_n_per_m = 50;  // only links fixed to fixed nodes on 3 x 3
  sc.tissue.damping = 20;
  sc.graspers[0] = {{1, 1}, kg, 0};  // jaws on node (1, 1) alone
  sc.graspers[1] = {{2, 2}, kg, 0};  // on a fixed corner: pulls nothing
  sc.targets[0] = {{1, 0}, 0.001};
  sc.targets[1] = {{0, 1}, 0.001};
  Tissue t(sc);
  ASSERT_TRUE(t.ok());
  t.set_grasper_positions({{{s + X, s}, t.grasper_home(1)}});
  t.step_n(8000);

  const double L = std::sqrt(2.0) * s;
  auto force = [&](double u) {
    const double r = std::sqrt(s * s + u * u);
    const double a = std::sqrt((s + u) * (s + u) + s * s);
    const double b = std::sqrt((s - u) * (s - u) + s * s);
    return kg * (X - u) - 2 * k * u - 2 * k * (r - s) * u / r - 2 * ks * (a - L) * (s + u) / a +
           2 * ks * (b - L) * (s - u) / b;
  };
  double lo = 0, hi = X;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) > 0 ? lo : hi) = mid;
  }
  const double u_hand = 0.5 * (lo + hi);
  const Vec3 p = t.position(t.node_index(1, 1));
  EXPECT_NEAR(p.x - s, u_hand, 1e-8);
  EXPECT_NEAR(p.y - s, 0.0, 1e-9);
  EXPECT_NEAR(p.z, 0.0, 1e-9);
  // And the small-strain estimate kg X / (kg + 2k + 2ks) is close (within 10 %).
  const double u_lin = kg * X / (kg + 2 * k + 2 * ks);
  EXPECT_NEAR(u_hand, u_lin, 0.1 * u_lin);
  EXPECT_LT(t.kinetic_energy(), 1e-15);
}

}  // namespace
}  // namespace tissueq::sim
