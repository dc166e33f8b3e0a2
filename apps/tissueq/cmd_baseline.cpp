// `tissueq baseline --scene F --kind random|broyden --seed N --out DIR`: one
// episode of a learner-issue baseline on the simulated plant: the Controller's
// test episode with a baseline decision rule (learning::RandomPolicy,
// learning::BroydenServo) in the learner's place. Broyden's servo learns its
// Jacobian online from each move; the episode ends when it chooses "both still"
// with R(s) > the success threshold; random actions never stop early. Writes
// summary.json with the test command's fields (final_error_px, success,
// actions, actions_to_success).
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "commands.hpp"
#include "option_checks.hpp"
#include "run_output.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/control/controller.hpp"
#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/learning/broyden_servo.hpp"
#include "tissueq/learning/random_policy.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/system/sim_session.hpp"
#include "tuning_options.hpp"

namespace tissueq::cli {

namespace {

struct BaselineOptions {
  std::string scene;
  std::string kind = "broyden";
  std::uint64_t seed = 1;
  std::string out;
};

std::unique_ptr<learning::DecisionRule> make_rule(const std::string& kind, std::uint64_t seed,
                                                  double success_reward) {
  if (kind == "random") return std::make_unique<learning::RandomPolicy>(seed, success_reward);
  learning::BroydenConfig c;
  c.success_reward = success_reward;
  return std::make_unique<learning::BroydenServo>(c);
}

int run_baseline(const BaselineOptions& o) {
  const sim::Scene scene = system::load_scene(o.scene);
  apps::ensure_dir(o.out);
  const std::filesystem::path out(o.out);
  install_interrupt_handler();
  system::SimSession session(scene);
  const learning::LearnerConfig lc = system::learner_config(scene, o.seed);
  const auto rule = make_rule(o.kind, o.seed, lc.features.success_reward);
  auto records = std::make_unique<control::Controller::Records>();
  control::Controller ctl(session.arm(), session.mailbox(), *rule, session, *records);
  const control::ControllerConfig cc = session.controller_config(false);
  if (!ctl.configure(cc, session.safety_limits()).is_ok())
    throw std::runtime_error(o.scene + ": actions: the baseline refused the scene's settings");
  control::LockstepExecutor ex(session.clock(), &session, session.plant().step_ns());
  std::vector<control::DecisionRecord> rows;
  control::LockstepResult r;
  bool partial = false;
  for (;;) {
    r = ex.run(ctl, 2000);
    control::DecisionRecord rec;
    while (records->pop(rec)) rows.push_back(rec);
    if (r.outcome != rt::CycleOutcome::kContinue) break;
    if (interrupted()) {
      partial = true;
      break;
    }
  }
  const bool failed = r.outcome == rt::CycleOutcome::kDeactivate;
  partial = partial || failed;
  const control::ControllerSummary& s = ctl.summary();
  // One row per observation: the first is the start, the last one's index is
  // the number of actions taken.
  nlohmann::json j = {
      {"scene", scene.name},
      {"scene_file", o.scene},
      {"baseline", o.kind},
      {"seed", o.seed},
      {"initial_error_px", rows.empty() ? 0.0 : rows.front().error_px},
      {"final_error_px", s.final_error_px},
      {"success", s.success && !partial},
      {"actions", rows.empty() ? 0 : rows.back().index},
      {"actions_to_success",
       s.actions_to_success >= 0 ? nlohmann::json(s.actions_to_success) : nlohmann::json(nullptr)},
      {"occluded", s.occluded},
      {"true_final_error_px", session.true_error_px()},
      {"stretch_clamps", ctl.safety().counters().stretch_clamps},
      {"action_budget", cc.test_actions},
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
  sub->add_option("--seed", o->seed, "seed of the random actions")
      ->check(seed_value())
      ->capture_default_str();
  sub->add_option("--out", o->out, "output folder")->required();
  reg.add(sub, [o] { return run_baseline(*o); });
}

}  // namespace tissueq::cli
