// `tissueq render --scene F --out PNG`: the scene camera's view written as PNG
// (encoded in memory, written atomically; a full disk is an error) and the true TTP pixel positions
// printed as JSON:
//   {"ttp": [[u, v], [u, v]], "visible": [true, true], "idp": [[u, v], [u, v]], ...}
// "visible" is false when a grasper or the image border hides (part of) the
// marker. By default the tissue is at rest (the start of every episode);
// --goal renders the goal state of desired.from_grasper_offsets_m, --idps draws
// the IDPs (a picture for people, not a tracker frame).
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "commands.hpp"
#include "tissueq/apps/plot.hpp"
#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/desired.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::cli {

namespace {

struct RenderCmdOptions {
  std::string scene;
  std::string out;
  bool goal = false;
  bool idps = false;
};

int run_render(const RenderCmdOptions& o) {
  const sim::Scene scene = system::load_scene(o.scene);
  sim::Tissue tissue(scene);
  if (o.goal) sim::drive_to_goal(scene, tissue);
  sim::Renderer renderer(scene);
  if (!renderer.ok()) throw std::runtime_error("render: cannot create an OSMesa context");
  const int w = scene.camera.resolution[0], h = scene.camera.resolution[1];
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3U);
  hal::FrameBuffer frame{pixels.data(), w, h, pixels.size()};
  sim::RenderOptions ro;
  const auto idp = sim::desired_pixels(scene);
  ro.idps = idp;
  // Visibility is judged on a clean frame (the IDP rings would cover markers).
  rt::Status st = renderer.render(tissue, frame, ro);
  if (!st.is_ok()) throw std::runtime_error(std::string("render: ") + rt::to_string(st.reason));
  std::array<bool, rt::kTtps> visible{};
  for (int t = 0; t < rt::kTtps; ++t)
    visible[static_cast<std::size_t>(t)] = renderer.ttp_visible(tissue, frame, t);
  if (o.idps) {
    ro.draw_idps = true;
    st = renderer.render(tissue, frame, ro);
    if (!st.is_ok()) throw std::runtime_error(std::string("render: ") + rt::to_string(st.reason));
  }

  cv::Mat rgb(h, w, CV_8UC3, pixels.data()), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  // Encoded in memory, then written, fsynced and renamed: cv::imwrite said
  // success on a full disk and left a truncated PNG.
  apps::write_png_atomic(bgr, o.out);

  nlohmann::json j;
  j["ttp"] = nlohmann::json::array();
  j["visible"] = nlohmann::json::array();
  j["idp"] = nlohmann::json::array();
  for (int t = 0; t < rt::kTtps; ++t) {
    const sim::Pixel p = renderer.ttp_pixel(tissue, t);
    j["ttp"].push_back({p.u, p.v});
    j["visible"].push_back(visible[static_cast<std::size_t>(t)]);
    j["idp"].push_back({idp[static_cast<std::size_t>(t)].u, idp[static_cast<std::size_t>(t)].v});
  }
  j["scene"] = scene.name;
  j["state"] = o.goal ? "goal" : "rest";
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace

void register_render(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<RenderCmdOptions>();
  CLI::App* sub =
      root.add_subcommand("render", "Render a scene's camera view; print true TTP pixels as JSON");
  sub->add_option("--scene", o->scene, "scene file (YAML)")->required();
  sub->add_option("--out", o->out, "PNG file to write")->required();
  sub->add_flag("--goal", o->goal, "render the goal state (graspers moved by desired offsets)");
  sub->add_flag("--idps", o->idps, "draw the IDPs (pictures for people only)");
  reg.add(sub, [o] { return run_render(*o); });
}

}  // namespace tissueq::cli
