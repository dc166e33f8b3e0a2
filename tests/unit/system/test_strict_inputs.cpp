// Issue 15 items 4 and 5 in the bring-up layer: unknown keys in every section,
// duplicate keys, exact integers, size caps and bounded reads, values refused
// instead of replaced, and errors that name the field at fault.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "tissueq/system/run_config.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/system/scene_setup.hpp"
#include "tissueq/system/scene_tracker.hpp"
#include "tissueq/system/system.hpp"

namespace tissueq::system {
namespace {

namespace fs = std::filesystem;

std::string c1_text() {
  std::ifstream in(std::string(TISSUEQ_SOURCE_DIR) + "/scenes/c1.yaml");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// c1 with the first `from` replaced by `to`.
std::string c1_with(const std::string& from, const std::string& to) {
  std::string s = c1_text();
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

// The message of what `f` throws (ConfigError), "" when it does not throw.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string scene_error(const std::string& text) {
  return error_of([&] { parse_scene(text, "s.yaml"); });
}

TEST(StrictScene, UnknownKeysInEverySectionAreErrors) {
  const std::string training = scene_error(c1_with("episodes: 10", "epsiodes: 3"));
  EXPECT_NE(training.find("s.yaml:"), std::string::npos) << training;
  EXPECT_NE(training.find(": training.epsiodes: unknown field"), std::string::npos) << training;
  const std::string actions = scene_error(c1_with("step_m: 0.001", "step_mm: 1"));
  EXPECT_NE(actions.find(": actions.step_mm: unknown field"), std::string::npos) << actions;
  const std::string top = scene_error(c1_with("training:", "trainig:"));
  EXPECT_NE(top.find(": trainig: unknown field"), std::string::npos) << top;
  // The vision: section is a scene section (scene_tracker.hpp), and checked there.
  EXPECT_EQ(scene_error(c1_text() + "vision: { blur_kernel: 3 }\n"), "");
  const std::string vision =
      error_of([&] { parse_scene_tracker(c1_text() + "vision: { blur_kernal: 3 }\n", "s.yaml"); });
  EXPECT_NE(vision.find(": vision.blur_kernal: unknown field"), std::string::npos) << vision;
  const std::string kernel =
      error_of([&] { parse_scene_tracker(c1_text() + "vision:\n  blur_kernel: 4\n", "s.yaml"); });
  EXPECT_NE(kernel.find(": vision.blur_kernel: must be odd"), std::string::npos) << kernel;
}

TEST(StrictScene, DuplicateKeysAreErrorsAtTheirLine) {
  const std::string nested =
      scene_error(c1_with("  fixed: lateral", "  fixed: lateral\n  damping: 9"));
  EXPECT_NE(nested.find(": tissue.damping: duplicate key (first at line"), std::string::npos)
      << nested;
  const std::string flow = scene_error(c1_with("episodes: 10,", "episodes: 10, episodes: 3,"));
  EXPECT_NE(flow.find(": training.episodes: duplicate key"), std::string::npos) << flow;
  const std::string top = scene_error(c1_text() + "name: again\n");
  EXPECT_NE(top.find(": name: duplicate key"), std::string::npos) << top;
  const std::string item =
      scene_error(c1_with("{ node: [9, 12],", "{ node: [9, 12], node: [8, 12],"));
  EXPECT_NE(item.find(": graspers[0].node: duplicate key"), std::string::npos) << item;
  const std::string docs = scene_error(c1_text() + "---\nname: c9\n");
  EXPECT_NE(docs.find("more than one document"), std::string::npos) << docs;
  const std::string config = error_of([] {
    parse_run_config(
        "scene: s.yaml\narm: { backend: sim }\narm: { backend: can }\n"
        "camera: { backend: sim }\n",
        "r.yaml");
  });
  EXPECT_NE(config.find("r.yaml:3: arm: duplicate key (first at line 2)"), std::string::npos)
      << config;
}

TEST(StrictScene, TheStabilityErrorNamesTheFieldThatBreaksIt) {
  const std::string damping = scene_error(c1_with("damping: 20 ", "damping: 10000 "));
  EXPECT_NE(damping.find(": tissue.damping: unstable"), std::string::npos) << damping;
  const std::string stiff =
      scene_error(c1_with("stiffness_n_per_m: 5 ", "stiffness_n_per_m: 90000 "));
  EXPECT_NE(stiff.find(": tissue.stiffness_n_per_m: unstable"), std::string::npos) << stiff;
}

TEST(StrictScene, BudgetsAndSeedsHaveExactBounds) {
  const std::string eps = scene_error(c1_with("episodes: 10", "episodes: 1000000"));
  EXPECT_NE(eps.find("training.episodes: must be in [1, 100000]"), std::string::npos) << eps;
  // Each within its own bound, the product beyond what train can keep (it
  // ended in std::bad_alloc): refused, naming the product.
  const std::string total = scene_error(c1_with("episodes: 10, actions_per_episode: 200",
                                                "episodes: 100000, actions_per_episode: 1000000"));
  EXPECT_NE(total.find("training.actions_per_episode: episodes x actions_per_episode = "
                       "100000000000 exceeds 10000000"),
            std::string::npos)
      << total;
  auto seed = [](const std::string& v) {
    return error_of([&] {
      parse_run_config(
          "scene: s.yaml\narm: { backend: sim }\ncamera: { backend: sim }\n"
          "policy: { mode: train, seed: " +
              v + " }\n",
          "r.yaml");
    });
  };
  EXPECT_EQ(seed("9223372036854775807"), "");
  EXPECT_NE(seed("9223372036854775808").find("policy.seed: expected 0..9223372036854775807"),
            std::string::npos);
  EXPECT_NE(seed("-1").find("policy.seed: expected"), std::string::npos);
}

// Writes `bytes` of `fill` after `head` into a temporary file; returns its path.
fs::path big_file(const std::string& name, const std::string& head, std::size_t bytes) {
  const fs::path p = fs::temp_directory_path() / ("tq_strict_" + name);
  std::ofstream out(p, std::ios::binary);
  out << head;
  std::string row;
  for (std::size_t written = head.size(); written < bytes; written += 4096) {
    row.assign("  - [");
    while (row.size() < 4090) row += "1, ";
    out << row << "1]\n";
  }
  return p;
}

TEST(StrictFiles, DevZeroAndHugeFilesAreRefusedAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string zero = error_of([] { load_scene("/dev/zero"); });
  EXPECT_NE(zero.find("/dev/zero:0: (file): larger than the 4 MiB cap"), std::string::npos) << zero;
  const std::string config = error_of([] { load_run_config("/dev/zero"); });
  EXPECT_NE(config.find("larger than the 4 MiB cap"), std::string::npos) << config;
  const fs::path big = big_file("50mb.yaml", "junk:\n", std::size_t{50} << 20);
  const std::string huge = error_of([&] { load_scene(big.string()); });
  EXPECT_NE(huge.find("larger than the 4 MiB cap (5"), std::string::npos) << huge;
  // Under the cap, an unknown top-level list is refused as the parser reaches
  // its key, before the list is read or any tree is built.
  const fs::path under = big_file("3mb.yaml", c1_text() + "junk:\n", std::size_t{3} << 20);
  const std::string unknown = error_of([&] { load_scene(under.string()); });
  EXPECT_NE(unknown.find(": junk: unknown field"), std::string::npos) << unknown;
  // And a known key holding a huge list is stopped by the node cap.
  const fs::path nodes =
      big_file("nodes.yaml", "name: c1\ntissue:\n  nodes:\n", std::size_t{3} << 20);
  const std::string many = error_of([&] { load_scene(nodes.string()); });
  EXPECT_NE(many.find("(yaml): more than 100000 nodes"), std::string::npos) << many;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 20.0);  // 84 s and 11.8 GB for the 50 MB file before (issue 15)
  std::printf("refusals took %.3f s in all\n", s);
  for (const fs::path& p : {big, under, nodes}) fs::remove(p);
}

TEST(StrictTuning, OverridesOutsideTheirBoundsAreRefusedNotDefaulted) {
  SessionTuning t;
  EXPECT_NO_THROW(check_tuning(t));
  EXPECT_DOUBLE_EQ(t.error_scale_px, defaults::kErrorScalePx);  // explicit, not 0
  t.error_scale_px = std::nan("");
  EXPECT_NE(error_of([&] { check_tuning(t); }).find("tuning.error_scale_px: nan is outside (0"),
            std::string::npos);
  t = {};
  t.lr_gain = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of([&] { check_tuning(t); }).find("tuning.lr_gain: inf"), std::string::npos);
  t = {};
  t.max_stretch_m = 0;
  EXPECT_NE(error_of([&] { check_tuning(t); }).find("tuning.max_stretch_m"), std::string::npos);
  t = {};
  t.min_area_fraction = 7;
  EXPECT_NE(
      error_of([&] { check_tuning(t); }).find("tuning.min_area_fraction: 7 is outside (0, 1]"),
      std::string::npos);
}

RunConfig sim_config(const std::string& extra) {
  return parse_run_config("scene: " + std::string(TISSUEQ_SOURCE_DIR) + "/scenes/c1.yaml\n" +
                              "arm: { backend: sim }\n" + extra +
                              "policy: { mode: train, episodes: 1, actions: 3 }\n",
                          "/tmp/strict.yaml");
}

TEST(StrictSystem, MachineAndCameraChecksNameTheirLine) {
  const std::string cpu = error_of([] {
    System s(sim_config("camera: { backend: sim }\nrealtime: { cpu: 1023, lock_memory: false }\n"),
             {});
  });
  EXPECT_NE(
      cpu.find("/tmp/strict.yaml:4: realtime.cpu: CPU 1023 is not one this process may run on"),
      std::string::npos)
      << cpu;
  const std::string px = error_of([] {
    System s(sim_config("camera: { backend: sim, initial_ttp_px: [[1e9, 0], [300, 200]] }\n"), {});
  });
  EXPECT_NE(px.find("/tmp/strict.yaml:3: camera.initial_ttp_px[0]: (1e+09, 0) is outside the "
                    "camera's 640 x 480 image"),
            std::string::npos)
      << px;
  SystemOptions o;
  o.seconds = std::nan("");
  const std::string nan = error_of([&] { System s(sim_config("camera: { backend: sim }\n"), o); });
  EXPECT_NE(nan.find("SystemOptions.seconds: must be > 0"), std::string::npos) << nan;
}

}  // namespace
}  // namespace tissueq::system
