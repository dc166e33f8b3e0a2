#include "tissueq/sim/tissue.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "simd_clones.hpp"

namespace tissueq::sim {

namespace {

// Sum of the stiffnesses of the links meeting at an interior node, per family
// kind, for the grid's dimensions (a family absent from the grid adds nothing).
double node_link_stiffness(const TissueSpec& t) {
  const int nx = t.nodes[0], ny = t.nodes[1], nz = t.nodes[2];
  const int dims = (nx > 1 ? 1 : 0) + (ny > 1 ? 1 : 0) + (nz > 1 ? 1 : 0);
  // structural: 2 per dimension; bending: 2 per dimension with >= 3 nodes;
  // shear: 4 per pair of dimensions.
  int bend = (nx > 2 ? 2 : 0) + (ny > 2 ? 2 : 0) + (nz > 2 ? 2 : 0);
  int planes = (nx > 1 && ny > 1 ? 1 : 0) + (nx > 1 && nz > 1 ? 1 : 0) + (ny > 1 && nz > 1 ? 1 : 0);
  return 2.0 * dims * t.stiffness_n_per_m + 4.0 * planes * t.shear_stiffness_n_per_m +
         bend * t.bending_stiffness_n_per_m;
}

}  // namespace

StabilityReport check_stability(const TissueSpec& t,
                                const std::array<GrasperSpec, rt::kGraspers>& graspers) noexcept {
  StabilityReport r;
  double kg = 0.0;
  for (const auto& g : graspers) kg = std::max(kg, g.spring_n_per_m);
  const double k_node = node_link_stiffness(t) + kg;
  r.substep_s = t.time_step_s / t.substeps;
  r.omega_max_rad_s = std::sqrt(2.0 * k_node / t.node_mass_kg);
  r.h_omega = r.substep_s * r.omega_max_rad_s;
  r.h_damping = r.substep_s * t.damping;
  r.ok = std::isfinite(r.h_omega) && r.h_omega <= kMaxDtOmega && r.h_damping <= kMaxDtDamping;
  return r;
}

Tissue::Tissue(const Scene& scene)
    : nx_(scene.tissue.nodes[0]),
      ny_(scene.tissue.nodes[1]),
      nz_(scene.tissue.nodes[2]),
      n_(nx_ * ny_ * nz_),
      spacing_(scene.tissue.spacing_m),
      dt_(scene.tissue.time_step_s),
      substeps_(std::max(1, scene.tissue.substeps)),
      mass_(static_cast<Real>(scene.tissue.node_mass_kg)),
      damping_(static_cast<Real>(scene.tissue.damping)),
      gravity_(static_cast<Real>(scene.tissue.gravity_m_per_s2)),
      stability_(check_stability(scene.tissue, scene.graspers)),
      planar_sheet_(nz_ == 1 && scene.tissue.gravity_m_per_s2 == 0.0),
      planar_(planar_sheet_) {
  const auto n = static_cast<std::size_t>(n_);
  for (auto* a : {&x0_, &y0_, &z0_}) a->assign(n, 0.0);
  for (auto* a : {&ux_, &uy_, &uz_, &vx_, &vy_, &vz_, &fx_, &fy_, &fz_, &tx_, &ty_, &tz_})
    a->assign(n, Real{0});
  free_.assign(n, Real{1});
  const bool lateral = scene.tissue.fixed == "lateral";
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const auto m = static_cast<std::size_t>(node_index(i, j, k));
        x0_[m] = i * spacing_;
        y0_[m] = j * spacing_;
        z0_[m] = -k * spacing_;
        if (lateral && (i == 0 || j == 0 || i == nx_ - 1 || j == ny_ - 1)) free_[m] = 0;
      }
  const double ks = scene.tissue.stiffness_n_per_m;
  const double ksh = scene.tissue.shear_stiffness_n_per_m;
  const double kb = scene.tissue.bending_stiffness_n_per_m;
  add_family(1, 0, 0, ks);
  add_family(0, 1, 0, ks);
  add_family(0, 0, 1, ks);
  add_family(1, 1, 0, ksh);
  add_family(1, -1, 0, ksh);
  add_family(1, 0, 1, ksh);
  add_family(1, 0, -1, ksh);
  add_family(0, 1, 1, ksh);
  add_family(0, 1, -1, ksh);
  add_family(2, 0, 0, kb);
  add_family(0, 2, 0, kb);
  add_family(0, 0, 2, kb);
  for (int g = 0; g < rt::kGraspers; ++g) {
    const auto& gs = scene.graspers[static_cast<std::size_t>(g)];
    const auto ug = static_cast<std::size_t>(g);
    tgp_node_[ug] = node_index(gs.node[0], gs.node[1], 0);
    const int r = std::clamp(gs.jaw_radius_nodes, 0, 1);
    int count = 0;
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di) {
        const int i = gs.node[0] + di, j = gs.node[1] + dj;
        if (i < 0 || j < 0 || i >= nx_ || j >= ny_) continue;
        patch_[ug][static_cast<std::size_t>(count++)] = node_index(i, j, 0);
      }
    patch_count_[ug] = count;
    grasp_k_[ug] = static_cast<Real>(gs.spring_n_per_m / count);
  }
  for (int t = 0; t < rt::kTtps; ++t) {
    const auto& ts = scene.targets[static_cast<std::size_t>(t)];
    ttp_node_[static_cast<std::size_t>(t)] = node_index(ts.node[0], ts.node[1], 0);
  }
  reset();
}

