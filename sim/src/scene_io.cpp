// Scene YAML -> Scene, with one-line errors naming file, line and field.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "tissueq/sim/scene_io.hpp"

namespace tissueq::sim {

namespace {

class Parser {
 public:
  Parser(std::string source, FieldLines& lines) : source_(std::move(source)), lines_(lines) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& what) const {
    const int line = at.IsDefined() ? at.Mark().line + 1 : 0;
    throw SceneError(source_ + ":" + std::to_string(line) + ": " + field + ": " + what);
  }

  // The child `key` of map `parent` (path `field`); required ones must exist.
  YAML::Node child(const YAML::Node& parent, const char* key, const std::string& field,
                   bool required) {
    if (!parent.IsMap()) fail(parent, field, "expected a mapping");
    YAML::Node n = parent[key];
    if (!n.IsDefined() || n.IsNull()) {
      if (required) fail(parent, field, "missing");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    lines_[field] = n.Mark().line + 1;
    return n;
  }

  void only_keys(const YAML::Node& map, const std::string& field,
                 std::initializer_list<const char*> keys) const {
    if (!map.IsMap()) fail(map, field, "expected a mapping");
    for (const auto& kv : map) {
      const auto name = kv.first.as<std::string>();
      bool known = false;
      for (const char* k : keys) known = known || name == k;
      if (!known) fail(kv.first, field.empty() ? name : field + "." + name, "unknown field");
    }
  }

  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a number");
    double v = 0;
    if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      fail(n, field, "expected a finite number, got '" + n.Scalar() + "'");
    return v;
  }

  int integer(const YAML::Node& n, const std::string& field) const {
    const double v = number(n, field);
    if (v != std::floor(v) || std::fabs(v) > 1e9)
      fail(n, field, "expected an integer, got '" + n.Scalar() + "'");
    return static_cast<int>(v);
  }

  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a string");
    return n.Scalar();
  }

  template <std::size_t N>
  std::array<double, N> numbers(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != N)
      fail(n, field, "expected a list of " + std::to_string(N) + " numbers");
    std::array<double, N> a{};
    for (std::size_t i = 0; i < N; ++i) a[i] = number(n[i], field + "[" + std::to_string(i) + "]");
    return a;
  }

  template <std::size_t N>
  std::array<int, N> integers(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != N)
      fail(n, field, "expected a list of " + std::to_string(N) + " integers");
    std::array<int, N> a{};
    for (std::size_t i = 0; i < N; ++i) a[i] = integer(n[i], field + "[" + std::to_string(i) + "]");
    return a;
  }

  // Optional number: `def` when absent.
  double opt(const YAML::Node& parent, const char* key, const std::string& field, double def) {
    const YAML::Node n = child(parent, key, field, false);
    return n.IsDefined() ? number(n, field) : def;
  }
  double req(const YAML::Node& parent, const char* key, const std::string& field) {
    return number(child(parent, key, field, true), field);
  }

  Scene parse(const YAML::Node& root);

 private:
  std::string source_;
  FieldLines& lines_;
};

