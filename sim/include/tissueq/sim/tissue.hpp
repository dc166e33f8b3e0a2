#pragma once
// The mass-spring tissue sheet (stands in for CHAI3D's GEL module, paper III.A).
//
// Nodes on an nx x ny x nz grid (frame: see scene.hpp), each of mass m. Links:
// structural (grid edges), shear (face diagonals) and bending (two apart), each
// family with its own stiffness; a link of rest length L between nodes a and b
// pulls with k*(|b-a| - L) along b-a. Every node also feels GEL's velocity
// damping -k_dpos*m*v and, optionally, gravity. Nodes on the lateral faces
// (i = 0, i = nx-1, j = 0, j = ny-1) are held fixed. Each grasper pulls its
// grasped node with a low-stiffness spring toward the grasper's (x, y) and the
// node's rest height: the grasper plane lies above the tissue, its jaws reach
// down to the surface; the spring is why small gaps show under large strain.
// The jaws hold a patch (graspers[].jaw_radius_nodes: 0 = the TGP alone, 1 =
// the 3 x 3 nodes around it): a single-node pull on a membrane deforms only a
// spike around that node (the point-load singularity), a jaw-sized patch
// spreads the deformation to the TTPs nearby as real tissue does.
//
// Integration: symplectic (semi-implicit) Euler, v += h*a; u += h*v, with a
// fixed step dt split in `substeps` equal substeps h = dt/substeps.
//
// Stability bound: for an undamped linear system symplectic Euler is stable iff
// h*omega_max < 2. Block-Gershgorin bounds the stiffness matrix's largest
// eigenvalue by 2*K_node, with K_node the largest sum of link (and grasper)
// stiffnesses meeting at one node (tight for a chain), so
// omega_max <= sqrt(2*K_node/m). A scene is accepted when
// h*sqrt(2*K_node/m) <= kMaxDtOmega (1.0: a 2x margin for the springs' geometric
// non-linearity) and h*k_dpos <= 0.5 (the explicit damping term stays a decay).
//
// State is struct-of-arrays of displacements from rest (u) and velocities (v) in
// float: displacements stay small, so float keeps ~1e-9 m resolution, and the
// link loops run 4 lanes wide. Every buffer is allocated in the constructor;
// step() allocates nothing and is bit-for-bit deterministic for the same inputs
// (same binary): fixed loop order, no threads, no reductions in varying order.
#include <array>
#include <cstdint>
#include <vector>

#include "tissueq/hal/types.hpp"
#include "tissueq/kinematics/rcm.hpp"
#include "tissueq/sim/scene.hpp"

namespace tissueq::sim {

using Vec3 = kinematics::Vec3;  // a point of the robot base frame, metres

inline constexpr double kMaxDtOmega = 1.0;
inline constexpr double kMaxDtDamping = 0.5;

struct StabilityReport {
  double substep_s = 0.0;        // h = time_step_s / substeps
  double omega_max_rad_s = 0.0;  // sqrt(2*K_node/m), an upper bound
  double h_omega = 0.0;          // must be <= kMaxDtOmega
  double h_damping = 0.0;        // must be <= kMaxDtDamping
  bool ok = false;
};

// The bound above for a tissue and its graspers. Real-time safe: yes.
// Precondition: positive mass, time step and substeps (validated scenes have them).
StabilityReport check_stability(const TissueSpec& tissue,
                                const std::array<GrasperSpec, rt::kGraspers>& graspers) noexcept;

class Tissue {
 public:
  using Real = float;

  // Builds the sheet at rest with the graspers at their grasped nodes' rest
  // (x, y). Allocates every buffer. Precondition: a validated scene
  // (system::validate_scene: grid >= 3x3x1, nodes in range, stability ok);
  // ok() says whether the stability bound holds (step() still runs if not).
  explicit Tissue(const Scene& scene);

  bool ok() const noexcept { return stability_.ok; }
  const StabilityReport& stability() const noexcept { return stability_; }

  // Back to the rest configuration, zero velocity, graspers at their grasped
  // nodes' rest (x, y), step count 0. Real-time safe: yes.
  void reset() noexcept;

  // Grasper positions in the robot base frame (metres). Real-time safe: yes.
  void set_grasper_positions(const std::array<hal::Vec2, rt::kGraspers>& p) noexcept;
  const std::array<hal::Vec2, rt::kGraspers>& grasper_positions() const noexcept {
    return grasper_;
  }
  // The rest (x, y) of each grasped node: where reset() puts the graspers.
  hal::Vec2 grasper_home(int g) const noexcept;