void Tissue::add_family(int di, int dj, int dk, double stiffness) {
  if (stiffness <= 0.0) return;
  if (std::abs(di) >= nx_ || std::abs(dj) >= ny_ || std::abs(dk) >= nz_) return;
  int offset = di + nx_ * (dj + ny_ * dk);
  if (offset < 0) {
    di = -di, dj = -dj, dk = -dk;
    offset = -offset;
  }
  Family f;
  f.offset = offset;
  f.dx = static_cast<Real>(di * spacing_);
  f.dy = static_cast<Real>(dj * spacing_);
  f.dz = static_cast<Real>(-dk * spacing_);
  f.rest = static_cast<Real>(spacing_ * std::sqrt(double(di * di + dj * dj + dk * dk)));
  f.k.assign(static_cast<std::size_t>(n_ - offset), Real{0});
  for (int m = 0; m < n_ - offset; ++m) {
    const int i = m % nx_, j = (m / nx_) % ny_, k = m / (nx_ * ny_);
    const int i2 = i + di, j2 = j + dj, k2 = k + dk;
    if (i2 < 0 || i2 >= nx_ || j2 < 0 || j2 >= ny_ || k2 < 0 || k2 >= nz_) continue;
    f.k[static_cast<std::size_t>(m)] = static_cast<Real>(stiffness);
    ++link_count_;
  }
  families_.push_back(std::move(f));
}

void Tissue::reset() noexcept {
  for (auto* a : {&ux_, &uy_, &uz_, &vx_, &vy_, &vz_}) std::fill(a->begin(), a->end(), Real{0});
  for (int g = 0; g < rt::kGraspers; ++g) grasper_[static_cast<std::size_t>(g)] = grasper_home(g);
  steps_ = 0;
}

hal::Vec2 Tissue::grasper_home(int g) const noexcept {
  const auto m = static_cast<std::size_t>(tgp_node_[static_cast<std::size_t>(g)]);
  return {x0_[m], y0_[m]};
}

void Tissue::set_grasper_positions(const std::array<hal::Vec2, rt::kGraspers>& p) noexcept {
  grasper_ = p;
}

void Tissue::step() noexcept {
  const Real h = static_cast<Real>(dt_ / substeps_);
  for (int s = 0; s < substeps_; ++s) substep(h);
  ++steps_;
}

