// Range and cross-field checks of a scene (see scene_loader.hpp).
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "tissueq/sim/tissue.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::system {

namespace {

using sim::CameraSpec;
using sim::Scene;
using sim::StabilityReport;
using sim::TissueSpec;
using sim::WorkspaceSpec;

class Checker {
 public:
  Checker(const Scene& s, const FieldLines& lines) : s_(s), lines_(lines) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    const std::string src = s_.source.empty() ? (s_.name.empty() ? "scene" : s_.name) : s_.source;
    fail_at_field(src, lines_, field, what);
  }

  void range(double v, double lo, double hi, const std::string& field, const char* unit) const {
    if (!(v >= lo && v <= hi))
      fail(field, num(v) + " is outside [" + num(lo) + ", " + num(hi) + "] " + unit);
  }
  void positive(double v, double hi, const std::string& field, const char* unit) const {
    if (!(v > 0 && v <= hi)) fail(field, num(v) + " must be in (0, " + num(hi) + "] " + unit);
  }
  static std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }

  void run() const;

 private:
  void ports() const;  // graspers[].port_m: both or neither, above the plane, reaching the box

  const Scene& s_;
  const FieldLines& lines_;
};

void Checker::run() const {
  const TissueSpec& t = s_.tissue;
  const int nx = t.nodes[0], ny = t.nodes[1], nz = t.nodes[2];
  if (nx < 3 || ny < 3 || nz < 1 || nx > 400 || ny > 400 || nz > 20)
    fail("tissue.nodes", "needs 3 <= nx, ny <= 400 and 1 <= nz <= 20");
  positive(t.spacing_m, 0.05, "tissue.spacing_m", "m");
  positive(t.node_mass_kg, 1.0, "tissue.node_mass_kg", "kg");
  positive(t.stiffness_n_per_m, 1e5, "tissue.stiffness_n_per_m", "N/m");
  range(t.shear_stiffness_n_per_m, 0, 1e5, "tissue.shear_stiffness_n_per_m", "N/m");
  range(t.bending_stiffness_n_per_m, 0, 1e5, "tissue.bending_stiffness_n_per_m", "N/m");
  range(t.damping, 0, 1e4, "tissue.damping", "1/s");
  if (t.fixed != "lateral" && t.fixed != "none")
    fail("tissue.fixed", "'" + t.fixed + "' is not one of: lateral, none");
  range(t.gravity_m_per_s2, 0, 100, "tissue.gravity_m_per_s2", "m/s^2");
  positive(t.time_step_s, 0.01, "tissue.time_step_s", "s");
  if (t.substeps < 1 || t.substeps > 100) fail("tissue.substeps", "must be in [1, 100]");

  const bool lateral = t.fixed == "lateral";
  auto on_grid = [&](const std::array<int, 2>& n, const std::string& f) {
    char b[128];
    if (n[0] < 0 || n[0] >= nx || n[1] < 0 || n[1] >= ny) {
      std::snprintf(b, sizeof b, "(%d, %d) is outside the %d x %d grid", n[0], n[1], nx, ny);
      fail(f, b);
    }
    if (lateral && (n[0] == 0 || n[1] == 0 || n[0] == nx - 1 || n[1] == ny - 1)) {
      std::snprintf(b, sizeof b, "(%d, %d) is on a fixed lateral face", n[0], n[1]);
      fail(f, b);
    }
  };
  for (int g = 0; g < rt::kGraspers; ++g) {
    const std::string f = "graspers[" + std::to_string(g) + "]";
    on_grid(s_.graspers[static_cast<std::size_t>(g)].node, f + ".node");
    positive(s_.graspers[static_cast<std::size_t>(g)].spring_n_per_m, 1e5, f + ".spring_n_per_m",
             "N/m");
    const auto& gs = s_.graspers[static_cast<std::size_t>(g)];
    if (gs.jaw_radius_nodes < 0 || gs.jaw_radius_nodes > 1)
      fail(f + ".jaw_radius_nodes", "must be 0 (the node) or 1 (its 3 x 3 patch)");
    const int r = gs.jaw_radius_nodes;
    if (lateral && (gs.node[0] - r <= 0 || gs.node[1] - r <= 0 || gs.node[0] + r >= nx - 1 ||
                    gs.node[1] + r >= ny - 1))
      fail(f + ".node", "the jaws would hold a node of a fixed lateral face");
    // NaN is "unset" (the default direction); anything else must be a number.
    if (!std::isnan(gs.shaft_azimuth_deg))
      range(gs.shaft_azimuth_deg, -360.0, 360.0, f + ".shaft_azimuth_deg", "deg");
    // Up to 80 deg from vertical: a flatter shaft would lie on the tissue.
    range(gs.shaft_lean_deg, 0.0, 80.0, f + ".shaft_lean_deg", "deg");
  }
  {
    const auto& a = s_.graspers[0];
    const auto& b = s_.graspers[1];
    const int reach = a.jaw_radius_nodes + b.jaw_radius_nodes;
    if (std::abs(a.node[0] - b.node[0]) <= reach && std::abs(a.node[1] - b.node[1]) <= reach &&
        a.node != b.node)
      fail("graspers[1].node", "its jaws overlap those of graspers[0]");
  }
  for (int g = 0; g < rt::kGraspers; ++g)
    for (int i = 0; i < rt::kTtps; ++i) {
      const auto& gs = s_.graspers[static_cast<std::size_t>(g)];
      const auto& tn = s_.targets[static_cast<std::size_t>(i)].node;
      if (tn != gs.node && std::abs(tn[0] - gs.node[0]) <= gs.jaw_radius_nodes &&
          std::abs(tn[1] - gs.node[1]) <= gs.jaw_radius_nodes)
        fail("targets[" + std::to_string(i) + "].node",
             "lies inside the jaws of graspers[" + std::to_string(g) + "]");
    }
  for (int i = 0; i < rt::kTtps; ++i) {
    const std::string f = "targets[" + std::to_string(i) + "]";
    on_grid(s_.targets[static_cast<std::size_t>(i)].node, f + ".node");
    positive(s_.targets[static_cast<std::size_t>(i)].radius_m, 2.0 * t.spacing_m, f + ".radius_m",
             "m");
  }
  if (s_.graspers[0].node == s_.graspers[1].node)
    fail("graspers[1].node", "same node as graspers[0]");
  if (s_.targets[0].node == s_.targets[1].node) fail("targets[1].node", "same node as targets[0]");
  for (int g = 0; g < rt::kGraspers; ++g)
    for (int i = 0; i < rt::kTtps; ++i)
      if (s_.graspers[static_cast<std::size_t>(g)].node ==
          s_.targets[static_cast<std::size_t>(i)].node)
        fail("targets[" + std::to_string(i) + "].node",
             "same node as graspers[" + std::to_string(g) + "]");

  // The bound that fails names its field: damping for h*damping, the
  // stiffness (with the springs and the mass) for h*omega_max.
  const StabilityReport st = sim::check_stability(t, s_.graspers);
  const std::string h = "unstable: substep h = " + num(st.substep_s) + " s gives ";
  if (!(st.h_damping <= sim::kMaxDtDamping))
    fail("tissue.damping", h + "h*damping = " + num(st.h_damping) + " (max " +
                               num(sim::kMaxDtDamping) +
                               "); lower the damping or raise tissue.substeps");
  if (!st.ok)
    fail("tissue.stiffness_n_per_m",
         h + "h*omega_max = " + num(st.h_omega) + " (max " + num(sim::kMaxDtOmega) +
             "); lower the stiffness (or the grasper springs), raise the node mass or "
             "tissue.substeps");

  const WorkspaceSpec& w = s_.workspace;
  const double ext_x = (nx - 1) * t.spacing_m, ext_y = (ny - 1) * t.spacing_m;
  for (int a = 0; a < 2; ++a) {
    const double ext = a == 0 ? ext_x : ext_y;
    const auto ua = static_cast<std::size_t>(a);
    if (!(w.min_m[ua] >= 0 && w.min_m[ua] < w.max_m[ua] && w.max_m[ua] <= ext))
      fail("workspace.min_m",
           "the box must satisfy 0 <= min < max <= the sheet's extent (" + num(ext) + " m)");
  }
  positive(w.grasper_height_m, 0.05, "workspace.grasper_height_m", "m");
  positive(w.grasper_radius_m, 0.02, "workspace.grasper_radius_m", "m");
  auto inside = [&](double x, double y) {
    return x >= w.min_m[0] && x <= w.max_m[0] && y >= w.min_m[1] && y <= w.max_m[1];
  };
  for (int g = 0; g < rt::kGraspers; ++g) {
    const auto& n = s_.graspers[static_cast<std::size_t>(g)].node;
    const double x = n[0] * t.spacing_m, y = n[1] * t.spacing_m;
    if (!inside(x, y))
      fail("graspers[" + std::to_string(g) + "].node", "rest position is outside the workspace");
    if (s_.desired.from_offsets) {
      const auto& o = s_.desired.from_grasper_offsets_m[static_cast<std::size_t>(g)];
      if (!inside(x + o[0], y + o[1]))
        fail("desired.from_grasper_offsets_m[" + std::to_string(g) + "]",
             "moves the grasper outside the workspace");
    }
  }
  positive(s_.desired.settle_s, 60, "desired.settle_s", "s");

  const CameraSpec& c = s_.camera;
  const int W = c.resolution[0], H = c.resolution[1];
  if (W < 16 || H < 16 || W > 4096 || H > 4096)
    fail("camera.resolution", "needs 16 <= width, height <= 4096");
  range(c.fov_y_deg, 1, 150, "camera.fov_y_deg", "degrees");
  if (c.position_m[2] <= t.spacing_m)
    fail("camera.position_m", "z = " + num(c.position_m[2]) +
                                  " m: the camera must be above the tissue (z > " +
                                  num(t.spacing_m) + " m)");
  const double fx = c.look_at_m[0] - c.position_m[0], fy = c.look_at_m[1] - c.position_m[1],
               fz = c.look_at_m[2] - c.position_m[2];
  const double fl = std::sqrt(fx * fx + fy * fy + fz * fz);
  if (fl < 1e-6) fail("camera.look_at_m", "coincides with camera.position_m");
  if (fz >= 0)
    fail("camera.look_at_m", "the camera must look down at the tissue (look_at z < position z)");
  const double ul = std::sqrt(c.up[0] * c.up[0] + c.up[1] * c.up[1] + c.up[2] * c.up[2]);
  if (ul < 1e-9) fail("camera.up", "must not be zero");
  const double cosang = std::fabs(fx * c.up[0] + fy * c.up[1] + fz * c.up[2]) / (fl * ul);
  if (cosang > 0.999) fail("camera.up", "is parallel to the viewing direction");
  if (!s_.desired.from_offsets)
    for (int i = 0; i < rt::kTtps; ++i) {
      const auto& p = s_.desired.pixels[static_cast<std::size_t>(i)];
      if (p[0] < 0 || p[0] > W - 1 || p[1] < 0 || p[1] > H - 1)
        fail("desired.pixels[" + std::to_string(i) + "]",
             "is outside the " + std::to_string(W) + " x " + std::to_string(H) + " image");
    }

  positive(s_.actions.step_m, 0.01, "actions.step_m", "m");
  positive(s_.actions.move_s, 10, "actions.move_s", "s");
  range(s_.actions.settle_s, 0, 10, "actions.settle_s", "s");
  if (s_.training.episodes < 1 || s_.training.episodes > sim::kMaxEpisodes)
    fail("training.episodes", "must be in [1, " + std::to_string(sim::kMaxEpisodes) + "]");
  if (s_.training.actions_per_episode < 1 ||
      s_.training.actions_per_episode > sim::kMaxActionsPerEpisode)
    fail("training.actions_per_episode",
         "must be in [1, " + std::to_string(sim::kMaxActionsPerEpisode) + "]");
  const long long total = static_cast<long long>(s_.training.episodes) *
                          static_cast<long long>(s_.training.actions_per_episode);
  if (total > sim::kMaxTrainingActions)
    fail("training.actions_per_episode",
         "episodes x actions_per_episode = " + std::to_string(total) + " exceeds " +
             std::to_string(sim::kMaxTrainingActions) + " (train keeps a record of every action)");
  if (!(s_.training.gamma >= 0 && s_.training.gamma < 1))
    fail("training.gamma", "must be in [0, 1)");
  positive(s_.training.success_reward, 1e6, "training.success_reward", "");
  ports();
}

