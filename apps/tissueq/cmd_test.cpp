// `tissueq test --scene F --policy P --out DIR`: one greedy test episode
// (epsilon = 0, alpha = 0) of a trained policy on the simulated plant, ending
// when the paper's stop feature holds. Writes summary.json (final_error_px,
// success, actions, actions_to_success), test.csv, error.png, frames.png and
// episode.avi as one transaction (apps::OutputDir): summary.json goes in last,
// so the folder never shows a video or a CSV without their summary.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "episode_frames.hpp"
#include "option_checks.hpp"
#include "run_output.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/output_dir.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/learning/policy_file.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/system/sim_session.hpp"
#include "tuning_options.hpp"

namespace tissueq::cli {

namespace {

struct TestOptions {
  std::string scene;
  std::string policy;
  std::string out;
  std::optional<int> actions;  // the scene's N_action unless given
  bool no_video = false;
  bool quiet = false;
  SessionTuning tuning;
};

using Idp = std::array<std::array<double, 2>, 2>;

// Records every rendered frame with a caption (action number, |e|) for
// episode.avi and frames.png (the session keeps a pointer to the recorder).
std::unique_ptr<EpisodeFrames> record_frames(system::SimSession& session, const sim::Scene& scene,
                                             const std::filesystem::path& video, const Idp& idp) {
  const auto& res = scene.camera.resolution;
  auto frames = std::make_unique<EpisodeFrames>(video, res[0], res[1], idp);
  session.set_frame_sink([&scene, idp, rec = frames.get(), n = 0](
                             const hal::FrameBuffer& f, const rt::Observation& obs) mutable {
    learning::State s;
    for (int k = 0; k < 2; ++k) {
      s.t[k] = {obs.ttp[k].u, obs.ttp[k].v};
      s.d[k] = {idp[k][0], idp[k][1]};
    }
    char cap[96];
    std::snprintf(cap, sizeof(cap), "%s test: action %d  |e| = %.1f px", scene.name.c_str(), n++,
                  s.error().norm());
    rec->add(f, obs, cap);
  });
  return frames;
}

struct TestRun {
  std::vector<control::DecisionRecord> rows;
  control::LockstepResult r;
  bool partial = false;  // interrupted by a signal
};

// Runs the episode 2000 cycles at a time, draining the decision records, until
// it ends, a safe stop or a signal.
TestRun run_episode(system::SimSession& session, control::Controller& ctl,
                    control::Controller::Records& records, const sim::Scene& scene,
                    int test_actions) {
  control::LockstepExecutor ex(session.clock(), &session, session.plant().step_ns());
  apps::ProgressBar bar("test " + scene.name, static_cast<std::uint64_t>(test_actions));
  TestRun run;
  for (;;) {
    run.r = ex.run(ctl, 2000);
    control::DecisionRecord rec;
    while (records.pop(rec)) run.rows.push_back(rec);
    bar.update(run.rows.empty() ? 0 : static_cast<std::uint64_t>(run.rows.back().index));
    if (run.r.outcome != rt::CycleOutcome::kContinue) break;
    if (interrupted()) {
      run.partial = true;
      break;
    }
  }
  bar.finish();
  return run;
}

int run_test(const TestOptions& o) {
  const sim::Scene scene = system::load_scene(o.scene);
  const learning::Policy policy = learning::load_policy(o.policy);
  const auto& res = scene.camera.resolution;
  system::check_policy_image(policy, o.policy, res[0], res[1], "scene " + o.scene);
  apps::OutputDir od(o.out, {"summary.json", "test.csv", "error.png", "frames.png", "episode.avi"});
  install_interrupt_handler();

  system::SimSession session(scene, o.tuning);
  // Test with the features it was trained with.
  const learning::LearnerConfig lc =
      learning::config_for(policy, system::learner_config(scene, policy.training.seed));
  learning::QLearner learner(lc);
  learner.set_weights(policy.weights);
  auto records = std::make_unique<control::Controller::Records>();
  control::Controller ctl(session.arm(), session.mailbox(), learner, session, *records);
  control::ControllerConfig cc = session.controller_config(false);
  if (o.actions) cc.test_actions = *o.actions;
  if (!ctl.configure(cc, session.safety_limits()).is_ok()) {
    throw std::runtime_error(o.scene + ": actions: the controller refused the scene's settings");
  }

  const Idp idp{
      {{session.idps()[0].u, session.idps()[0].v}, {session.idps()[1].u, session.idps()[1].v}}};
  std::unique_ptr<EpisodeFrames> frames;
  if (!o.no_video) frames = record_frames(session, scene, od.staged("episode.avi"), idp);

  const TestRun run = run_episode(session, ctl, *records, scene, cc.test_actions);
  const auto& rows = run.rows;
  const bool failed = run.r.outcome == rt::CycleOutcome::kDeactivate;
  const bool partial = run.partial || failed;
  const auto& sum = ctl.summary();
  const double success_error_px = learning::error_norm_of_reward(lc.features.success_reward);

  od.attempt_text("test.csv", decisions_csv(rows));
  if (!rows.empty()) {
    od.attempt("error.png", [&](const std::filesystem::path& p) {
      write_error_plot(rows, scene.name, success_error_px, p);
    });
  }
  if (frames) {
    od.attempt("episode.avi", [&](const std::filesystem::path&) { frames->finish_video(); });
    od.attempt("frames.png", [&](const std::filesystem::path& p) { frames->write_strip(p); });
  }

  nlohmann::json j = {
      {"scene", scene.name},
      {"scene_file", o.scene},
      {"policy", o.policy},
      {"true_final_error_px", session.true_error_px()},
      {"stretch_clamps", ctl.safety().counters().stretch_clamps},
      {"action_budget", cc.test_actions},
      {"git_revision", git_revision()},
  };
  j.update(episode_summary_json(sum, rows, success_error_px, partial));
  if (failed) j["fail_safe_reason"] = rt::to_string(sum.status.reason);
  j["outputs_failed"] = od.failures();
  od.attempt_text("summary.json", j.dump(2) + "\n");
  // No video or CSV without their summary: on its failure the folder keeps the old run.
  od.commit(apps::OutputDir::Without::kAllOrNothing);
  for (const std::string& f : od.failures()) std::fprintf(stderr, "tissueq: %s\n", f.c_str());
  if (!o.quiet) {
    std::printf("test %s: final error %.1f px, %s after %d actions; results in %s\n",
                scene.name.c_str(), sum.final_error_px, sum.success ? "success" : "no success",
                rows.empty() ? 0 : rows.back().index, o.out.c_str());
  }
  if (failed) {
    throw std::runtime_error(o.scene + ": test stopped by a safe stop (" + safe_stop_text(ctl) +
                             ")");
  }
  if (!od.failures().empty())
    throw std::runtime_error(o.out + ": outputs incomplete (each named above)");
  return partial ? 130 : 0;
}

}  // namespace

void register_test(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<TestOptions>();
  CLI::App* sub = root.add_subcommand("test", "Run a trained policy greedily on a simulated scene");
  sub->add_option("--scene", o->scene, "scene file (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--policy", o->policy, "policy.json from tissueq train")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "output folder")->required();
  sub->add_option_function<int>(
         "--actions", [o](int n) { o->actions = n; },
         "most actions of the test episode (default: the scene's N_action)")
      ->check(integer_in(1, sim::kMaxActionsPerEpisode));
  sub->add_flag("--no-video", o->no_video, "skip episode.avi and frames.png");
  sub->add_flag("--quiet", o->quiet, "no closing line");
  add_tuning_options(sub, o->tuning);
  reg.add(sub, [o] { return run_test(*o); });
}

}  // namespace tissueq::cli
