// A scene file's tracker settings and vision: section (scene_tracker.hpp).
#include "tissueq/system/scene_tracker.hpp"

#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/tissue.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "yaml_reader.hpp"

namespace tissueq::system {

namespace {

using detail::YamlReader;

void parse_vision(const YamlReader& r, const YAML::Node& v, vision::TrackerConfig& cfg) {
  r.only_keys(v, "vision",
              {"hsv_low", "hsv_high", "blur_kernel", "blur_sigma", "gate_px", "expected_area_px",
               "centre", "initial_px"});
  auto hsv = [&](const YAML::Node& n, const std::string& f) { return r.integers<3>(n, f, 0, 255); };
  r.with(v, "hsv_low", "vision.hsv_low",
         [&](const YAML::Node& n, const std::string& f) { cfg.hsv.low = hsv(n, f); });
  r.with(v, "hsv_high", "vision.hsv_high",
         [&](const YAML::Node& n, const std::string& f) { cfg.hsv.high = hsv(n, f); });
  r.with(v, "blur_kernel", "vision.blur_kernel", [&](const YAML::Node& n, const std::string& f) {
    cfg.blur_kernel = static_cast<int>(r.integer(n, f, 1, 31));
  });
  cfg.blur_sigma = r.number_or(v, "blur_sigma", "vision.blur_sigma", cfg.blur_sigma);
  cfg.assign.gate_px = r.number_or(v, "gate_px", "vision.gate_px", cfg.assign.gate_px);
  cfg.assign.expected_area_px =
      r.number_or(v, "expected_area_px", "vision.expected_area_px", cfg.assign.expected_area_px);
  r.with(v, "centre", "vision.centre", [&](const YAML::Node& n, const std::string& f) {
    const std::string c = r.text(n, f);
    if (c == "min_enclosing_circle") {
      cfg.centre = vision::CentreMethod::kMinEnclosingCircle;
    } else if (c == "centroid") {
      cfg.centre = vision::CentreMethod::kCentroid;
    } else {
      r.fail(n, f, "expected min_enclosing_circle or centroid, got '" + c + "'");
    }
  });
  r.with(v, "initial_px", "vision.initial_px", [&](const YAML::Node& n, const std::string& f) {
    if (!n.IsSequence() || n.size() != 2) r.fail(n, f, "expected [[u1, v1], [u2, v2]]");
    for (std::size_t i = 0; i < 2; ++i) {
      const auto p = r.numbers<2>(n[i], YamlReader::indexed(f, i));
      cfg.assign.initial_px[i] = {p[0], p[1]};
    }
    cfg.assign.has_initial = true;
  });
}

}  // namespace

vision::TrackerConfig parse_scene_tracker(const std::string& yaml_text, const std::string& source) {
  FieldLines lines;
  vision::TrackerConfig cfg;
  sim::Scene scene;
  detail::parse_yaml(yaml_text, source, detail::kSceneSections, [&](const YAML::Node& root) {
    scene = detail::parse_scene_root(root, source, lines);
    const YamlReader r(source, &lines);
    r.with(root, "vision", "vision",
           [&](const YAML::Node& v, const std::string&) { parse_vision(r, v, cfg); });
    return 0;
  });
  validate_scene(scene, lines);
  cfg.width = scene.camera.resolution[0];
  cfg.height = scene.camera.resolution[1];
  if (!cfg.assign.has_initial) {
    const sim::Tissue rest(scene);
    const sim::PinholeCamera camera(scene.camera);
    cfg.assign.has_initial = true;
    for (int t = 0; t < rt::kTtps; ++t) {
      const sim::Pixel p = camera.project(rest.ttp_position(t));
      cfg.assign.initial_px[static_cast<std::size_t>(t)] = {p.u, p.v};
    }
  }
  // vision::validate names the field first: "blur_kernel: must be odd, in [1, 31]".
  if (const char* bad = vision::validate(cfg)) {
    const std::string m = bad;
    const auto colon = m.find(": ");
    fail_at_field(source, lines, "vision." + m.substr(0, colon),
                  colon == std::string::npos ? m : m.substr(colon + 2));
  }
  return cfg;
}

vision::TrackerConfig load_scene_tracker(const std::string& path) {
  return parse_scene_tracker(detail::read_text_file(path), path);
}

}  // namespace tissueq::system
