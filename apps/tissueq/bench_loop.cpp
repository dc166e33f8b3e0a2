// `tissueq bench loop`: the realtime executor's timing beside cyclictest's,
// measured in alternating rounds of one invocation so that both see the same
// machine state. Figures: wake-up latency p50/p99/p99.9/max, compute time,
// overruns, and the ratio ours/cyclictest of each latency figure.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "cyclictest.hpp"
#include "option_checks.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/control/realtime_executor.hpp"

namespace tissueq::cli {

namespace {

struct LoopOptions {
  double hz = 1000;
  double seconds = 10;
  int priority = 80;
  int cpu = -1;
  int rounds = 5;
  int load = 1;
  bool no_mlock = false;
  bool require_rt = false;
  std::string json;
};

// A fixed, representative load: the learner's decision (Q for 25 actions over
// 17 features, an argmax, one TD step) `reps` times per cycle.
class LoadTask final : public rt::CycleTask {
 public:
  explicit LoadTask(int reps) : reps_(reps) {
    for (int a = 0; a < 25; ++a)
      for (int i = 0; i < 17; ++i) f_(a, i) = std::sin(0.1 * (a * 17 + i));
    w_.setConstant(0.01);
  }
  rt::CycleOutcome cycle(const rt::CycleContext& ctx) noexcept override {
    for (int r = 0; r < reps_; ++r) {
      const Eigen::Matrix<double, 25, 1> q = f_ * w_;
      Eigen::Index best = 0;
      q.maxCoeff(&best);
      const double td = 0.1 + 0.9 * q(best) - q((best + static_cast<Eigen::Index>(ctx.index)) % 25);
      w_ += (1e-6 * td) * f_.row(best).transpose();
    }
    sink_ = w_.sum();
    return rt::CycleOutcome::kContinue;
  }
  double sink() const { return sink_; }

 private:
  int reps_;
  Eigen::Matrix<double, 25, 17> f_;
  Eigen::Matrix<double, 17, 1> w_;
  volatile double sink_ = 0;
};

nlohmann::json latency_json(double p50, double p99, double p999, double max) {
  return {{"p50", p50}, {"p99", p99}, {"p99_9", p999}, {"max", max}};
}

double us(std::int64_t ns) {
  return static_cast<double>(ns) / 1000.0;
}

// Both loops' figures over every round.
struct LoopTotals {
  rt::LatencyHistogram wake;
  rt::LatencyHistogram compute;
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped = 0;
  control::RealtimeGrants grants;
  CyclictestResult ctr;
};

// Alternating rounds: our executor, then cyclictest, `o.rounds` times, so both
// see the same machine.
std::unique_ptr<LoopTotals> run_rounds(const LoopOptions& o, const control::RealtimeConfig& cfg,
                                       const CyclictestOptions& ct) {
  auto t = std::make_unique<LoopTotals>();
  apps::ProgressBar bar("bench loop", static_cast<std::uint64_t>(2 * o.rounds));
  for (int r = 0; r < o.rounds; ++r) {
    LoadTask task(o.load);
    control::RealtimeExecutor ex(cfg);
    auto res = std::make_unique<control::RealtimeResult>();
    const rt::Status st = ex.run(task, *res);
    t->grants = res->grants;
    if (!st.is_ok()) {
      char buf[512];
      throw std::runtime_error(std::string("realtime executor: ") + rt::to_string(st.reason) +
                               ": " + control::describe_grants(cfg, t->grants, buf, sizeof(buf)));
    }
    if (r == 0 && !t->grants.all_requested_granted(cfg)) {
      char buf[512];
      std::fprintf(stderr, "tissueq: warning: %s\n",
                   control::describe_grants(cfg, t->grants, buf, sizeof(buf)));
    }
    t->wake.merge(res->stats.wakeup);
    t->compute.merge(res->stats.compute);
    t->cycles += res->stats.cycles;
    t->overruns += res->stats.overruns;
    t->skipped += res->stats.skipped_periods;
    bar.update(static_cast<std::uint64_t>(2 * r + 1), "ours");
    t->ctr.merge(run_cyclictest(ct));
    bar.update(static_cast<std::uint64_t>(2 * r + 2), "cyclictest");
  }
  bar.finish();
  return t;
}

nlohmann::json loop_json(const LoopOptions& o, const control::RealtimeConfig& cfg,
                         const LoopTotals& t) {
  const double o50 = us(t.wake.quantile(0.5)), o99 = us(t.wake.quantile(0.99)),
               o999 = us(t.wake.quantile(0.999)), omax = us(t.wake.max());
  const CyclictestResult& ctr = t.ctr;
  const double c50 = ctr.quantile_us(0.5), c99 = ctr.quantile_us(0.99),
               c999 = ctr.quantile_us(0.999), cmax = ctr.max_us;
  auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  char grant_line[512];
  return {
      {"bench", "loop"},
      {"hz", o.hz},
      {"seconds_each", o.seconds},
      {"rounds", o.rounds},
      {"priority", o.priority},
      {"cpu", o.cpu},
      {"load_reps", o.load},
      {"grants", control::describe_grants(cfg, t.grants, grant_line, sizeof(grant_line))},
      {"cpu_dma_latency_held", t.grants.dma_latency_held},
      {"ours",
       {{"cycles", t.cycles},
        {"wakeup_latency_us", latency_json(o50, o99, o999, omax)},
        {"compute_us", latency_json(us(t.compute.quantile(0.5)), us(t.compute.quantile(0.99)),
                                    us(t.compute.quantile(0.999)), us(t.compute.max()))},
        {"overruns", t.overruns},
        {"skipped_periods", t.skipped}}},
      {"cyclictest",
       {{"samples", ctr.total},
        {"latency_us", latency_json(c50, c99, c999, cmax)},
        {"histogram_overflows", ctr.overflows},
        {"command", ctr.command}}},
      {"ratio_ours_over_cyclictest",
       latency_json(ratio(o50, c50), ratio(o99, c99), ratio(o999, c999), ratio(omax, cmax))},
  };
}

int run_loop(const LoopOptions& o) {
  // --hz, --seconds, --rounds, --priority, --load: checked by their options.
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / o.hz));
  const double round_s = o.seconds / o.rounds;
  control::RealtimeConfig cfg;
  cfg.period_ns = period_ns;
  cfg.priority = o.priority;
  cfg.cpu = o.cpu;
  cfg.lock_memory = !o.no_mlock;
  cfg.require_realtime = o.require_rt;
  cfg.max_cycles = static_cast<std::uint64_t>(std::llround(round_s * o.hz));

