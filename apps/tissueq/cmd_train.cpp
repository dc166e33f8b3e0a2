// `tissueq train --scene F --seed N --out DIR`: Algorithm 1 on the simulated
// plant under the lockstep executor. Writes summary.json, train.csv,
// policy.json and reward.png (each atomically); an interrupted run writes what
// it has with "partial": true and no policy.json.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "run_output.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/learning/policy_file.hpp"
#include "tissueq/sim/camera.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/system/sim_session.hpp"
#include "tuning_options.hpp"

namespace tissueq::cli {

namespace {

struct TrainOptions {
  std::string scene;
  std::uint64_t seed = 1;
  std::string out;
  int episodes = 0;  // 0: the scene's
  int actions = 0;   // 0: the scene's
  bool quiet = false;
  SessionTuning tuning;
};

constexpr std::uint64_t kChunkCycles = 2000;

// The scene file with the command line's --episodes / --actions overrides.
sim::Scene load_training_scene(const TrainOptions& o) {
  sim::Scene scene = system::load_scene(o.scene);
  if (o.episodes < 0) throw UsageError("--episodes: must be >= 1");
  if (o.actions < 0) throw UsageError("--actions: must be >= 1");
  if (o.episodes > 0) scene.training.episodes = o.episodes;
  if (o.actions > 0) scene.training.actions_per_episode = o.actions;
  return scene;
}

struct TrainRun {
  std::vector<control::DecisionRecord> rows;
  control::LockstepResult r;
  bool partial = false;  // interrupted by a signal
};

// Runs the controller kChunkCycles at a time, draining its decision records
// and updating the progress bar, until training ends, a safe stop or a signal.
TrainRun run_chunks(control::LockstepExecutor& ex, control::Controller& ctl,
                    control::Controller::Records& records, const sim::Scene& scene) {
  const auto total = static_cast<std::uint64_t>(scene.training.episodes) *
                     static_cast<std::uint64_t>(scene.training.actions_per_episode);
  apps::ProgressBar bar("train " + scene.name, total);
  TrainRun run;
  run.rows.reserve(total);
  for (;;) {
    run.r = ex.run(ctl, kChunkCycles);
    control::DecisionRecord rec;
    while (records.pop(rec)) run.rows.push_back(rec);
    char note[64];
    std::snprintf(note, sizeof(note), "ep %d R %.3f", ctl.episode() + 1,
                  run.rows.empty() ? 0.0 : run.rows.back().reward);
    bar.update(run.rows.size(), note);
    if (run.r.outcome != rt::CycleOutcome::kContinue) break;
    if (interrupted()) {
      run.partial = true;
      break;
    }
  }
  bar.finish();
  return run;
}

struct TrainContext {
  const TrainOptions& o;
  const sim::Scene& scene;
  const system::SimSession& session;
  const learning::QLearner& learner;
  const control::Controller& ctl;
  std::uint64_t records_dropped;
};

// summary.json: the run's settings, counts, final weights and safety counters.
nlohmann::json train_summary(const TrainContext& c, const TrainRun& run, double wall_s,
                             bool partial, const std::string& policy_path) {
  const auto& sum = c.ctl.summary();
  const auto& sc = c.ctl.safety().counters();
  const auto& w = c.learner.weights();
  const auto& idps = c.session.idps();
  return {
      {"scene", c.scene.name},
      {"scene_file", c.o.scene},
      {"seed", c.o.seed},
      {"episodes", c.scene.training.episodes},
      {"actions_per_episode", c.scene.training.actions_per_episode},
      {"actions", run.rows.size()},
      {"wall_s", wall_s},
      {"sim_s", static_cast<double>(run.r.end_ns) * 1e-9},
      {"frames", c.session.frames()},
      {"region_frames", c.session.region_frames()},  // rendered as the tracker's windows only
      {"final_weights_norm", w.norm()},
      {"weights", std::vector<double>(w.data(), w.data() + 17)},
      {"occluded", sum.occluded},
      {"updates_halted", sum.updates_halted},
      {"retreats", sum.retreats},
      {"diverged", sum.diverged},
      {"idp_px", {{idps[0].u, idps[0].v}, {idps[1].u, idps[1].v}}},
      {"safety",
       {{"workspace_clamps", sc.workspace_clamps},
        {"stretch_clamps", sc.stretch_clamps},
        {"step_limits", sc.step_limits},
        {"stale_holds", sc.stale_holds},
        {"faults", sc.faults}}},
      {"records_dropped", c.records_dropped},
      {"partial", partial},
      {"policy", policy_path},
      {"git_revision", git_revision()},
  };
}

int run_train(const TrainOptions& o) {
  const sim::Scene scene = load_training_scene(o);
  apps::ensure_dir(o.out);
  const std::filesystem::path out(o.out);
  install_interrupt_handler();

  // Region frames (the default here: no frame sink) rasterise faster on this
  // thread than handed to llvmpipe's workers; before the first OSMesa context.
  if (!o.tuning.full_frames) sim::prefer_inline_rasteriser();
  const auto t0 = std::chrono::steady_clock::now();
  system::SimSession session(scene, o.tuning);
  learning::QLearner learner(system::learner_config(scene, o.seed, o.tuning));
  auto records = std::make_unique<control::Controller::Records>();
  control::Controller ctl(session.arm(), session.mailbox(), learner, session, *records);
  if (!ctl.configure(session.controller_config(true), session.safety_limits()).is_ok()) {
    throw std::runtime_error(o.scene +
                             ": actions/training: the controller refused the scene's settings");
  }
  control::LockstepExecutor ex(session.clock(), &session, session.plant().step_ns());

  const TrainRun run = run_chunks(ex, ctl, *records, scene);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& sum = ctl.summary();
  const bool failed = run.r.outcome == rt::CycleOutcome::kDeactivate;
  const bool partial = run.partial || failed || records->dropped() > 0;

  apps::write_file_atomic(out / "train.csv", decisions_csv(run.rows));
  if (!run.rows.empty())
    write_reward_plot(run.rows, scene.name, scene.training.success_reward, out / "reward.png");

  const learning::Policy policy = learning::policy_of(
      learner, {scene.name, o.seed, scene.training.episodes, scene.training.actions_per_episode,
                git_revision(), scene.camera.resolution[0], scene.camera.resolution[1]});
  const bool usable = !partial && !sum.diverged;
  if (usable) learning::save_policy(out / "policy.json", policy);

  nlohmann::json j =
      train_summary({o, scene, session, learner, ctl, records->dropped()}, run, wall_s, partial,
                    usable ? (out / "policy.json").string() : std::string());
  if (failed) j["fail_safe_reason"] = rt::to_string(sum.status.reason);
  apps::write_file_atomic(out / "summary.json", j.dump(2) + "\n");
  if (!o.quiet) {
    std::printf("trained %s seed %llu: %zu actions in %.1f s, occluded %llu; results in %s\n",
                scene.name.c_str(), static_cast<unsigned long long>(o.seed), run.rows.size(),
                wall_s, static_cast<unsigned long long>(sum.occluded), o.out.c_str());
  }
  if (failed) {
    throw std::runtime_error(o.scene + ": training stopped by a safe stop (" + safe_stop_text(ctl) +
                             "); partial results in " + o.out);
  }
  if (sum.diverged) throw std::runtime_error(o.scene + ": the weights diverged; no policy written");
  return partial ? 130 : 0;
}

}  // namespace

void register_train(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* sub = root.add_subcommand("train", "Train the Q-learner on a simulated scene");
  sub->add_option("--scene", o->scene, "scene file (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--seed", o->seed, "seed of the weights and exploration")->capture_default_str();
  sub->add_option("--out", o->out, "output folder")->required();
  sub->add_option("--episodes", o->episodes, "override the scene's N_episode");
  sub->add_option("--actions", o->actions, "override the scene's N_action");
  sub->add_flag("--quiet", o->quiet, "no closing line");
  add_tuning_options(sub, o->tuning);
  reg.add(sub, [o] { return run_train(*o); });
}

}  // namespace tissueq::cli
