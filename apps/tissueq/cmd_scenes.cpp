// `tissueq scenes generate --count N --seed S --out DIR [--family F]`: N valid
// scene files drawn from the family's distributions (system/scene_generator.hpp,
// docs/simulation.md "Generated scenes"), written into DIR as one transaction
// (apps::OutputDir: staged, then renamed; summary.json last): DIR/<name>.yaml
// per scene, DIR/scenes.csv (one row per scene: what was drawn, the initial
// errors; what a benchmark over the set reads) and DIR/summary.json (counts,
// rejections, the initial-error histogram). Prints the histogram.
// Exit: 0 written; 1 a scene found no valid draw in --max-tries; 2 usage.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "option_checks.hpp"
#include "run_output.hpp"
#include "tissueq/apps/output_dir.hpp"
#include "tissueq/system/scene_generator.hpp"

namespace tissueq::cli {

namespace {

namespace sys = tissueq::system;

struct ScenesOptions {
  int count = 0;
  std::uint64_t seed = 1;
  std::string out;
  std::string family = "paper-like";
  int max_tries = 200;
  double max_stretch_mm = system::defaults::kMaxStretchM * 1e3;  // the goals' cap
};

constexpr double kBinPx = 10.0;
constexpr int kBins = 12;

std::string histogram_text(const std::vector<int>& h) {
  std::string s = "initial error |e| (px): scenes\n";
  const int top = std::max(1, *std::max_element(h.begin(), h.end()));
  for (std::size_t b = 0; b < h.size(); ++b) {
    char line[96];
    const double lo = static_cast<double>(b) * kBinPx;
    if (b + 1 == h.size())
      std::snprintf(line, sizeof line, "  %3.0f+      %4d ", lo, h[b]);
    else
      std::snprintf(line, sizeof line, "  %3.0f-%-5.0f %4d ", lo, lo + kBinPx, h[b]);
    s += line;
    s += std::string(static_cast<std::size_t>(h[b] * 40 / top), '#');
    s += "\n";
  }
  return s;
}

nlohmann::json summary(const ScenesOptions& o, const sys::SceneSet& set,
                       const std::vector<int>& hist, double wall_s) {
  std::vector<double> e;
  int tries = 0;
  for (const auto& g : set.scenes) {
    e.push_back(g.initial_error_px);
    tries += g.tries;
  }
  std::sort(e.begin(), e.end());
  return {
      {"format", sys::kSceneGeneratorFormat},
      {"family", o.family},
      {"seed", o.seed},
      {"count", set.scenes.size()},
      {"max_tries", o.max_tries},
      {"draws", tries},
      {"rejected",
       {{"invalid", set.rejections.invalid},
        {"hidden", set.rejections.hidden},
        {"too_close", set.rejections.too_close}}},
      {"initial_error_px", {{"min", e.front()}, {"median", e[e.size() / 2]}, {"max", e.back()}}},
      {"histogram", {{"bin_px", kBinPx}, {"counts", hist}}},
      {"wall_s", wall_s},
      {"git_revision", git_revision()}};
}

int run_generate(const ScenesOptions& o) {
  sys::SceneGenOptions g;
  if (!sys::parse_family(o.family, g.family))
    throw UsageError("--family: '" + o.family + "' is not one of: paper-like, wide");
  g.seed = o.seed;
  g.count = o.count;
  g.max_tries = o.max_tries;
  g.max_stretch_m = o.max_stretch_mm * 1e-3;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = sys::generate_scenes(g);
  if (auto* e = std::get_if<sys::SceneGenError>(&r)) throw std::runtime_error(e->message);
  const sys::SceneSet& set = std::get<sys::SceneSet>(r);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<std::string> owned{"scenes.csv", "summary.json"};
  for (const auto& s : set.scenes) owned.push_back(s.name + ".yaml");
  apps::OutputDir dir(o.out, owned);
  for (const auto& s : set.scenes) dir.attempt_text(s.name + ".yaml", s.yaml);
  dir.attempt_text("scenes.csv", sys::scenes_csv(set, g));
  const std::vector<int> hist = sys::error_histogram(set.scenes, kBinPx, kBins);
  if (dir.failures().empty())
    dir.attempt_text("summary.json", summary(o, set, hist, wall_s).dump(2) + "\n");
  if (!dir.failures().empty()) throw std::runtime_error(dir.failures().front());
  dir.commit(apps::OutputDir::Without::kAllOrNothing);
  std::printf(
      "%zu %s scenes (seed %llu) in %s: %d draws rejected (invalid %d, hidden %d, "
      "too close %d), %.1f s (%.3f s per scene)\n",
      set.scenes.size(), o.family.c_str(), static_cast<unsigned long long>(o.seed), o.out.c_str(),
      set.rejections.total(), set.rejections.invalid, set.rejections.hidden,
      set.rejections.too_close, wall_s, wall_s / static_cast<double>(set.scenes.size()));
  std::fputs(histogram_text(hist).c_str(), stdout);
  return 0;
}

}  // namespace

void register_scenes(CLI::App& root, Registry& reg) {
  CLI::App* scenes = root.add_subcommand("scenes", "Scene sets");
  scenes->require_subcommand(1);
  auto o = std::make_shared<ScenesOptions>();
  CLI::App* gen = scenes->add_subcommand(
      "generate", "Draw N valid scenes from a family's documented distributions");
  gen->add_option("--count", o->count, "scenes to draw")->required()->check(integer_in(1, 100000));
  gen->add_option("--seed", o->seed, "the set's seed")->required()->check(seed_value());
  gen->add_option("--out", o->out, "output folder")->required();
  gen->add_option("--family", o->family, "paper-like (C1-C4's ranges) or wide")
      ->capture_default_str();
  gen->add_option("--max-tries", o->max_tries, "draws per scene before giving up")
      ->capture_default_str()
      ->check(integer_in(1, 100000));
  gen->add_option("--max-stretch-mm", o->max_stretch_mm,
                  "cap on each goal offset (the safety stretch cap of train/test)")
      ->capture_default_str()
      ->check(number_in(1.0, 50.0, false, false));
  reg.add(gen, [o] { return run_generate(*o); });
}

}  // namespace tissueq::cli
