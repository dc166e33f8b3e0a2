// Scene YAML -> sim::Scene on the shared field reader (scene_loader.hpp).
#include "tissueq/system/scene_loader.hpp"

#include "kinematics_reader.hpp"
#include "yaml_reader.hpp"

namespace tissueq::system {

namespace {

using detail::YamlReader;
using sim::Scene;

// Node indices and counts: far beyond any grid, inside int.
constexpr std::int64_t kIndex = 1'000'000'000;

class SceneParser {
 public:
  SceneParser(const std::string& source, FieldLines& lines) : r_(source, &lines) {}

  Scene parse(const YAML::Node& root) const;

 private:
  void tissue(const YAML::Node& t, sim::TissueSpec& ts) const;
  void graspers(const YAML::Node& gl, Scene& s) const;
  void port(const YAML::Node& n, const std::string& f, sim::GrasperSpec& gs) const;
  void targets(const YAML::Node& tl, Scene& s) const;
  void desired(const YAML::Node& d, sim::DesiredSpec& ds) const;
  void camera(const YAML::Node& c, sim::CameraSpec& cs) const;
  void controller_sections(const YAML::Node& root, Scene& s) const;
  void workspace(const YAML::Node& root, Scene& s) const;

  std::array<int, 2> node(const YAML::Node& parent, const std::string& f) const {
    return r_.integers<2>(r_.child(parent, "node", f + ".node", true), f + ".node", -kIndex,
                          kIndex);
  }
  int count(const YAML::Node& n, const std::string& f) const {
    return static_cast<int>(r_.integer(n, f, -kIndex, kIndex));
  }