namespace {

using Real = Tissue::Real;

// The link kernels come in an AVX2 and a baseline version (simd_clones.hpp).

// The kernels take plain restrict pointers so that GCC vectorises them (it does
// not through the vectors' members).
//
// Link force of every pair (m, m + o) with rest vector d and rest length L,
// masked by k[m]: k*(l - L) along e/l, e = d + u[m + o] - u[m]. l > 0 unless the
// link collapses completely; the max() only guards the divide.
TISSUEQ_SIMD_CLONES void link_forces(int len, int o, const Real* __restrict ux,
                                     const Real* __restrict uy, const Real* __restrict uz,
                                     const Real* __restrict k, Real dx, Real dy, Real dz, Real rest,
                                     Real* __restrict tx, Real* __restrict ty, Real* __restrict tz,
                                     Real* __restrict fx, Real* __restrict fy,
                                     Real* __restrict fz) noexcept {
  for (int m = 0; m < len; ++m) {
    const Real ex = dx + (ux[m + o] - ux[m]);
    const Real ey = dy + (uy[m + o] - uy[m]);
    const Real ez = dz + (uz[m + o] - uz[m]);
    const Real l = std::sqrt(ex * ex + ey * ey + ez * ez);
    const Real s = k[m] * (l - rest) / std::max(l, Real{1e-12F});
    tx[m] = s * ex;
    ty[m] = s * ey;
    tz[m] = s * ez;
    fx[m] += tx[m];
    fy[m] += ty[m];
    fz[m] += tz[m];
  }
}

// The reaction on the other end: f[m + o] -= t[m]. A pass of its own (the
// action f[m] += t[m] is added in link_forces) so that neither loop has a
// loop-carried dependence (o may be 1).
TISSUEQ_SIMD_CLONES void react(int len, int o, const Real* __restrict tx, const Real* __restrict ty,
                               const Real* __restrict tz, Real* __restrict fx, Real* __restrict fy,
                               Real* __restrict fz) noexcept {
  Real* __restrict gx = fx + o;
  Real* __restrict gy = fy + o;
  Real* __restrict gz = fz + o;
  for (int m = 0; m < len; ++m) {
    gx[m] -= tx[m];
    gy[m] -= ty[m];
    gz[m] -= tz[m];
  }
}

// link_forces without the z components, for a planar sheet (see substep):
// the same x and y sums, with ez*ez left out of l^2 (it is +0 there).
TISSUEQ_SIMD_CLONES void link_forces_xy(int len, int o, const Real* __restrict ux,
                                        const Real* __restrict uy, const Real* __restrict k,
                                        Real dx, Real dy, Real rest, Real* __restrict tx,
                                        Real* __restrict ty, Real* __restrict fx,
                                        Real* __restrict fy) noexcept {
  for (int m = 0; m < len; ++m) {
    const Real ex = dx + (ux[m + o] - ux[m]);
    const Real ey = dy + (uy[m + o] - uy[m]);
    const Real l = std::sqrt(ex * ex + ey * ey);
    const Real s = k[m] * (l - rest) / std::max(l, Real{1e-12F});
    tx[m] = s * ex;
    ty[m] = s * ey;
    fx[m] += tx[m];
    fy[m] += ty[m];
  }
}

TISSUEQ_SIMD_CLONES void react_xy(int len, int o, const Real* __restrict tx,
                                  const Real* __restrict ty, Real* __restrict fx,
                                  Real* __restrict fy) noexcept {
  Real* __restrict gx = fx + o;
  Real* __restrict gy = fy + o;
  for (int m = 0; m < len; ++m) {
    gx[m] -= tx[m];
    gy[m] -= ty[m];
  }
}

// Symplectic Euler with GEL's damping -k_dpos*m*v: a = f/m - k_dpos*v;
// v += h*a (0 on fixed nodes); u += h*v.
TISSUEQ_SIMD_CLONES void integrate(int n, Real h, Real inv_m, Real c, const Real* __restrict fr,
                                   const Real* __restrict f, Real* __restrict v,
                                   Real* __restrict u) noexcept {
  for (int m = 0; m < n; ++m) {
    v[m] = fr[m] * (v[m] + h * (f[m] * inv_m - c * v[m]));
    u[m] += h * v[m];
  }
}

void fill(int n, Real value, Real* __restrict f) noexcept {
  for (int m = 0; m < n; ++m) f[m] = value;
}

}  // namespace