// The ports (issue 16): the instruments must reach the whole workspace box in
// the grasper plane, so that the supervisor's Cartesian limits keep the
// controller clear of the joint limits (its configure() refuses otherwise).
void Checker::ports() const {
  const bool a = s_.graspers[0].has_port, b = s_.graspers[1].has_port;
  if (a != b)
    fail(std::string("graspers[") + (a ? "1" : "0") + "]",
         "port_m: give both graspers a port or neither");
  if (!a) return;
  kinematics::ArmKinematics k;
  for (int g = 0; g < rt::kGraspers; ++g) {
    const std::string f = "graspers[" + std::to_string(g) + "].port_m";
    const kinematics::RcmInstrument& in = s_.graspers[static_cast<std::size_t>(g)].instrument;
    if (!(in.port_m.z - s_.workspace.grasper_height_m > in.limits.near_port_m))
      fail(f, "z = " + num(in.port_m.z) + " m: the port must be above the grasper plane (z = " +
                  num(s_.workspace.grasper_height_m) + " m) by more than near_port_m (" +
                  num(in.limits.near_port_m) + " m)");
  }
  if (!k.configure(sim::scene_kinematics(s_))) fail("graspers", "port_m: invalid instruments");
  const WorkspaceSpec& w = s_.workspace;
  for (int g = 0; g < rt::kGraspers; ++g) {
    rt::Vec2 at{};
    const kinematics::Refused r =
        k.reaches(g, {w.min_m[0], w.min_m[1]}, {w.max_m[0], w.max_m[1]}, at);
    if (r)
      fail("graspers[" + std::to_string(g) + "].port_m",
           std::string("the instrument cannot reach the workspace point (") + num(at.x) + ", " +
               num(at.y) + ") m: " + kinematics::to_string(r.refusal) +
               " (move the port or widen its limits)");
  }
}

}  // namespace

void validate_scene(const sim::Scene& scene, const FieldLines& lines) {
  Checker(scene, lines).run();
}

}  // namespace tissueq::system
