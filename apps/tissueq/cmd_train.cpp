// `tissueq train --scene F --seed N --out DIR [--resume DIR]`: Algorithm 1 on
// the simulated plant under the lockstep executor. Writes policy.json, then
// train.csv and reward.png, then summary.json, as one transaction
// (apps::OutputDir), and DIR/checkpoint.bin after every episode
// (system/checkpoint.hpp); an interrupted run writes what it has with
// "partial": true, no policy.json and its last checkpoint, from which
// --resume continues (byte-identical to an uninterrupted run).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "option_checks.hpp"
#include "run_output.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/output_dir.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/learning/policy_file.hpp"
#include "tissueq/sim/camera.hpp"
#include "tissueq/system/checkpoint.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/system/sim_session.hpp"
#include "tuning_options.hpp"

namespace tissueq::cli {

namespace {

struct TrainOptions {
  std::string scene;
  std::uint64_t seed = 1;
  std::string out;
  std::optional<int> episodes;  // the scene's training.episodes unless given
  std::optional<int> actions;   // the scene's training.actions_per_episode unless given
  bool quiet = false;
  std::string resume;  // folder whose checkpoint.bin to continue from
  int stop_after = 0;  // stop as an interrupt would once this many episodes are checkpointed
  SessionTuning tuning;
};

// What shapes the run besides the scene file and the binary (--full-frames
// and --quiet do not: same results).
std::string train_settings(const TrainOptions& o, const sim::Scene& scene) {
  const SessionTuning& t = o.tuning;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "train seed=%llu episodes=%d actions=%d %a %a %a %a %d %a %a %d %d %d",
                static_cast<unsigned long long>(o.seed), scene.training.episodes,
                scene.training.actions_per_episode, t.error_scale_px, t.lr_gain, t.lr_k,
                t.max_stretch_m, t.normalized_step, t.min_area_fraction, t.min_fill_ratio,
                t.retreat, t.stop_prior, t.action_mask);
  return buf;
}

constexpr std::uint64_t kChunkCycles = 2000;

// The scene file with the command line's --episodes / --actions overrides.
sim::Scene load_training_scene(const TrainOptions& o) {
  sim::Scene scene = system::load_scene(o.scene);
  if (o.episodes) scene.training.episodes = *o.episodes;
  if (o.actions) scene.training.actions_per_episode = *o.actions;
  return scene;
}

struct TrainRun {
  std::vector<control::DecisionRecord> rows;
  control::LockstepResult r;
  bool partial = false;  // interrupted by a signal or --stop-after
  int checkpoint = -1;   // episodes in the last checkpoint written (-1: none)
  std::string checkpoint_error;
  int checkpoints_written = 0;  // by this process
  double checkpoint_ms_total = 0.0, checkpoint_ms_max = 0.0;
  std::uintmax_t checkpoint_bytes = 0;
};

// The checkpoints: DIR/checkpoint.bin after each episode, between chunks (off
// the cycle). A failed write is said once and the training goes on.
struct Checkpointer {
  apps::OutputDir& out;
  system::CheckpointTap& tap;
  std::uint64_t fingerprint;
  // Writes the newest snapshot if there is one; returns its episode count.
  void poll(TrainRun& run) {
    system::EpisodeSnapshot snap;
    if (!tap.take(snap)) return;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      out.invalidate();  // the old run's summary must not vouch for this checkpoint
      system::save_checkpoint(out.dir() / "checkpoint.bin",
                              system::checkpoint_of(snap, run.rows, fingerprint));
      run.checkpoint = snap.progress.episode;
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ++run.checkpoints_written;
      run.checkpoint_ms_total += ms;
      run.checkpoint_ms_max = std::max(run.checkpoint_ms_max, ms);
      run.checkpoint_bytes = std::filesystem::file_size(out.dir() / "checkpoint.bin");
    } catch (const std::exception& e) {
      if (run.checkpoint_error.empty())
        std::fprintf(stderr, "tissueq: %s; training goes on\n", e.what());
      run.checkpoint_error = e.what();
    }
  }
};