// A planar sheet (one layer, no gravity: planar_sheet_) keeps every z
// displacement, velocity and force at 0 (no link or grasper spring has a z
// component: ez = 0 + (0 - 0), fz = 0, so vz and uz stay 0), and ez*ez = +0
// adds nothing to a link's l^2; so leaving z out (planar_) computes the very
// same x and y bits, in the same order, with a third less work.
void Tissue::substep(Real h) noexcept {
  const int n = n_;
  const bool z = !planar_;
  fill(n, 0, fx_.data());
  fill(n, 0, fy_.data());
  if (z) fill(n, -mass_ * gravity_, fz_.data());
  // Links, one family at a time over contiguous index ranges: no gathers.
  for (const Family& f : families_) {
    const int len = n - f.offset;
    if (!z) {
      link_forces_xy(len, f.offset, ux_.data(), uy_.data(), f.k.data(), f.dx, f.dy, f.rest,
                     tx_.data(), ty_.data(), fx_.data(), fy_.data());
      react_xy(len, f.offset, tx_.data(), ty_.data(), fx_.data(), fy_.data());
      continue;
    }
    link_forces(len, f.offset, ux_.data(), uy_.data(), uz_.data(), f.k.data(), f.dx, f.dy, f.dz,
                f.rest, tx_.data(), ty_.data(), tz_.data(), fx_.data(), fy_.data(), fz_.data());
    react(len, f.offset, tx_.data(), ty_.data(), tz_.data(), fx_.data(), fy_.data(), fz_.data());
  }
  for (std::size_t g = 0; g < rt::kGraspers; ++g) {
    const Real kg = grasp_k_[g];
    const auto c = static_cast<std::size_t>(tgp_node_[g]);
    const auto& p = grasper_[g];
    for (int q = 0; q < patch_count_[g]; ++q) {
      // Target: the grasper plus this node's rest offset from the TGP.
      const auto m = static_cast<std::size_t>(patch_[g][static_cast<std::size_t>(q)]);
      fx_[m] +=
          kg * static_cast<Real>(p.x + (x0_[m] - x0_[c]) - x0_[m] - static_cast<double>(ux_[m]));
      fy_[m] +=
          kg * static_cast<Real>(p.y + (y0_[m] - y0_[c]) - y0_[m] - static_cast<double>(uy_[m]));
      if (z) fz_[m] += kg * (-uz_[m]);
    }
  }
  const Real inv_m = Real{1} / mass_;
  integrate(n, h, inv_m, damping_, free_.data(), fx_.data(), vx_.data(), ux_.data());
  integrate(n, h, inv_m, damping_, free_.data(), fy_.data(), vy_.data(), uy_.data());
  if (z) integrate(n, h, inv_m, damping_, free_.data(), fz_.data(), vz_.data(), uz_.data());
}

Vec3 Tissue::rest_position(int n) const noexcept {
  const auto m = static_cast<std::size_t>(n);
  return {x0_[m], y0_[m], z0_[m]};
}

Vec3 Tissue::position(int n) const noexcept {
  const auto m = static_cast<std::size_t>(n);
  return {x0_[m] + ux_[m], y0_[m] + uy_[m], z0_[m] + uz_[m]};
}

