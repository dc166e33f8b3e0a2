// The generator's distributions: one table per family (docs/simulation.md
// "Generated scenes" lists the same numbers), and the scene text of a draw.
#include "scene_draw.hpp"

#include <cmath>
#include <cstdio>

#include "tissueq/sim/tissue.hpp"

namespace tissueq::system::scene_draw {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSpacing = 0.004;  // C1-C4's 25 x 25 x 1 sheet, 4 mm links
constexpr int kNodes = 25;

struct Ranges {
  double dist_lo, dist_hi;      // camera distance to its look-at point, m
  double elev_lo, elev_hi;      // camera elevation above the tissue plane, deg
  double roll_max;              // roll uniform in [-roll_max, roll_max], deg
  double fov_lo, fov_hi;        // vertical field of view, deg
  int res_choices;              // the first n of kResolutions
  double look_jitter_m;         // look-at: the work's centroid +- this, per axis
  double stiff_lo, stiff_hi;    // factor on C1-C4's 5 / 5 / 1 N/m, log-uniform
  double damp_lo, damp_hi;      // 1/s
  double spring_lo, spring_hi;  // grasper springs, N/m
  double sep_lo, sep_hi;        // grasper to grasper, nodes
  double reach_lo, reach_hi;    // TTP k to grasper k, nodes
  double offset_lo_mm;          // goal offset magnitude from this ...
  double offset_hi_mm;          // ... to this (at most the stretch cap)
  double shaft_jitter_deg;      // about the lateral direction
  double lean_lo, lean_hi;      // shaft lean from vertical, deg
};

constexpr std::array<std::array<int, 2>, 3> kResolutions{{{640, 480}, {800, 600}, {480, 360}}};

// paper-like: C1-C4's values and spreads (camera 0.136 m away at 54-62 deg
// elevation, fov 32, 640 x 480, k = 5, damping 20, springs 60, graspers 6-9
// nodes apart, TTPs 3-4 nodes from a grasper, offsets 9-15 mm).
constexpr Ranges kPaperLike{0.125, 0.145, 50, 65, 0, 30, 34,  1, 0.004, 0.8, 1.25, 16,
                            24,    55,    65, 6,  9, 3,  4.5, 8, 15.2,  15,  28.6, 28.6};
// wide: oblique, far/near, rolled cameras, 2x softer/stiffer tissue, goals up
// to the stretch cap.
constexpr Ranges kWide{0.09, 0.20, 35, 85, 180, 24, 45, 3, 0.012, 0.5, 2.0, 12,
                       40,   40,   90, 4,  11,  2,  6,  4, 1e9,   30,  20,  40};

double rad(double d) {
  return d * kPi / 180.0;
}
double wrap180(double a) {
  while (a > 180.0) a -= 360.0;
  while (a <= -180.0) a += 360.0;
  return a;
}

std::array<int, 2> node_near(std::array<int, 2> from, double dist, double angle) {
  return {from[0] + static_cast<int>(std::lround(dist * std::cos(angle))),
          from[1] + static_cast<int>(std::lround(dist * std::sin(angle)))};
}

// The least substeps (1..100) that keep the drawn tissue inside the bound.
int substeps_for(const Drawn& d) {
  sim::TissueSpec t;
  t.stiffness_n_per_m = d.stiffness;
  t.shear_stiffness_n_per_m = d.shear;
  t.bending_stiffness_n_per_m = d.bending;
  t.damping = d.draw.damping;
  std::array<sim::GrasperSpec, rt::kGraspers> g{};
  for (auto& gs : g) gs.spring_n_per_m = d.draw.grasper_spring_n_per_m;
  for (t.substeps = 1; t.substeps < 100; ++t.substeps)
    if (sim::check_stability(t, g).ok) break;
  return t.substeps;
}

void place_camera(const Ranges& r, learning::Rng& rng, Drawn& d) {
  SceneDraw& s = d.draw;
  s.camera_distance_m = rng.uniform(r.dist_lo, r.dist_hi);
  s.azimuth_deg = wrap180(rng.uniform(-180.0, 180.0));
  s.elevation_deg = rng.uniform(r.elev_lo, r.elev_hi);
  s.roll_deg = r.roll_max > 0 ? rng.uniform(-r.roll_max, r.roll_max) : 0.0;
  s.fov_deg = rng.uniform(r.fov_lo, r.fov_hi);
  s.resolution = kResolutions[static_cast<std::size_t>(rng.below(r.res_choices))];
  double cx = 0, cy = 0;  // centroid of the grasped and marked nodes
  for (int k = 0; k < 2; ++k) {
    cx += (s.grasp[k][0] + s.target[k][0]) * kSpacing / 4.0;
    cy += (s.grasp[k][1] + s.target[k][1]) * kSpacing / 4.0;
  }
  d.look_at_m = {cx + rng.uniform(-r.look_jitter_m, r.look_jitter_m),
                 cy + rng.uniform(-r.look_jitter_m, r.look_jitter_m), 0.0};
  const double az = rad(s.azimuth_deg), el = rad(s.elevation_deg);
  const std::array<double, 3> back{std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                   std::sin(el)};  // from the look-at point to the camera
  for (int a = 0; a < 3; ++a) d.position_m[a] = d.look_at_m[a] + s.camera_distance_m * back[a];
  // Roll 0 is `up: [0, 0, 1]` (C1-C4); roll turns it about the view axis.
  // right = (sin az, -cos az, 0), up0 = (-sin el cos az, -sin el sin az, cos el).
  const std::array<double, 3> right{std::sin(az), -std::cos(az), 0.0};
  const std::array<double, 3> up0{-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az),
                                  std::cos(el)};
  const double ro = rad(s.roll_deg);
  for (int a = 0; a < 3; ++a) d.up[a] = std::cos(ro) * up0[a] + std::sin(ro) * right[a];
}

