// `tissueq bench loop`: the realtime executor's timing beside cyclictest's,
// measured in alternating rounds of one invocation so that both see the same
// machine state, optionally under the background of a `tissueq run` (the
// plant, renderer + tracker and log writer: system/background.hpp) running
// through every round of both. Figures: wake-up latency p50/p99/p99.9/max,
// merged and median of the rounds, compute time, overruns, the ratio
// ours/cyclictest of each latency figure and the background's throughput.
// --trace N: the N slowest of our cycles with what else ran (--trace-out).
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "bench_loop.hpp"
#include "commands.hpp"
#include "option_checks.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/system/run_config.hpp"

namespace tissueq::cli {

namespace {

// A fixed, representative load: the learner's decision (Q for 25 actions over
// 17 features, an argmax, one TD step) `reps` times per cycle, then the
// cycle's exchanges with the background (none without one).
class LoadTask final : public rt::CycleTask {
 public:
  LoadTask(int reps, system::Background& bg) : reps_(reps), bg_(bg) {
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
    bg_.cycle_io(ctx.now_ns);
    return rt::CycleOutcome::kContinue;
  }

 private:
  int reps_;
  system::Background& bg_;
  Eigen::Matrix<double, 25, 17> f_;
  Eigen::Matrix<double, 17, 1> w_;
  volatile double sink_ = 0;
};

void run_ours(const LoopOptions& o, const control::RealtimeConfig& cfg, system::Background& bg,
              LoopTotals& t) {
  LoadTask task(o.load, bg);
  control::RealtimeExecutor ex(cfg);
  auto res = std::make_unique<control::RealtimeResult>();
  const rt::Status st = ex.run(task, *res);
  const bool first = t.ours_rounds.empty();
  t.grants = res->grants;
  if (!st.is_ok()) {
    char buf[512];
    throw std::runtime_error(std::string("realtime executor: ") + rt::to_string(st.reason) + ": " +
                             control::describe_grants(cfg, t.grants, buf, sizeof(buf)));
  }
  if (first && !t.grants.all_requested_granted(cfg)) {
    char buf[512];
    std::fprintf(stderr, "tissueq: warning: %s\n",
                 control::describe_grants(cfg, t.grants, buf, sizeof(buf)));
  }
  t.wake.merge(res->stats.wakeup);
  t.compute.merge(res->stats.compute);
  t.cycles += res->stats.cycles;
  t.overruns += res->stats.overruns;
  t.skipped += res->stats.skipped_periods;
  t.ours_rounds.push_back(system::figures_of(res->stats.wakeup));
  t.overruns_rounds.push_back(res->stats.overruns);
}

// Alternating rounds: our executor, then cyclictest, `o.rounds` times, so both
// see the same machine (and the same background, running throughout).
std::unique_ptr<LoopTotals> run_rounds(const LoopOptions& o, const control::RealtimeConfig& cfg,
                                       const CyclictestOptions& ct, system::Background& bg) {
  auto t = std::make_unique<LoopTotals>();
  apps::ProgressBar bar("bench loop", static_cast<std::uint64_t>(2 * o.rounds));
  t->load_before = loadavg();
  for (int r = 0; r < o.rounds; ++r) {
    run_ours(o, cfg, bg, *t);
    bar.update(static_cast<std::uint64_t>(2 * r + 1), "ours");
    const CyclictestResult one = run_cyclictest(ct);
    t->ct_rounds.push_back(figures_of(one));
    t->ct_late_rounds.push_back(one.at_least_us(ct.interval_us));
    t->ctr.merge(one);
    bar.update(static_cast<std::uint64_t>(2 * r + 2), "cyclictest");
  }
  t->load_after = loadavg();
  bar.finish();
  return t;
}

std::unique_ptr<system::Background> make_background(const LoopOptions& o) {
  system::BackgroundOptions bo;
  bo.kind = *system::background_from_string(o.background);  // checked by the option
  bo.cpus = o.background_cpus;
  if (bo.kind == system::BackgroundKind::kNone)
    return std::make_unique<system::Background>(system::RunConfig{}, bo);
  return std::make_unique<system::Background>(system::load_run_config(o.config), bo);
}

int run_loop(const LoopOptions& o) {
  // --hz, --seconds, --rounds, --priority, --load, --background: checked by their options.
  if (!o.trace_out.empty() && o.trace == 0) throw UsageError("--trace-out: needs --trace N");
  if (o.trace > 0 && o.trace_out.empty()) throw UsageError("--trace: needs --trace-out FILE");
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / o.hz));
  const double round_s = o.seconds / o.rounds;
  control::RealtimeConfig cfg;
  cfg.period_ns = period_ns;
  cfg.priority = o.priority;
  cfg.cpu = o.cpu;
  cfg.lock_memory = !o.no_mlock;
  cfg.require_realtime = o.require_rt;
  cfg.max_cycles = static_cast<std::uint64_t>(std::llround(round_s * o.hz));
  if (o.phase_us >= 0) cfg.phase_ns = static_cast<std::int64_t>(std::llround(o.phase_us * 1000));
  if (cfg.phase_ns >= period_ns) throw UsageError("--phase-us: must be below the period");
  auto trace = std::make_unique<rt::CycleTrace>(o.trace);
  if (o.trace > 0) cfg.trace = trace.get();

  CyclictestOptions ct;
  ct.interval_us = static_cast<int>(period_ns / 1000);
  ct.priority = o.priority;
  ct.cpu = o.cpu;
  ct.mlock = !o.no_mlock;
  ct.seconds = round_s;

  const std::unique_ptr<system::Background> bg = make_background(o);
  system::ThreadSampler sampler(2'000'000);  // every 2 ms: one sample costs 0.1-0.4 ms
  bg->start();
  if (o.trace > 0) sampler.start();
  const std::unique_ptr<LoopTotals> totals = run_rounds(o, cfg, ct, *bg);
  sampler.stop();
  bg->stop();
  totals->throughput = bg->throughput();
  const std::string text = loop_json(o, cfg, *totals).dump(2) + "\n";
  std::cout << text;
  if (!o.json.empty()) apps::write_file_atomic(o.json, text);
  if (o.trace > 0)
    apps::write_file_atomic(o.trace_out, trace_json(*trace, sampler, period_ns).dump(2) + "\n");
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
  sub->add_option("--background", o->background,
                  "run this much of `tissueq run` meanwhile: none, sim (plant), vision "
                  "(render + track), all (both + log writer)")
      ->check(CLI::IsMember({"none", "sim", "vision", "all"}))
      ->capture_default_str();
  sub->add_option("--config", o->config, "the run configuration (arm sim, camera sim)")
      ->capture_default_str();
  sub->add_option("--background-cpus", o->background_cpus,
                  "CPUs the background's threads run on (default: any)")
      ->check(integer_in(0, 1023))
      ->delimiter(',');
  sub->add_option("--trace", o->trace, "keep the N slowest of our cycles (0: no trace)")
      ->check(integer_in(0, rt::CycleTrace::kMaxKept));
  sub->add_option("--phase-us", o->phase_us,
                  "our period starts this far after the clock's multiples of the period "
                  "(-1: the default, half a period but at most 500 us)")
      ->check(number_in(-1, 1e6, false))
      ->capture_default_str();
  sub->add_option("--trace-out", o->trace_out, "write the slowest cycles' trace here (JSON)");
  reg.add(sub, [o] { return run_loop(*o); });
}

}  // namespace tissueq::cli
