// `tissueq bench learner`: the learner's cost in the cycle, and what it learns
// on the toy plant beside the baselines.
//   - ns per decision: select (epsilon-greedy over the 25 actions), the reward of
//     s', one TD update (its own max over 25 for s'), in training mode;
//   - ns per greedy select alone, and per evaluation of the 17 features of one
//     (s, a), and per Q over all 25 actions of one state;
//   - success rates over --seeds toy plants (toy_plant.hpp) of the default
//     configuration, the paper's raw form, the DESIGN.md starting point, the
//     non-cyclical rate, and the Broyden and random baselines.
// Timings: --batches batches of --reps calls each over a fixed ring of states;
// the median and the minimum batch (ns per call) are reported.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "commands.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/learning/broyden_servo.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/learning/random_policy.hpp"
#include "tissueq/learning/reward.hpp"
#include "tissueq/learning/toy_plant.hpp"

namespace tissueq::cli {

namespace {

using namespace tissueq::learning;
using Clock = std::chrono::steady_clock;

struct LearnerBenchOptions {
  int reps = 20000;
  int batches = 31;
  int seeds = 100;
  std::string json;
  // A custom configuration to rate beside the fixed ones (any flag set adds it).
  double scale = LearnerConfig{}.features.error_scale_px;
  double gain = LearnerConfig{}.learning_rate.gain;
  double k = LearnerConfig{}.learning_rate.k;
  int cycle = LearnerConfig{}.learning_rate.cycle_actions;
  double low = LearnerConfig{}.learning_rate.low_ratio;
  bool custom = false;
};

struct Timing {
  double median_ns = 0;
  double min_ns = 0;
};

// Runs body(i) reps times per batch; returns ns per call.
template <class Body>
Timing time_it(int batches, int reps, Body&& body) {
  std::vector<double> per_call;
  per_call.reserve(static_cast<std::size_t>(batches));
  for (int b = 0; b < batches; ++b) {
    const auto t0 = Clock::now();
    for (int i = 0; i < reps; ++i) body(i);
    const auto t1 = Clock::now();
    per_call.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / reps);
  }
  std::sort(per_call.begin(), per_call.end());
  return {per_call[per_call.size() / 2], per_call.front()};
}

nlohmann::json timing_json(const Timing& t) {
  return {{"median_ns", t.median_ns}, {"min_ns", t.min_ns}};
}

// States along a real trajectory (random actions on a toy plant), so that the
// branches and the argmax see varied inputs.
std::vector<State> state_ring(std::size_t n) {
  ToyPlant plant(17);
  RandomPolicy random(17);
  std::vector<State> states;
  states.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 200 == 0) plant.reset();
    states.push_back(plant.step(random.select()));
  }
  return states;
}

struct Rate {
  int solved = 0;
  int diverged = 0;
  double median_final_px = 0;
};

Rate learner_rate(const LearnerConfig& base, int seeds, const ToyPlantConfig& plant = {},
                  bool honour_validity = true) {
  Rate r;
  std::vector<double> finals;
  for (int s = 0; s < seeds; ++s) {
    LearnerConfig cfg = base;
    cfg.seed = 1000 + static_cast<std::uint64_t>(s);
    const ToyTrial t =
        run_toy_trial(cfg, static_cast<std::uint64_t>(s + 1), plant, honour_validity);
    r.solved += t.success;
    r.diverged += t.diverged;
    finals.push_back(t.final_error_px);
  }
  std::sort(finals.begin(), finals.end());
  r.median_final_px = finals[finals.size() / 2];
  return r;
}

template <class Policy>
Rate baseline_rate(int seeds, int actions, Policy make) {
  Rate r;
  std::vector<double> finals;
  for (int s = 0; s < seeds; ++s) {
    ToyPlant plant(static_cast<std::uint64_t>(s + 1));
    auto policy = make(static_cast<std::uint64_t>(s + 1));
    for (int i = 0; i < actions; ++i) {
      const State st = plant.state();
      const int a = policy.select(st);
      const State& next = plant.step(a);
      if constexpr (requires { policy.observe(a, st, next); }) policy.observe(a, st, next);
    }
    r.solved += reward(plant.state()) > kPaperSuccessReward;
    finals.push_back(plant.state().error().norm());
  }
  std::sort(finals.begin(), finals.end());
  r.median_final_px = finals[finals.size() / 2];
  return r;
}

nlohmann::json rate_json(const Rate& r, int seeds, const char* what) {
  return {{"config", what},         {"solved", r.solved},
          {"seeds", seeds},         {"success_rate", static_cast<double>(r.solved) / seeds},
          {"diverged", r.diverged}, {"median_final_error_px", r.median_final_px}};
}