// Runs the controller kChunkCycles at a time, draining its decision records,
// writing checkpoints and updating the progress bar, until training ends, a
// safe stop, a signal or --stop-after.
TrainRun run_chunks(control::LockstepExecutor& ex, control::Controller& ctl,
                    control::Controller::Records& records, const sim::Scene& scene,
                    Checkpointer& cps, TrainRun run, int stop_after) {
  const auto total = static_cast<std::uint64_t>(scene.training.episodes) *
                     static_cast<std::uint64_t>(scene.training.actions_per_episode);
  apps::ProgressBar bar("train " + scene.name, total);
  run.rows.reserve(total);
  for (;;) {
    run.r = ex.run(ctl, kChunkCycles);
    control::DecisionRecord rec;
    while (records.pop(rec)) run.rows.push_back(rec);
    cps.poll(run);
    char note[64];
    std::snprintf(note, sizeof(note), "ep %d R %.3f", ctl.episode() + 1,
                  run.rows.empty() ? 0.0 : run.rows.back().reward);
    bar.update(run.rows.size(), note);
    if (run.r.outcome != rt::CycleOutcome::kContinue) break;
    if (interrupted() || (stop_after > 0 && run.checkpoint >= stop_after)) {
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

// Where the wall time went, in ms per action: render (the tracker's frames),
// track, the plant's steps with the controller's cycles between two frames,
// and the rest (draining records, checkpoints, the progress bar), for
// docs/simulation.md ("Training speed").
nlohmann::json phase_ms_per_action(const system::PhaseTimes& t, double wall_s,
                                   std::size_t actions) {
  const double per = actions > 0 ? 1e3 / static_cast<double>(actions) : 0.0;
  return {{"render", t.grab_s * per},
          {"track", t.track_s * per},
          {"plant_and_control", t.between_s * per},
          {"other", (wall_s - t.grab_s - t.track_s - t.between_s) * per}};
}

// The outputs, policy first (a failed plot never costs it), the summary last;
// each failure is one line on stderr. Returns whether every output was written.
bool write_train_outputs(apps::OutputDir& od, const TrainContext& c, const TrainRun& run,
                         double wall_s, bool partial, bool failed) {
  const auto& sum = c.ctl.summary();
  const bool usable = !partial && !sum.diverged;
  bool policy_ok = false;
  if (usable) {
    const learning::Policy policy = learning::policy_of(
        c.learner,
        {c.scene.name, c.o.seed, c.scene.training.episodes, c.scene.training.actions_per_episode,
         git_revision(), c.scene.camera.resolution[0], c.scene.camera.resolution[1]});
    policy_ok = od.attempt(
        "policy.json", [&](const std::filesystem::path& p) { learning::save_policy(p, policy); });
  }
  od.attempt_text("train.csv", decisions_csv(run.rows));
  if (!run.rows.empty()) {
    od.attempt("reward.png", [&](const std::filesystem::path& p) {
      write_reward_plot(run.rows, c.scene.name, c.scene.training.success_reward, p);
    });
  }
  nlohmann::json j = train_summary(c, run, wall_s, partial,
                                   policy_ok ? (od.dir() / "policy.json").string() : std::string());
  if (failed) j["fail_safe_reason"] = rt::to_string(sum.status.reason);
  j["checkpoint"] = run.checkpoint >= 0
                        ? nlohmann::json{{"episode", run.checkpoint},
                                         {"file", (od.dir() / "checkpoint.bin").string()},
                                         {"written", run.checkpoints_written},
                                         {"bytes", run.checkpoint_bytes},
                                         {"write_ms_max", run.checkpoint_ms_max},
                                         {"write_ms_total", run.checkpoint_ms_total}}
                        : nlohmann::json(nullptr);
  if (!run.checkpoint_error.empty()) j["checkpoint_error"] = run.checkpoint_error;
  j["resumed_from"] = c.o.resume.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.o.resume);
  j["phase_ms_per_action"] = phase_ms_per_action(c.session.phase_times(), wall_s, run.rows.size());
  j["outputs_failed"] = od.failures();  // written before the summary
  od.attempt_text("summary.json", j.dump(2) + "\n");
  od.commit();
  for (const std::string& f : od.failures()) std::fprintf(stderr, "tissueq: %s\n", f.c_str());
  return od.failures().empty();
}

int run_train(const TrainOptions& o) {
  const sim::Scene scene = load_training_scene(o);
  if (o.stop_after < 0) throw UsageError("--stop-after: must be >= 1");
  const std::uint64_t fp =
      system::checkpoint_fingerprint({o.scene}, train_settings(o, scene), git_revision());
  system::TrainingCheckpoint cp;
  if (!o.resume.empty()) {
    const auto file = std::filesystem::path(o.resume) / "checkpoint.bin";
    cp = system::load_checkpoint(file, fp);
    if (cp.episode() >= scene.training.episodes)
      throw std::runtime_error(file.string() + ": its training is whole (" +
                               std::to_string(cp.episode()) + " episodes); nothing to resume");
  }
  apps::OutputDir od(o.out, {"summary.json", "train.csv", "policy.json", "reward.png"});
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
  system::CheckpointTap tap(learner, &session);
  ctl.set_episode_observer(&tap);
  control::LockstepExecutor ex(session.clock(), &session, session.plant().step_ns());
  TrainRun start;
  if (!o.resume.empty()) {
    system::resume_session(cp, session, ctl, learner, ex.period_ns());
    start.rows = std::move(cp.rows);
    start.checkpoint = cp.episode();
  }
  Checkpointer cps{od, tap, fp};
  const TrainRun run = run_chunks(ex, ctl, *records, scene, cps, std::move(start), o.stop_after);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& sum = ctl.summary();
  const bool failed = run.r.outcome == rt::CycleOutcome::kDeactivate;
  const bool partial = run.partial || failed || records->dropped() > 0;
  const bool whole = write_train_outputs(od, {o, scene, session, learner, ctl, records->dropped()},
                                         run, wall_s, partial, failed);
  if (!o.quiet) {
    std::printf("trained %s seed %llu: %zu actions in %.1f s, occluded %llu; results in %s\n",
                scene.name.c_str(), static_cast<unsigned long long>(o.seed), run.rows.size(),
                wall_s, static_cast<unsigned long long>(sum.occluded), o.out.c_str());
  }
  if (partial && run.checkpoint >= 0) {
    std::fprintf(stderr,
                 "tissueq: train: stopped; checkpoint after episode %d kept in %s (--resume %s)\n",
                 run.checkpoint, (od.dir() / "checkpoint.bin").c_str(), o.out.c_str());
  }
  if (failed) {
    throw std::runtime_error(o.scene + ": training stopped by a safe stop (" + safe_stop_text(ctl) +
                             "); partial results in " + o.out);
  }
  if (sum.diverged) throw std::runtime_error(o.scene + ": the weights diverged; no policy written");
  if (!whole) throw std::runtime_error(o.out + ": outputs incomplete (each named above)");
  return partial ? 130 : 0;
}

}  // namespace

void register_train(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* sub = root.add_subcommand("train", "Train the Q-learner on a simulated scene");
  sub->add_option("--scene", o->scene, "scene file (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--seed", o->seed, "seed of the weights and exploration")
      ->check(seed_value())
      ->capture_default_str();
  sub->add_option("--out", o->out, "output folder")->required();
  sub->add_option_function<int>(
         "--episodes", [o](int n) { o->episodes = n; }, "override the scene's N_episode")
      ->check(integer_in(1, sim::kMaxEpisodes));
  sub->add_option_function<int>(
         "--actions", [o](int n) { o->actions = n; }, "override the scene's N_action")
      ->check(integer_in(1, sim::kMaxActionsPerEpisode));
  sub->add_flag("--quiet", o->quiet, "no closing line");
  sub->add_option("--resume", o->resume,
                  "continue from DIR/checkpoint.bin (same scene, seed and options)")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--stop-after", o->stop_after,
                  "stop as Ctrl-C would once this many episodes are checkpointed");
  add_tuning_options(sub, o->tuning);
  reg.add(sub, [o] { return run_train(*o); });
}

}  // namespace tissueq::cli
