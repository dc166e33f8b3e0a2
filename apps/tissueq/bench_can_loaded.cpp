// `tissueq bench can --in-process --background none|sim|vision|all`: the CAN
// cycle of a run (the pure CanMaster against four in-process drives: this
// kernel has no vcan) as a CycleTask on the realtime executor at the servo
// period, SCHED_FIFO, under the background of a sim run (system/background.hpp),
// in rounds alternating with cyclictest at the same period and priority.
// Measured: the executor's wake-up latency beside cyclictest's; the SYNC
// period as the in-process bus sees it (CLOCK_MONOTONIC right after
// write_cycle() put the SYNC out, where the socket write would be: |interval -
// period|); the master's own time per cycle (on_frame + read_cycle +
// write_cycle, wall clock); the background's throughput.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "bench_can_loaded.hpp"
#include "bench_loop.hpp"
#include "in_process_bus.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/firmware_if/codec.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/system/run_config.hpp"

namespace tissueq::cli {

namespace {

class InProcessCanTask final : public rt::CycleTask {
 public:
  InProcessCanTask(std::uint32_t period_us, std::uint64_t cycles, system::Background& bg)
      : period_us_(period_us), cycles_(cycles), bg_(bg) {
    cfg_.period_us = period_us;
    start_in_process(bus_, m_, cfg_);
  }
  rt::CycleOutcome cycle(const rt::CycleContext& ctx) noexcept override {
    if (ctx.index > 0) bus_.tick(period_us_);
    const std::int64_t t0 = rt::MonotonicClock::read_ns();
    for (const fi::CanFrame& f : bus_.rx) m_.on_frame(f, bus_.now_us);
    fi::Outbox tx;
    const rt::Status r = m_.read_cycle(bus_.now_us, st_, tx);
    if (ctx.index == 0) cmd_.position_m = st_.position_m;  // hold where the axes are
    fi::Outbox out;
    const rt::Status w = m_.write_cycle(cmd_, out);
    const std::int64_t t1 = rt::MonotonicClock::read_ns();
    master.record(t1 - t0);
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (out[i].id != fi::cob::kSync) continue;
      if (last_sync_ != 0) sync_jitter.record(std::llabs(t1 - last_sync_ - ctx.period_ns));
      last_sync_ = t1;
    }
    if (!r || !w) ++failed_cycles;
    bus_.rx.clear();
    bus_.send(tx);
    bus_.send(out);
    bg_.cycle_io(ctx.now_ns);
    return ctx.index + 1 >= cycles_ ? rt::CycleOutcome::kFinished : rt::CycleOutcome::kContinue;
  }

  rt::LatencyHistogram master;       // the master's calls, ns
  rt::LatencyHistogram sync_jitter;  // |SYNC interval - period|, ns
  std::uint64_t failed_cycles = 0;   // read_cycle or write_cycle not ok

 private:
  std::uint32_t period_us_;
  std::uint64_t cycles_;
  system::Background& bg_;
  hal_can::CanArmConfig cfg_;
  InProcessBus bus_;
  hal_can::CanMaster m_;
  hal::ArmState st_;
  hal::ArmCommand cmd_;
  std::int64_t last_sync_ = 0;
};

nlohmann::json figures_json(const system::LatencyFigures& f) {
  return {{"p50", f.p50_us}, {"p99", f.p99_us}, {"p99_9", f.p99_9_us}, {"max", f.max_us}};
}

}  // namespace

int run_can_loaded(const CanLoadedOptions& o) {
  system::BackgroundOptions bo;
  bo.kind = *system::background_from_string(o.background);  // checked by the option
  auto bg = bo.kind == system::BackgroundKind::kNone
                ? std::make_unique<system::Background>(system::RunConfig{}, bo)
                : std::make_unique<system::Background>(system::load_run_config(o.config), bo);
  control::RealtimeConfig cfg;
  cfg.period_ns = std::int64_t{o.period_us} * 1000;
  cfg.priority = o.priority;
  CyclictestOptions ct;
  ct.interval_us = o.period_us;
  ct.priority = o.priority;
  ct.seconds = static_cast<double>(o.cycles) * o.period_us * 1e-6;
  rt::LatencyHistogram wake, master, jitter;
  std::vector<system::LatencyFigures> ours_rounds, ct_rounds, jitter_rounds;
  CyclictestResult ctr;
  std::uint64_t overruns = 0, failed = 0;
  control::RealtimeGrants grants;
  const std::string load_before = loadavg();
  bg->start();
  for (int r = 0; r < o.rounds; ++r) {
    auto task = std::make_unique<InProcessCanTask>(static_cast<std::uint32_t>(o.period_us),
                                                   static_cast<std::uint64_t>(o.cycles), *bg);
    control::RealtimeExecutor ex(cfg);
    auto res = std::make_unique<control::RealtimeResult>();
    if (!ex.run(*task, *res).is_ok()) throw std::runtime_error("bench can: the executor failed");
    grants = res->grants;
    wake.merge(res->stats.wakeup);
    master.merge(task->master);
    jitter.merge(task->sync_jitter);
    overruns += res->stats.overruns;
    failed += task->failed_cycles;
    ours_rounds.push_back(system::figures_of(res->stats.wakeup));
    jitter_rounds.push_back(system::figures_of(task->sync_jitter));
    const CyclictestResult one = run_cyclictest(ct);
    ct_rounds.push_back(figures_of(one));
    ctr.merge(one);
  }
  bg->stop();
  const system::BackgroundThroughput t = bg->throughput();
  const system::LatencyFigures om = system::median_of(ours_rounds),
                               cm = system::median_of(ct_rounds);
  char grant_line[512];
  const nlohmann::json j = {
      {"bench", "can"},
      {"mode", "in_process_loaded"},
      {"background", o.background},
      {"period_us", o.period_us},
      {"cycles_each", o.cycles},
      {"rounds", o.rounds},
      {"loadavg_before", load_before},
      {"loadavg_after", loadavg()},
      {"grants", control::describe_grants(cfg, grants, grant_line, sizeof grant_line)},
      {"wakeup_latency_us_median_of_rounds", figures_json(om)},
      {"wakeup_latency_us", figures_json(system::figures_of(wake))},
      {"sync_period_jitter_us_median_of_rounds", figures_json(system::median_of(jitter_rounds))},
      {"sync_period_jitter_us", figures_json(system::figures_of(jitter))},
      {"master_cycle_us", figures_json(system::figures_of(master))},
      {"overruns", overruns},
      {"failed_cycles", failed},
      {"cyclictest_latency_us_median_of_rounds", figures_json(cm)},
      {"cyclictest_latency_us", figures_json(figures_of(ctr))},
      {"cyclictest_late_by_a_period", ctr.at_least_us(o.period_us)},
      {"ratio_wakeup_over_cyclictest_median_of_rounds", figures_json(system::ratio(om, cm))},
      {"background_throughput",
       {{"frames_per_s", t.frames_per_s},
        {"plant_real_time_factor", t.plant_real_time_factor},
        {"plant_max_lag_ms", t.plant_max_lag_ms},
        {"log_frames_dropped", t.log_dropped}}},
  };
  const std::string text = j.dump(2) + "\n";
  std::cout << text;
  if (!o.json.empty()) apps::write_file_atomic(o.json, text);
  return 0;
}

}  // namespace tissueq::cli