  YamlReader r_;
};

void SceneParser::tissue(const YAML::Node& t, sim::TissueSpec& ts) const {
  r_.only_keys(t, "tissue",
               {"nodes", "spacing_m", "node_mass_kg", "stiffness_n_per_m", "damping", "fixed",
                "shear_stiffness_n_per_m", "bending_stiffness_n_per_m", "gravity_m_per_s2",
                "time_step_s", "substeps"});
  ts.nodes =
      r_.integers<3>(r_.child(t, "nodes", "tissue.nodes", true), "tissue.nodes", -kIndex, kIndex);
  ts.spacing_m = r_.number_at(t, "spacing_m", "tissue.spacing_m");
  ts.node_mass_kg = r_.number_at(t, "node_mass_kg", "tissue.node_mass_kg");
  ts.stiffness_n_per_m = r_.number_at(t, "stiffness_n_per_m", "tissue.stiffness_n_per_m");
  ts.damping = r_.number_at(t, "damping", "tissue.damping");
  ts.fixed = r_.text(r_.child(t, "fixed", "tissue.fixed", true), "tissue.fixed");
  ts.shear_stiffness_n_per_m = r_.number_or(t, "shear_stiffness_n_per_m",
                                            "tissue.shear_stiffness_n_per_m", ts.stiffness_n_per_m);
  ts.bending_stiffness_n_per_m = r_.number_or(
      t, "bending_stiffness_n_per_m", "tissue.bending_stiffness_n_per_m", ts.stiffness_n_per_m);
  ts.gravity_m_per_s2 = r_.number_or(t, "gravity_m_per_s2", "tissue.gravity_m_per_s2", 0.0);
  ts.time_step_s = r_.number_or(t, "time_step_s", "tissue.time_step_s", 0.001);
  ts.substeps = 1;
  r_.with(t, "substeps", "tissue.substeps",
          [&](const YAML::Node& n, const std::string& f) { ts.substeps = count(n, f); });
}

void SceneParser::graspers(const YAML::Node& gl, Scene& s) const {
  if (!gl.IsSequence() || gl.size() != rt::kGraspers)
    r_.fail(gl, "graspers", "expected a list of 2 graspers");
  for (std::size_t g = 0; g < rt::kGraspers; ++g) {
    const std::string f = YamlReader::indexed("graspers", g);
    r_.record(f, gl[g]);
    r_.only_keys(gl[g], f,
                 {"node", "spring_n_per_m", "jaw_radius_nodes", "shaft_azimuth_deg",
                  "shaft_lean_deg", "port_m", "yaw_deg", "pitch_deg", "insertion_m", "near_port_m",
                  "max_rate_deg_s", "max_insertion_m_s"});
    sim::GrasperSpec& gs = s.graspers[g];
    gs.node = node(gl[g], f);
    gs.spring_n_per_m = r_.number_at(gl[g], "spring_n_per_m", f + ".spring_n_per_m");
    r_.with(gl[g], "jaw_radius_nodes", f + ".jaw_radius_nodes",
            [&](const YAML::Node& n, const std::string& h) { gs.jaw_radius_nodes = count(n, h); });
    gs.shaft_azimuth_deg =
        r_.number_or(gl[g], "shaft_azimuth_deg", f + ".shaft_azimuth_deg", gs.shaft_azimuth_deg);
    gs.shaft_lean_deg =
        r_.number_or(gl[g], "shaft_lean_deg", f + ".shaft_lean_deg", gs.shaft_lean_deg);
    port(gl[g], f, gs);
  }
}

// graspers[].port_m and the instrument's limits (issue 16; the run config's
// arm.kinematics fields, kinematics_reader.hpp), instead of the shaft angles.
void SceneParser::port(const YAML::Node& n, const std::string& f, sim::GrasperSpec& gs) const {
  if (!n["port_m"].IsDefined()) {
    for (const char* k : {"yaw_deg", "pitch_deg", "insertion_m", "near_port_m", "max_rate_deg_s",
                          "max_insertion_m_s"})
      if (n[k].IsDefined()) r_.fail(n[k], f + "." + k, "only with port_m");
    return;
  }
  for (const char* k : {"shaft_azimuth_deg", "shaft_lean_deg"})
    if (n[k].IsDefined())
      r_.fail(n[k], f + "." + k, "not with port_m: the shaft passes through the port");
  kinematics::GrasperKinematics k;  // the plane: checked against the workspace by validate_scene
  detail::read_instrument(r_, n, f, false, k);
  gs.has_port = true;
  gs.instrument = k.instrument;
}

void SceneParser::targets(const YAML::Node& tl, Scene& s) const {
  if (!tl.IsSequence() || tl.size() != rt::kTtps)
    r_.fail(tl, "targets", "expected a list of 2 targets");
  for (std::size_t i = 0; i < rt::kTtps; ++i) {
    const std::string f = YamlReader::indexed("targets", i);
    r_.record(f, tl[i]);
    r_.only_keys(tl[i], f, {"node", "radius_m"});
    s.targets[i].node = node(tl[i], f);
    s.targets[i].radius_m = r_.number_at(tl[i], "radius_m", f + ".radius_m");
  }
}

void SceneParser::desired(const YAML::Node& d, sim::DesiredSpec& ds) const {
  r_.only_keys(d, "desired", {"from_grasper_offsets_m", "pixels", "settle_s"});
  const YAML::Node off =
      r_.child(d, "from_grasper_offsets_m", "desired.from_grasper_offsets_m", false);
  const YAML::Node px = r_.child(d, "pixels", "desired.pixels", false);
  if (off.IsDefined() == px.IsDefined())
    r_.fail(d, "desired", "give exactly one of from_grasper_offsets_m and pixels");
  auto pairs = [&](const YAML::Node& n, const std::string& f) {
    if (!n.IsSequence() || n.size() != 2) r_.fail(n, f, "expected two [x, y] pairs");
    std::array<std::array<double, 2>, 2> a{};
    for (std::size_t i = 0; i < 2; ++i) a[i] = r_.numbers<2>(n[i], YamlReader::indexed(f, i));
    return a;
  };
  ds.from_offsets = off.IsDefined();
  if (off.IsDefined()) ds.from_grasper_offsets_m = pairs(off, "desired.from_grasper_offsets_m");
  if (px.IsDefined()) ds.pixels = pairs(px, "desired.pixels");
  ds.settle_s = r_.number_or(d, "settle_s", "desired.settle_s", ds.settle_s);
}

void SceneParser::camera(const YAML::Node& c, sim::CameraSpec& cs) const {
  r_.only_keys(c, "camera", {"position_m", "look_at_m", "up", "fov_y_deg", "resolution"});
  cs.position_m =
      r_.numbers<3>(r_.child(c, "position_m", "camera.position_m", true), "camera.position_m");
  cs.look_at_m =
      r_.numbers<3>(r_.child(c, "look_at_m", "camera.look_at_m", true), "camera.look_at_m");
  cs.up = r_.numbers<3>(r_.child(c, "up", "camera.up", true), "camera.up");
  cs.fov_y_deg = r_.number_at(c, "fov_y_deg", "camera.fov_y_deg");
  cs.resolution = r_.integers<2>(r_.child(c, "resolution", "camera.resolution", true),
                                 "camera.resolution", -kIndex, kIndex);
}

// actions and training belong to the controller and learner; defaults apply
// when absent, and a key they do not have is an error like anywhere else.
void SceneParser::controller_sections(const YAML::Node& root, Scene& s) const {
  r_.with(root, "actions", "actions", [&](const YAML::Node& a, const std::string& f) {
    r_.only_keys(a, f, {"step_m", "move_s", "settle_s"});
    s.actions.step_m = r_.number_or(a, "step_m", "actions.step_m", s.actions.step_m);
    s.actions.move_s = r_.number_or(a, "move_s", "actions.move_s", s.actions.move_s);
    s.actions.settle_s = r_.number_or(a, "settle_s", "actions.settle_s", s.actions.settle_s);
  });
  r_.with(root, "training", "training", [&](const YAML::Node& tr, const std::string& f) {
    r_.only_keys(tr, f, {"episodes", "actions_per_episode", "gamma", "success_reward"});
    r_.with(tr, "episodes", "training.episodes",
            [&](const YAML::Node& n, const std::string& h) { s.training.episodes = count(n, h); });
    r_.with(tr, "actions_per_episode", "training.actions_per_episode",
            [&](const YAML::Node& n, const std::string& h) {
              s.training.actions_per_episode = count(n, h);
            });
    s.training.gamma = r_.number_or(tr, "gamma", "training.gamma", s.training.gamma);
    s.training.success_reward =
        r_.number_or(tr, "success_reward", "training.success_reward", s.training.success_reward);
  });
}

void SceneParser::workspace(const YAML::Node& root, Scene& s) const {
  // Default: the sheet shrunk by one spacing on every side.
  const sim::TissueSpec& ts = s.tissue;
  const double ext_x = (ts.nodes[0] - 1) * ts.spacing_m, ext_y = (ts.nodes[1] - 1) * ts.spacing_m;
  s.workspace.min_m = {ts.spacing_m, ts.spacing_m};
  s.workspace.max_m = {ext_x - ts.spacing_m, ext_y - ts.spacing_m};
  r_.with(root, "workspace", "workspace", [&](const YAML::Node& w, const std::string& f) {
    r_.only_keys(w, f, {"min_m", "max_m", "grasper_height_m", "grasper_radius_m"});
    r_.with(w, "min_m", "workspace.min_m", [&](const YAML::Node& n, const std::string& h) {
      s.workspace.min_m = r_.numbers<2>(n, h);
    });
    r_.with(w, "max_m", "workspace.max_m", [&](const YAML::Node& n, const std::string& h) {
      s.workspace.max_m = r_.numbers<2>(n, h);
    });
    s.workspace.grasper_radius_m = r_.number_or(w, "grasper_radius_m", "workspace.grasper_radius_m",
                                                s.workspace.grasper_radius_m);
    s.workspace.grasper_height_m = r_.number_or(w, "grasper_height_m", "workspace.grasper_height_m",
                                                s.workspace.grasper_height_m);
  });
}

Scene SceneParser::parse(const YAML::Node& root) const {
  // Top-level keys: kSceneSections, checked by parse_yaml before the tree is built.
  if (!root.IsMap()) r_.fail(root, "(top level)", "expected a mapping of scene sections");
  Scene s;
  s.source = r_.source();
  s.name = r_.text(r_.child(root, "name", "name", true), "name");
  tissue(r_.child(root, "tissue", "tissue", true), s.tissue);
  graspers(r_.child(root, "graspers", "graspers", true), s);
  targets(r_.child(root, "targets", "targets", true), s);
  desired(r_.child(root, "desired", "desired", true), s.desired);
  camera(r_.child(root, "camera", "camera", true), s.camera);
  controller_sections(root, s);
  workspace(root, s);
  return s;
}

}  // namespace

namespace detail {

const std::vector<std::string> kSceneSections = {
    "name",   "tissue",  "graspers", "targets",   "desired",
    "camera", "actions", "training", "workspace", "vision"};  // vision: scene_tracker.hpp

sim::Scene parse_scene_root(const YAML::Node& root, const std::string& source, FieldLines& lines) {
  return SceneParser(source, lines).parse(root);
}

}  // namespace detail

sim::Scene parse_scene(const std::string& yaml_text, const std::string& source) {
  FieldLines lines;
  const Scene s = detail::parse_yaml(
      yaml_text, source, detail::kSceneSections,
      [&](const YAML::Node& root) { return detail::parse_scene_root(root, source, lines); });
  validate_scene(s, lines);
  return s;
}

sim::Scene load_scene(const std::string& path) {
  return parse_scene(detail::read_text_file(path), path);
}

}  // namespace tissueq::system