Scene Parser::parse(const YAML::Node& root) {
  if (!root.IsMap()) fail(root, "(top)", "expected a mapping of scene sections");
  Scene s;
  s.source = source_;
  s.name = text(child(root, "name", "name", true), "name");

  const YAML::Node t = child(root, "tissue", "tissue", true);
  only_keys(t, "tissue",
            {"nodes", "spacing_m", "node_mass_kg", "stiffness_n_per_m", "damping", "fixed",
             "shear_stiffness_n_per_m", "bending_stiffness_n_per_m", "gravity_m_per_s2",
             "time_step_s", "substeps"});
  TissueSpec& ts = s.tissue;
  ts.nodes = integers<3>(child(t, "nodes", "tissue.nodes", true), "tissue.nodes");
  ts.spacing_m = req(t, "spacing_m", "tissue.spacing_m");
  ts.node_mass_kg = req(t, "node_mass_kg", "tissue.node_mass_kg");
  ts.stiffness_n_per_m = req(t, "stiffness_n_per_m", "tissue.stiffness_n_per_m");
  ts.damping = req(t, "damping", "tissue.damping");
  ts.fixed = text(child(t, "fixed", "tissue.fixed", true), "tissue.fixed");
  ts.shear_stiffness_n_per_m =
      opt(t, "shear_stiffness_n_per_m", "tissue.shear_stiffness_n_per_m", ts.stiffness_n_per_m);
  ts.bending_stiffness_n_per_m =
      opt(t, "bending_stiffness_n_per_m", "tissue.bending_stiffness_n_per_m", ts.stiffness_n_per_m);
  ts.gravity_m_per_s2 = opt(t, "gravity_m_per_s2", "tissue.gravity_m_per_s2", 0.0);
  ts.time_step_s = opt(t, "time_step_s", "tissue.time_step_s", 0.001);
  {
    const YAML::Node n = child(t, "substeps", "tissue.substeps", false);
    ts.substeps = n.IsDefined() ? integer(n, "tissue.substeps") : 1;
  }

  const YAML::Node gl = child(root, "graspers", "graspers", true);
  if (!gl.IsSequence() || gl.size() != rt::kGraspers)
    fail(gl, "graspers", "expected a list of 2 graspers");
  for (std::size_t g = 0; g < rt::kGraspers; ++g) {
    const std::string f = "graspers[" + std::to_string(g) + "]";
    lines_[f] = gl[g].Mark().line + 1;
    only_keys(
        gl[g], f,
        {"node", "spring_n_per_m", "jaw_radius_nodes", "shaft_azimuth_deg", "shaft_lean_deg"});
    s.graspers[g].node = integers<2>(child(gl[g], "node", f + ".node", true), f + ".node");
    s.graspers[g].spring_n_per_m = req(gl[g], "spring_n_per_m", f + ".spring_n_per_m");
    if (const YAML::Node n = child(gl[g], "jaw_radius_nodes", f + ".jaw_radius_nodes", false);
        n.IsDefined())
      s.graspers[g].jaw_radius_nodes = integer(n, f + ".jaw_radius_nodes");
    s.graspers[g].shaft_azimuth_deg =
        opt(gl[g], "shaft_azimuth_deg", f + ".shaft_azimuth_deg", s.graspers[g].shaft_azimuth_deg);
    s.graspers[g].shaft_lean_deg =
        opt(gl[g], "shaft_lean_deg", f + ".shaft_lean_deg", s.graspers[g].shaft_lean_deg);
  }

  const YAML::Node tl = child(root, "targets", "targets", true);
  if (!tl.IsSequence() || tl.size() != rt::kTtps)
    fail(tl, "targets", "expected a list of 2 targets");
  for (std::size_t i = 0; i < rt::kTtps; ++i) {
    const std::string f = "targets[" + std::to_string(i) + "]";
    lines_[f] = tl[i].Mark().line + 1;
    only_keys(tl[i], f, {"node", "radius_m"});
    s.targets[i].node = integers<2>(child(tl[i], "node", f + ".node", true), f + ".node");
    s.targets[i].radius_m = req(tl[i], "radius_m", f + ".radius_m");
  }

  const YAML::Node d = child(root, "desired", "desired", true);
  only_keys(d, "desired", {"from_grasper_offsets_m", "pixels", "settle_s"});
  const YAML::Node off =
      child(d, "from_grasper_offsets_m", "desired.from_grasper_offsets_m", false);
  const YAML::Node px = child(d, "pixels", "desired.pixels", false);
  if (off.IsDefined() == px.IsDefined())
    fail(d, "desired", "give exactly one of from_grasper_offsets_m and pixels");
  auto pairs = [&](const YAML::Node& n, const std::string& f) {
    if (!n.IsSequence() || n.size() != 2) fail(n, f, "expected two [x, y] pairs");
    std::array<std::array<double, 2>, 2> a{};
    for (std::size_t i = 0; i < 2; ++i) a[i] = numbers<2>(n[i], f + "[" + std::to_string(i) + "]");
    return a;
  };
  s.desired.from_offsets = off.IsDefined();
  if (off.IsDefined())
    s.desired.from_grasper_offsets_m = pairs(off, "desired.from_grasper_offsets_m");
  if (px.IsDefined()) s.desired.pixels = pairs(px, "desired.pixels");
  s.desired.settle_s = opt(d, "settle_s", "desired.settle_s", s.desired.settle_s);

  const YAML::Node c = child(root, "camera", "camera", true);
  only_keys(c, "camera", {"position_m", "look_at_m", "up", "fov_y_deg", "resolution"});
  s.camera.position_m =
      numbers<3>(child(c, "position_m", "camera.position_m", true), "camera.position_m");
  s.camera.look_at_m =
      numbers<3>(child(c, "look_at_m", "camera.look_at_m", true), "camera.look_at_m");
  s.camera.up = numbers<3>(child(c, "up", "camera.up", true), "camera.up");
  s.camera.fov_y_deg = req(c, "fov_y_deg", "camera.fov_y_deg");
  s.camera.resolution =
      integers<2>(child(c, "resolution", "camera.resolution", true), "camera.resolution");

  // actions and training belong to the controller and learner; defaults apply
  // when absent and other keys are left for them.
  if (const YAML::Node a = child(root, "actions", "actions", false); a.IsDefined()) {
    if (!a.IsMap()) fail(a, "actions", "expected a mapping");
    s.actions.step_m = opt(a, "step_m", "actions.step_m", s.actions.step_m);
    s.actions.move_s = opt(a, "move_s", "actions.move_s", s.actions.move_s);
    s.actions.settle_s = opt(a, "settle_s", "actions.settle_s", s.actions.settle_s);
  }
  if (const YAML::Node tr = child(root, "training", "training", false); tr.IsDefined()) {
    if (!tr.IsMap()) fail(tr, "training", "expected a mapping");
    if (const YAML::Node n = child(tr, "episodes", "training.episodes", false); n.IsDefined())
      s.training.episodes = integer(n, "training.episodes");
    if (const YAML::Node n =
            child(tr, "actions_per_episode", "training.actions_per_episode", false);
        n.IsDefined())
      s.training.actions_per_episode = integer(n, "training.actions_per_episode");
    s.training.gamma = opt(tr, "gamma", "training.gamma", s.training.gamma);
    s.training.success_reward =
        opt(tr, "success_reward", "training.success_reward", s.training.success_reward);
  }

  // Workspace default: the sheet shrunk by one spacing on every side.
  const double ext_x = (ts.nodes[0] - 1) * ts.spacing_m, ext_y = (ts.nodes[1] - 1) * ts.spacing_m;
  s.workspace.min_m = {ts.spacing_m, ts.spacing_m};
  s.workspace.max_m = {ext_x - ts.spacing_m, ext_y - ts.spacing_m};
  if (const YAML::Node w = child(root, "workspace", "workspace", false); w.IsDefined()) {
    only_keys(w, "workspace", {"min_m", "max_m", "grasper_height_m", "grasper_radius_m"});
    if (const YAML::Node n = child(w, "min_m", "workspace.min_m", false); n.IsDefined())
      s.workspace.min_m = numbers<2>(n, "workspace.min_m");
    if (const YAML::Node n = child(w, "max_m", "workspace.max_m", false); n.IsDefined())
      s.workspace.max_m = numbers<2>(n, "workspace.max_m");
    s.workspace.grasper_radius_m =
        opt(w, "grasper_radius_m", "workspace.grasper_radius_m", s.workspace.grasper_radius_m);
    s.workspace.grasper_height_m =
        opt(w, "grasper_height_m", "workspace.grasper_height_m", s.workspace.grasper_height_m);
  }
  return s;
}

}  // namespace

Scene parse_scene(const std::string& yaml_text, const std::string& source) {
  FieldLines lines;
  Scene s;
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    s = Parser(source, lines).parse(root);
  } catch (const YAML::Exception& e) {
    throw SceneError(source + ":" + std::to_string(e.mark.line + 1) + ": (yaml): " + e.msg);
  }
  validate_scene(s, lines);
  return s;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ":0: (file): cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path);
}

}  // namespace tissueq::sim