void Tissue::positions(int count, double* x, double* y, double* z) const noexcept {
  const int n = std::clamp(count, 0, n_);
  for (int m = 0; m < n; ++m) {
    const auto k = static_cast<std::size_t>(m);
    x[m] = x0_[k] + ux_[k];
    y[m] = y0_[k] + uy_[k];
    z[m] = z0_[k] + uz_[k];
  }
}

Vec3 Tissue::velocity(int n) const noexcept {
  const auto m = static_cast<std::size_t>(n);
  return {vx_[m], vy_[m], vz_[m]};
}

Vec3 Tissue::surface_point(double xr, double yr) const noexcept {
  const double fi = std::clamp(xr / spacing_, 0.0, double(nx_ - 1));
  const double fj = std::clamp(yr / spacing_, 0.0, double(ny_ - 1));
  const int i = std::min(static_cast<int>(fi), nx_ - 2);
  const int j = std::min(static_cast<int>(fj), ny_ - 2);
  const double a = fi - i, b = fj - j;
  const Vec3 p00 = position(node_index(i, j)), p10 = position(node_index(i + 1, j));
  const Vec3 p01 = position(node_index(i, j + 1)), p11 = position(node_index(i + 1, j + 1));
  auto mix = [&](double q00, double q10, double q01, double q11) {
    return (1 - a) * (1 - b) * q00 + a * (1 - b) * q10 + (1 - a) * b * q01 + a * b * q11;
  };
  return {mix(p00.x, p10.x, p01.x, p11.x), mix(p00.y, p10.y, p01.y, p11.y),
          mix(p00.z, p10.z, p01.z, p11.z)};
}

double Tissue::kinetic_energy() const noexcept {
  double e = 0.0;
  for (std::size_t m = 0; m < static_cast<std::size_t>(n_); ++m)
    e += double(vx_[m]) * vx_[m] + double(vy_[m]) * vy_[m] + double(vz_[m]) * vz_[m];
  return 0.5 * double(mass_) * e;
}

double Tissue::potential_energy() const noexcept {
  double e = 0.0;
  for (const Family& f : families_) {
    for (int m = 0; m < n_ - f.offset; ++m) {
      const auto a = static_cast<std::size_t>(m), b = static_cast<std::size_t>(m + f.offset);
      const double ex = double(f.dx) + ux_[b] - ux_[a];
      const double ey = double(f.dy) + uy_[b] - uy_[a];
      const double ez = double(f.dz) + uz_[b] - uz_[a];
      const double d = std::sqrt(ex * ex + ey * ey + ez * ez) - f.rest;
      e += 0.5 * f.k[a] * d * d;
    }
  }
  for (std::size_t g = 0; g < rt::kGraspers; ++g) {
    const auto c = static_cast<std::size_t>(tgp_node_[g]);
    for (int q = 0; q < patch_count_[g]; ++q) {
      const auto m = static_cast<std::size_t>(patch_[g][static_cast<std::size_t>(q)]);
      const double dx = grasper_[g].x + (x0_[m] - x0_[c]) - (x0_[m] + ux_[m]);
      const double dy = grasper_[g].y + (y0_[m] - y0_[c]) - (y0_[m] + uy_[m]);
      const double dz = uz_[m];
      e += 0.5 * grasp_k_[g] * (dx * dx + dy * dy + dz * dz);
    }
  }
  return e;
}

bool Tissue::finite() const noexcept {
  for (const auto* a : {&ux_, &uy_, &uz_, &vx_, &vy_, &vz_})
    for (Real x : *a)
      if (!std::isfinite(x)) return false;
  return true;
}

std::uint64_t Tissue::state_hash() const noexcept {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](const void* p, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < bytes; ++i) {
      h ^= c[i];
      h *= 1099511628211ULL;
    }
  };
  for (const auto* a : {&ux_, &uy_, &uz_, &vx_, &vy_, &vz_})
    mix(a->data(), a->size() * sizeof(Real));
  mix(grasper_.data(), sizeof(grasper_));
  return h;
}

}  // namespace tissueq::sim