// The learner's costs per call (medians of batches), into `j`.
void time_costs(const LearnerBenchOptions& o, apps::ProgressBar& bar, nlohmann::json& j) {
  const std::vector<State> ring = state_ring(4096);
  const std::size_t mask = ring.size() - 1;
  volatile double sink = 0;

  // Decision: select + reward + update, training mode at epsilon 0.1 (episode 9).
  QLearner learner{LearnerConfig{}};
  learner.begin_episode(9);
  const Timing decision = time_it(o.batches, o.reps, [&](int i) {
    const State& s = ring[static_cast<std::size_t>(i) & mask];
    const State& s_next = ring[static_cast<std::size_t>(i + 1) & mask];
    const Decision d = learner.select(s);
    const StepResult r = learner.update(s, d.action, reward(s_next), s_next, true);
    sink = sink + r.td_error;
    if ((i & 127) == 0) learner.begin_episode(9);  // keep the point (and alpha) steady
  });
  bar.update(1, "decision");
  QLearner greedy_learner{LearnerConfig{}};
  greedy_learner.set_mode(Mode::kGreedyTest);
  const Timing greedy = time_it(o.batches, o.reps, [&](int i) {
    sink = sink + greedy_learner.greedy(ring[static_cast<std::size_t>(i) & mask]);
  });
  bar.update(2, "greedy");
  const FeatureConfig fc{};
  const Timing feature = time_it(o.batches, o.reps, [&](int i) {
    const FeatureVector f = features(ring[static_cast<std::size_t>(i) & mask], i % kActions, fc);
    sink = sink + f(i % kFeatures);
  });
  bar.update(3, "features");
  const Weights w = learner.weights();
  const Timing qall = time_it(o.batches, o.reps, [&](int i) {
    std::array<double, kActions> q;
    q_all(w, state_features(ring[static_cast<std::size_t>(i) & mask], fc), q);
    sink = sink + q[static_cast<std::size_t>(i % kActions)];
  });
  bar.update(4, "q_all");
  // The naive floor the issue names: 25 feature vectors of 17 and 25 dot products.
  const Timing naive = time_it(o.batches, o.reps, [&](int i) {
    const StateFeatures sf = state_features(ring[static_cast<std::size_t>(i) & mask], fc);
    double best = -1e300;
    for (int a = 0; a < kActions; ++a) best = std::max(best, w.dot(features(sf, a)));
    sink = sink + best;
  });
  bar.update(5, "naive");

  j["ns_per_decision"] = timing_json(decision);
  j["ns_per_greedy_select"] = timing_json(greedy);
  j["ns_per_feature_evaluation"] = timing_json(feature);
  j["ns_per_q_all_25"] = timing_json(qall);
  j["ns_per_naive_argmax_25x17"] = timing_json(naive);
  j["decision_goal_ns"] = 200;
  j["decision_within_goal"] = decision.median_ns <= 200.0;
}

// Toy-plant success rates of the learner's configurations and the baselines.
nlohmann::json success_rates(const LearnerBenchOptions& o, apps::ProgressBar& bar) {
  const int n = o.seeds;
  LearnerConfig design;  // DESIGN.md's starting point
  design.features.error_scale_px = 100;
  design.learning_rate.gain = 0.3;
  design.learning_rate.k = 1000;
  design.learning_rate.cycle_actions = 0;
  LearnerConfig flat;  // the default without the cycle
  flat.learning_rate.cycle_actions = 0;
  nlohmann::json rates = nlohmann::json::array();
  rates.push_back(
      rate_json(learner_rate(LearnerConfig{}, n), n,
                "default: scale 200 px, alpha = 0.7 K/(K+n) cyclical (200, 0.5), K 3000"));
  bar.update(6, "default");
  if (o.custom) {
    LearnerConfig c;
    c.features.error_scale_px = o.scale;
    c.learning_rate.gain = o.gain;
    c.learning_rate.k = o.k;
    c.learning_rate.cycle_actions = o.cycle;
    c.learning_rate.low_ratio = o.low;
    if (const char* why = c.validate()) throw UsageError(std::string("custom config: ") + why);
    const std::string what = "custom: scale " + nlohmann::json(o.scale).dump() + " px, gain " +
                             nlohmann::json(o.gain).dump() + ", K " + nlohmann::json(o.k).dump() +
                             ", cycle " + std::to_string(o.cycle) + ", low " +
                             nlohmann::json(o.low).dump();
    rates.push_back(rate_json(learner_rate(c, n), n, what.c_str()));
  }
  rates.push_back(rate_json(learner_rate(flat, n), n, "default without the cycle"));
  rates.push_back(rate_json(learner_rate(design, n), n,
                            "DESIGN.md start: scale 100 px, alpha = 0.3 K/(K+n), K 1000"));
  bar.update(7, "variants");
  rates.push_back(rate_json(learner_rate(LearnerConfig::paper(1000.0), n), n,
                            "paper raw form: scale 1, alpha = K/(K+n), K 1000"));
  LearnerConfig raw_small = LearnerConfig::paper(3000.0);  // raw features, the default's step
  raw_small.learning_rate.gain = 0.7 / (200.0 * 200.0);    // on f1..f16 (but f17's is tiny)
  rates.push_back(
      rate_json(learner_rate(raw_small, n), n,
                "raw features, alpha = 1.75e-5 K/(K+n), K 3000 (default step on f1..f16)"));
  bar.update(8, "paper");
  rates.push_back(rate_json(baseline_rate(n, 200, [](std::uint64_t) { return BroydenServo{}; }), n,
                            "baseline: Broyden visual servoing, 200 actions"));
  rates.push_back(rate_json(baseline_rate(n, 200, [](std::uint64_t s) { return RandomPolicy{s}; }),
                            n, "baseline: random actions, 200 actions"));
  bar.update(9, "baselines");
  return rates;
}