// Shafts lateral to the camera, as a surgeon places ports: along the image's
// horizontal axis, each grasper's shaft on its own side of the pair.
void place_shafts(const Ranges& r, learning::Rng& rng, Drawn& d) {
  SceneDraw& s = d.draw;
  const double lateral = s.azimuth_deg + 90.0;
  const double side = (s.grasp[1][0] - s.grasp[0][0]) * std::cos(rad(lateral)) +
                      (s.grasp[1][1] - s.grasp[0][1]) * std::sin(rad(lateral));
  const double g1 = side >= 0 ? lateral : lateral + 180.0;
  s.shaft_azimuth_deg = {wrap180(g1 + 180.0 + rng.uniform(-r.shaft_jitter_deg, r.shaft_jitter_deg)),
                         wrap180(g1 + rng.uniform(-r.shaft_jitter_deg, r.shaft_jitter_deg))};
  d.lean_deg = r.lean_lo == r.lean_hi ? r.lean_lo : rng.uniform(r.lean_lo, r.lean_hi);
}

}  // namespace

Drawn draw(SceneFamily family, double max_stretch_m, learning::Rng& rng) {
  const Ranges& r = family == SceneFamily::wide ? kWide : kPaperLike;
  Drawn d;
  SceneDraw& s = d.draw;
  // Nodes first (the camera looks at them): grasper 0 anywhere that leaves
  // room, grasper 1 sep nodes away, TTP k reach nodes from grasper k.
  s.grasp[0] = {6 + rng.below(kNodes - 12), 6 + rng.below(kNodes - 12)};
  s.grasp[1] = node_near(s.grasp[0], rng.uniform(r.sep_lo, r.sep_hi), rng.uniform(0, 2 * kPi));
  for (int k = 0; k < 2; ++k)
    s.target[k] =
        node_near(s.grasp[k], rng.uniform(r.reach_lo, r.reach_hi), rng.uniform(0, 2 * kPi));
  const double k_factor = std::exp(rng.uniform(std::log(r.stiff_lo), std::log(r.stiff_hi)));
  s.stiffness_factor = k_factor;
  d.stiffness = 5.0 * k_factor;
  d.shear = 5.0 * k_factor;
  d.bending = 1.0 * k_factor;
  s.damping = rng.uniform(r.damp_lo, r.damp_hi);
  s.grasper_spring_n_per_m = rng.uniform(r.spring_lo, r.spring_hi);
  s.substeps = substeps_for(d);
  const double hi_mm = std::min(r.offset_hi_mm, max_stretch_m * 1e3);
  for (int k = 0; k < 2; ++k) {
    const double mm = rng.uniform(std::min(r.offset_lo_mm, hi_mm), hi_mm);
    const double a = rng.uniform(0, 2 * kPi);
    // Truncated to 0.01 mm toward zero: the written offset never exceeds the cap.
    for (int c = 0; c < 2; ++c) {
      const double v = mm * (c == 0 ? std::cos(a) : std::sin(a));
      d.offset_m[k][c] = std::trunc(v * 100.0) / 1e5;
    }
    s.offset_mm[k] = std::hypot(d.offset_m[k][0], d.offset_m[k][1]) * 1e3;
  }
  place_camera(r, rng, d);
  place_shafts(r, rng, d);
  return d;
}

