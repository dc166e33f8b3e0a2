// `tissueq bench settle --scene F... --seed N [--tolerance-px T] [--json F]`
// (--episodes / --actions as train's):
// could the plant stop an action's settle early? One whole training run per
// scene (the same run as `tissueq train`), and after every plant step the
// true projections of both TTP markers (Renderer::ttp_pixel, the ground truth
// of summary.json's true_final_error_px). For each action (the steps between
// two tracked frames) it finds the rest step: the first step from which both
// markers stay within T px of where they are at the frame, i.e. the earliest
// step at which freezing the tissue could not move a tracked pixel by more
// than T. Freezing at any step before it moves one by more than T at least
// once, so the rest step bounds what any early-exit criterion can save.
// Prints, per scene, the distribution of the rest step and of the markers'
// distance to their frame position at fixed steps. Shapes nothing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "commands.hpp"
#include "option_checks.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/sim/camera.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/system/sim_session.hpp"

namespace tissueq::cli {

namespace {

struct SettleBenchOptions {
  std::vector<std::string> scenes;
  std::uint64_t seed = 1;
  double tolerance_px = 0.05;
  int episodes = 0;  // 0: the scene's
  int actions = 0;
  std::string json;
};

constexpr int kProbeSteps[] = {50, 75, 100, 125, 150, 175, 190, 199};

double quantile(std::vector<double> xs, double q) {
  if (xs.empty()) return 0.0;
  std::sort(xs.begin(), xs.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(xs.size())));
  return xs[std::min(rank == 0 ? 0 : rank - 1, xs.size() - 1)];
}

nlohmann::json spread(const std::vector<double>& xs) {
  return {{"p10", quantile(xs, 0.1)},  {"p25", quantile(xs, 0.25)}, {"median", quantile(xs, 0.5)},
          {"p75", quantile(xs, 0.75)}, {"p90", quantile(xs, 0.9)},  {"max", quantile(xs, 1.0)}};
}

// Per action: both markers' pixels after each of its plant steps.
struct Probe {
  std::vector<std::array<sim::Pixel, rt::kTtps>> steps;
  std::vector<double> rest_step;                                  // per full action
  std::vector<std::vector<double>> dist{std::size(kProbeSteps)};  // px, per probe step
  int short_actions = 0;                                          // episode starts
  double full_steps = 0.0,
         saveable = 0.0;  // plant steps of full actions, and after their rest step
  double tol = 0.05;