// The default configuration on harder or easier toy plants than the test's.
nlohmann::json plant_variants(int n, apps::ProgressBar& bar) {
  nlohmann::json variants = nlohmann::json::array();
  struct Variant {
    const char* what;
    ToyPlantConfig plant;
  };
  ToyPlantConfig fine, coarse, far, coupled;
  fine.min_px_per_step = 1.0;
  fine.max_px_per_step = 3.0;
  coarse.min_px_per_step = 3.0;
  coarse.max_px_per_step = 8.0;
  far.max_goal_steps = 12;
  coupled.cross_coupling = 0.35;
  ToyPlantConfig noisy;
  noisy.pixel_noise = 1.0;
  for (const Variant& v :
       {Variant{"1-3 px per step", fine}, Variant{"3-8 px per step", coarse},
        Variant{"goals up to 12 steps away", far}, Variant{"cross coupling 0.35", coupled},
        Variant{"observed TTPs +-1 px uniform noise", noisy}})
    variants.push_back(rate_json(learner_rate(LearnerConfig{}, n, v.plant), n, v.what));
  ToyPlantConfig occluded;  // 10 % of views lose TTP 1 (reported at pixel (0, 0))
  occluded.occlusion_rate = 0.1;
  variants.push_back(rate_json(learner_rate(LearnerConfig{}, n, occluded, true), n,
                               "10 % occluded views, updates halted (paper)"));
  variants.push_back(rate_json(learner_rate(LearnerConfig{}, n, occluded, false), n,
                               "10 % occluded views, learned as if valid"));
  bar.update(10, "variants");
  return variants;
}

int run_learner_bench(const LearnerBenchOptions& o) {
  if (o.reps < 1 || o.reps > 10000000) throw UsageError("--reps: must be in [1, 1e7]");
  if (o.batches < 1 || o.batches > 10001) throw UsageError("--batches: must be in [1, 10001]");
  if (o.seeds < 1 || o.seeds > 100000) throw UsageError("--seeds: must be in [1, 100000]");

  apps::ProgressBar bar("bench learner", 10);
  nlohmann::json j = {{"bench", "learner"}, {"reps", o.reps}, {"batches", o.batches}};
  time_costs(o, bar, j);
  const nlohmann::json rates = success_rates(o, bar);
  const nlohmann::json variants = plant_variants(o.seeds, bar);
  bar.finish();
  j["toy_plant"] = {{"budget", "10 episodes x 200 actions, then one greedy episode"},
                    {"success", "final |e| < 12.5 px"},
                    {"results", rates},
                    {"default_config_on_other_plants", variants}};
  const std::string text = j.dump(2) + "\n";
  std::cout << text;
  if (!o.json.empty()) apps::write_file_atomic(o.json, text);
  return 0;
}

}  // namespace

void register_bench_learner(CLI::App& bench, Registry& reg) {
  auto o = std::make_shared<LearnerBenchOptions>();
  CLI::App* sub =
      bench.add_subcommand("learner", "Learner cost per decision and toy-plant success rates");
  sub->add_option("--reps", o->reps, "calls per timed batch")->capture_default_str();
  sub->add_option("--batches", o->batches, "timed batches (median reported)")
      ->capture_default_str();
  sub->add_option("--seeds", o->seeds, "toy plants per success rate")->capture_default_str();
  sub->add_option("--scale", o->scale, "custom config: error_scale_px")
      ->each([o](const std::string&) { o->custom = true; });
  sub->add_option("--gain", o->gain, "custom config: learning-rate gain")
      ->each([o](const std::string&) { o->custom = true; });
  sub->add_option("--k", o->k, "custom config: K")->each([o](const std::string&) {
    o->custom = true;
  });
  sub->add_option("--cycle", o->cycle, "custom config: cycle length in actions (0: flat)")
      ->each([o](const std::string&) { o->custom = true; });
  sub->add_option("--low", o->low, "custom config: low / upper bound within a cycle")
      ->each([o](const std::string&) { o->custom = true; });
  sub->add_option("--json", o->json, "also write the figures to this file");
  reg.add(sub, [o] { return run_learner_bench(*o); });
}

}  // namespace tissueq::cli