std::string scene_yaml(const Drawn& d, const std::string& name, const std::string& header) {
  const SceneDraw& s = d.draw;
  std::string out = header;
  char b[512];
  auto add = [&out, &b](int n) { out.append(b, static_cast<std::size_t>(n)); };
  add(std::snprintf(b, sizeof b, "name: %s\ntissue:\n  nodes: [%d, %d, 1]\n  spacing_m: %.3f\n",
                    name.c_str(), kNodes, kNodes, kSpacing));
  add(std::snprintf(b, sizeof b,
                    "  node_mass_kg: 0.001\n  stiffness_n_per_m: %.4f\n"
                    "  shear_stiffness_n_per_m: %.4f\n  bending_stiffness_n_per_m: %.4f\n"
                    "  damping: %.3f\n  fixed: lateral\n  substeps: %d\ngraspers:\n",
                    d.stiffness, d.shear, d.bending, s.damping, s.substeps));
  for (int k = 0; k < 2; ++k)
    add(std::snprintf(b, sizeof b,
                      "  - { node: [%d, %d], spring_n_per_m: %.3f, shaft_azimuth_deg: %.2f,"
                      " shaft_lean_deg: %.2f }\n",
                      s.grasp[k][0], s.grasp[k][1], s.grasper_spring_n_per_m,
                      s.shaft_azimuth_deg[k], d.lean_deg));
  out += "targets:\n";
  for (int k = 0; k < 2; ++k)
    add(std::snprintf(b, sizeof b, "  - { node: [%d, %d], radius_m: 0.002 }\n", s.target[k][0],
                      s.target[k][1]));
  add(std::snprintf(b, sizeof b,
                    "desired:\n  from_grasper_offsets_m: [[%.5f, %.5f], [%.5f, %.5f]]\n",
                    d.offset_m[0][0], d.offset_m[0][1], d.offset_m[1][0], d.offset_m[1][1]));
  add(std::snprintf(b, sizeof b,
                    "camera:\n  position_m: [%.5f, %.5f, %.5f]\n  look_at_m: [%.5f, %.5f, 0.0]\n"
                    "  up: [%.6f, %.6f, %.6f]\n  fov_y_deg: %.2f\n  resolution: [%d, %d]\n",
                    d.position_m[0], d.position_m[1], d.position_m[2], d.look_at_m[0],
                    d.look_at_m[1], d.up[0], d.up[1], d.up[2], s.fov_deg, s.resolution[0],
                    s.resolution[1]));
  out +=
      "actions: { step_m: 0.001, move_s: 0.05, settle_s: 0.15 }\n"
      "training: { episodes: 10, actions_per_episode: 200, gamma: 0.9, success_reward: 0.08 }\n";
  return out;
}

}  // namespace tissueq::system::scene_draw
