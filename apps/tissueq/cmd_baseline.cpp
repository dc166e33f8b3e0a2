// `tissueq baseline --scene F --kind random|broyden --seed N --out DIR`: one
// episode of a learner-issue baseline on the simulated plant, in the test
// episode's loop (baseline_task.hpp). Writes summary.json with the test
// command's fields (final_error_px, success, actions, actions_to_success).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "baseline_task.hpp"
#include "commands.hpp"
#include "run_output.hpp"
#include "sim_session.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/sim/scene_io.hpp"

namespace tissueq::cli {

namespace {

struct BaselineOptions {
  std::string scene;
  std::string kind = "broyden";
  std::uint64_t seed = 1;
  std::string out;
};

int run_baseline(const BaselineOptions& o) {
  const sim::Scene scene = sim::load_scene(o.scene);
  const Baseline kind = o.kind == "random" ? Baseline::kRandom : Baseline::kBroyden;
  apps::ensure_dir(o.out);
  const std::filesystem::path out(o.out);
  install_interrupt_handler();
  SimSession session(scene);
  const learning::LearnerConfig lc = learner_config_for(scene, o.seed);
  BaselineTask task(kind, o.seed, session.arm(), session.mailbox(), session,
                    lc.features.success_reward);
  if (!task.configure(session.controller_config(false), session.safety_limits()).is_ok())
    throw std::runtime_error(o.scene + ": actions: the baseline refused the scene's settings");
  control::LockstepExecutor ex(session.clock(), &session, session.plant().step_ns());
  control::LockstepResult r;
  bool partial = false;
  for (;;) {
    r = ex.run(task, 2000);
    if (r.outcome != rt::CycleOutcome::kContinue) break;
    if (interrupted()) {
      partial = true;
      break;
    }
  }
  const bool failed = r.outcome == rt::CycleOutcome::kDeactivate;
  partial = partial || failed;
  const BaselineSummary& s = task.summary();
  nlohmann::json j = {
      {"scene", scene.name},
      {"scene_file", o.scene},
      {"baseline", o.kind},
      {"seed", o.seed},
      {"initial_error_px", s.initial_error_px},
      {"final_error_px", s.final_error_px},
      {"success", s.success && !partial},
      {"actions", s.actions},
      {"actions_to_success",
       s.actions_to_success >= 0 ? nlohmann::json(s.actions_to_success) : nlohmann::json(nullptr)},
      {"occluded", s.occluded},
      {"partial", partial},
      {"git_revision", git_revision()},
  };
  if (failed) j["fail_safe_reason"] = rt::to_string(s.status.reason);
  apps::write_file_atomic(out / "summary.json", j.dump(2) + "\n");
  if (failed)
    throw std::runtime_error(o.scene + ": baseline stopped by a safe stop (" +
                             rt::to_string(s.status.reason) + ")");
  return partial ? 130 : 0;
}

}  // namespace

void register_baseline(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<BaselineOptions>();
  CLI::App* sub =
      root.add_subcommand("baseline", "Run a baseline (random actions, Broyden servo) on a scene");
  sub->add_option("--scene", o->scene, "scene file (YAML)")->required()->check(CLI::ExistingFile);
  sub->add_option("--kind", o->kind, "random or broyden")
      ->check(CLI::IsMember({"random", "broyden"}))
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "seed of the random actions")->capture_default_str();
  sub->add_option("--out", o->out, "output folder")->required();
  reg.add(sub, [o] { return run_baseline(*o); });
}

}  // namespace tissueq::cli