  // Advances one time step (all substeps). Real-time safe: yes (no allocation,
  // fixed work). Bit-for-bit deterministic.
  void step() noexcept;
  void step_n(int n) noexcept {
    for (int i = 0; i < n; ++i) step();
  }
  // A planar sheet (nz = 1, no gravity) keeps every z at 0, so step() leaves
  // z out (Tissue::substep in tissue.cpp): the same x and y bits, a third less
  // work. allow_planar_path(false) makes it run the general loops anyway (the
  // reference test_tissue_planar compares against). Real-time safe: yes.
  void allow_planar_path(bool on) noexcept { planar_ = on && planar_sheet_; }
  bool planar_path() const noexcept { return planar_; }
  double time_step_s() const noexcept { return dt_; }
  std::uint64_t steps() const noexcept { return steps_; }

  int nx() const noexcept { return nx_; }
  int ny() const noexcept { return ny_; }
  int nz() const noexcept { return nz_; }
  int node_count() const noexcept { return n_; }
  int link_count() const noexcept { return link_count_; }
  int node_index(int i, int j, int k = 0) const noexcept { return i + nx_ * (j + ny_ * k); }
  double spacing_m() const noexcept { return spacing_; }

  Vec3 rest_position(int n) const noexcept;
  Vec3 position(int n) const noexcept;  // rest + displacement, robot base frame
  // position(n) of nodes [0, count) into x, y, z (count clamped to
  // node_count(); the first nx * ny are the top layer). Real-time safe: yes.
  void positions(int count, double* x, double* y, double* z) const noexcept;
  Vec3 velocity(int n) const noexcept;
  bool is_fixed(int n) const noexcept { return free_[static_cast<std::size_t>(n)] == 0.0F; }

  // World position of TTP t's marked node and of grasper g's grasped node (TGP).
  Vec3 ttp_position(int t) const noexcept {
    return position(ttp_node_[static_cast<std::size_t>(t)]);
  }
  Vec3 tgp_position(int g) const noexcept {
    return position(tgp_node_[static_cast<std::size_t>(g)]);
  }
  int ttp_node(int t) const noexcept { return ttp_node_[static_cast<std::size_t>(t)]; }
  int tgp_node(int g) const noexcept { return tgp_node_[static_cast<std::size_t>(g)]; }

  // The deformed top surface at rest coordinates (x, y): bilinear in the cell
  // that holds it (clamped to the sheet). Used to draw markers that deform with
  // the tissue. Real-time safe: yes.
  Vec3 surface_point(double x_rest, double y_rest) const noexcept;

  // Energies (J) for tests: kinetic, elastic (links + grasper springs).
  double kinetic_energy() const noexcept;
  double potential_energy() const noexcept;
  // True when every displacement and velocity is finite. O(nodes).
  bool finite() const noexcept;
  // FNV-1a over the bits of u, v and the grasper positions: equal hashes mean
  // equal states (for determinism tests).
  std::uint64_t state_hash() const noexcept;

 private:
  // One link family: every pair (n, n + offset) for which mask k[n] != 0.
  struct Family {
    int offset = 0;
    Real dx = 0, dy = 0, dz = 0;  // rest vector from n to n + offset
    Real rest = 0;                // its length
    std::vector<Real> k;          // per first node: stiffness, or 0 if no link
  };
  void add_family(int di, int dj, int dk, double stiffness);
  void substep(Real h) noexcept;

  int nx_, ny_, nz_, n_;
  int link_count_ = 0;
  double spacing_;
  double dt_;
  int substeps_;
  Real mass_, damping_, gravity_;
  StabilityReport stability_;
  bool planar_sheet_;  // one layer, no gravity: every z stays 0
  bool planar_;        // planar_sheet_ and allowed: substep() leaves z out
  std::array<int, rt::kGraspers> tgp_node_{};
  // The jaw's patch: up to 3 x 3 top-layer nodes around the TGP, each held by
  // spring/patch_count toward the grasper plus its rest offset from the TGP.
  static constexpr int kMaxPatch = 9;
  std::array<std::array<int, kMaxPatch>, rt::kGraspers> patch_{};
  std::array<int, rt::kGraspers> patch_count_{};
  std::array<Real, rt::kGraspers> grasp_k_{};  // per patch node
  std::array<hal::Vec2, rt::kGraspers> grasper_{};
  std::array<int, rt::kTtps> ttp_node_{};
  std::vector<Family> families_;
  std::vector<double> x0_, y0_, z0_;  // rest positions
  std::vector<Real> ux_, uy_, uz_;    // displacements
  std::vector<Real> vx_, vy_, vz_;    // velocities
  std::vector<Real> fx_, fy_, fz_;    // force accumulators
  std::vector<Real> tx_, ty_, tz_;    // per-family link forces
  std::vector<Real> free_;            // 1 = moves, 0 = held fixed
  std::uint64_t steps_ = 0;
};

}  // namespace tissueq::sim