  CyclictestOptions ct;
  ct.interval_us = static_cast<int>(period_ns / 1000);
  ct.priority = o.priority;
  ct.cpu = o.cpu;
  ct.mlock = !o.no_mlock;
  ct.seconds = round_s;

  const std::unique_ptr<LoopTotals> totals = run_rounds(o, cfg, ct);
  const std::string text = loop_json(o, cfg, *totals).dump(2) + "\n";
  std::cout << text;
  if (!o.json.empty()) apps::write_file_atomic(o.json, text);
  return 0;
}

}  // namespace

void register_bench_loop(CLI::App& bench, Registry& reg) {
  auto o = std::make_shared<LoopOptions>();
  CLI::App* sub = bench.add_subcommand("loop", "Realtime executor timing beside cyclictest's");
  // Checked before anything runs (a NaN rate once reached the executor).
  sub->add_option("--hz", o->hz, "servo rate")->check(number_in(0, 20000))->capture_default_str();
  sub->add_option("--seconds", o->seconds, "measuring time of each side")
      ->check(number_in(0, 3600))
      ->capture_default_str();
  sub->add_option("--priority", o->priority, "SCHED_FIFO priority (0: SCHED_OTHER)")
      ->check(integer_in(0, 99))
      ->capture_default_str();
  sub->add_option("--cpu", o->cpu, "pin both loops to this CPU (-1: no pinning)")
      ->check(integer_in(-1, 1023))
      ->capture_default_str();
  sub->add_option("--rounds", o->rounds, "alternate ours and cyclictest this many times")
      ->check(integer_in(1, 100))
      ->capture_default_str();
  sub->add_option("--load", o->load, "learner decisions computed per cycle")
      ->check(integer_in(0, 1000))
      ->capture_default_str();
  sub->add_flag("--no-mlock", o->no_mlock, "do not lock memory");
  sub->add_flag("--require-rt", o->require_rt,
                "fail if SCHED_FIFO, pinning or mlockall is refused");
  sub->add_option("--json", o->json, "also write the figures to this file");
  reg.add(sub, [o] { return run_loop(*o); });
}

}  // namespace tissueq::cli