  static double gap(const std::array<sim::Pixel, rt::kTtps>& a,
                    const std::array<sim::Pixel, rt::kTtps>& b) {
    double d = 0.0;
    for (std::size_t t = 0; t < a.size(); ++t)
      d = std::max(d, std::hypot(a[t].u - b[t].u, a[t].v - b[t].v));
    return d;
  }
  void close_action() {
    const std::size_t n = steps.size();
    if (n < 200) {
      if (n > 0) ++short_actions;
      return;
    }
    const auto& end = steps.back();
    std::size_t rest = n;
    while (rest > 0 && gap(steps[rest - 1], end) <= tol) --rest;
    rest_step.push_back(static_cast<double>(rest + 1));  // 1-based: the step that may be last
    full_steps += static_cast<double>(n);
    saveable += static_cast<double>(n - std::min(n, rest + 1));
    for (std::size_t k = 0; k < std::size(kProbeSteps); ++k)
      dist[k].push_back(gap(steps[static_cast<std::size_t>(kProbeSteps[k] - 1)], end));
  }
};

nlohmann::json run_scene(const std::string& file, const SettleBenchOptions& o) {
  sim::Scene scene = system::load_scene(file);
  if (o.episodes > 0) scene.training.episodes = o.episodes;
  if (o.actions > 0) scene.training.actions_per_episode = o.actions;
  system::SimSession session(scene, {});
  learning::QLearner learner(system::learner_config(scene, o.seed, {}));
  auto records = std::make_unique<control::Controller::Records>();
  control::Controller ctl(session.arm(), session.mailbox(), learner, session, *records);
  if (!ctl.configure(session.controller_config(true), session.safety_limits()).is_ok())
    throw std::runtime_error(file + ": the controller refused the scene's settings");
  Probe probe;
  probe.tol = o.tolerance_px;
  probe.steps.reserve(1024);
  std::uint64_t last_steps = 0;
  session.set_step_observer([&](bool framed) {
    const sim::Tissue& t = session.plant().tissue();
    if (t.steps() < last_steps) probe.steps.clear();  // reset: a new episode
    last_steps = t.steps();
    if (framed) {
      probe.close_action();
      probe.steps.clear();
    }
    std::array<sim::Pixel, rt::kTtps> px{};
    for (int k = 0; k < rt::kTtps; ++k)
      px[static_cast<std::size_t>(k)] = session.camera().renderer().ttp_pixel(t, k);
    probe.steps.push_back(px);
  });
  control::LockstepExecutor ex(session.clock(), &session, session.plant().step_ns());
  control::LockstepResult r;
  do {
    r = ex.run(ctl, 2000);
    control::DecisionRecord rec;
    while (records->pop(rec)) {
    }
  } while (r.outcome == rt::CycleOutcome::kContinue);
  const auto& rs = probe.rest_step;
  const auto within = [&](double s) {
    return static_cast<double>(
        std::count_if(rs.begin(), rs.end(), [s](double x) { return x <= s; }));
  };
  nlohmann::json dist = nlohmann::json::object();
  for (std::size_t k = 0; k < std::size(kProbeSteps); ++k)
    dist[std::to_string(kProbeSteps[k])] = spread(probe.dist[k]);
  const double n = static_cast<double>(rs.size());
  double mean = 0.0;
  for (double x : rs) mean += x;
  return {
      {"scene", file},
      {"actions", rs.size()},
      {"short_actions", probe.short_actions},
      {"rest_step", spread(rs)},
      {"rest_step_mean", n > 0 ? mean / n : 0.0},
      {"saveable_step_fraction", probe.full_steps > 0 ? probe.saveable / probe.full_steps : 0.0},
      {"fraction_rest_by",
       {{"1", within(1) / n},
        {"50", within(50) / n},
        {"100", within(100) / n},
        {"150", within(150) / n},
        {"175", within(175) / n},
        {"190", within(190) / n}}},
      {"px_from_frame_at_step", dist}};
}

int run_settle(const SettleBenchOptions& o) {
  nlohmann::json out = {{"seed", o.seed}, {"tolerance_px", o.tolerance_px}};
  for (const std::string& f : o.scenes) out["scenes"].push_back(run_scene(f, o));
  std::printf("%s\n", out.dump(2).c_str());
  if (!o.json.empty()) apps::write_file_atomic(o.json, out.dump(2) + "\n");
  return 0;
}

}  // namespace

void register_bench_settle(CLI::App& bench, Registry& reg) {
  auto o = std::make_shared<SettleBenchOptions>();
  CLI::App* sub = bench.add_subcommand(
      "settle", "When the tissue comes to rest in each action of a training run (true TTP pixels)");
  sub->add_option("--scene", o->scenes, "scene files (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--seed", o->seed, "training seed")->check(seed_value())->capture_default_str();
  sub->add_option("--tolerance-px", o->tolerance_px, "rest: within this of the frame's pixels")
      ->check(number_in(0.0, 100.0))
      ->capture_default_str();
  sub->add_option("--episodes", o->episodes, "override the scene's N_episode")
      ->check(integer_in(1, sim::kMaxEpisodes));
  sub->add_option("--actions", o->actions, "override the scene's N_action")
      ->check(integer_in(1, sim::kMaxActionsPerEpisode));
  sub->add_option("--json", o->json, "also write the figures to this file");
  reg.add(sub, [o] { return run_settle(*o); });
}

}  // namespace tissueq::cli
