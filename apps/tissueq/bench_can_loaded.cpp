// `tissueq bench can --background none|sim|vision|all`: the rounds shared by
// both loaded modes (run_loaded_rounds) and the --in-process cycle: the pure
// CanMaster against four in-process drives as a CycleTask on the realtime
// executor at the servo period, SCHED_FIFO, under the background of a sim run
// (system/background.hpp), in rounds alternating with cyclictest at the same
// period and priority. Measured: the executor's wake-up latency beside
// cyclictest's; the SYNC period as the cycle sees it (--in-process:
// CLOCK_MONOTONIC right after write_cycle() put the SYNC out, where the socket
// write would be; the socket mode: bench_can_socket_loaded.cpp), as |interval
// - period|; the cycle's own time (wall clock); the background's throughput.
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

class InProcessCanTask final : public LoadedCanTask {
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

std::unique_ptr<system::Background> make_background(const CanLoadedOptions& o) {
  system::BackgroundOptions bo;
  bo.kind = *system::background_from_string(o.background);  // checked by the option
  return bo.kind == system::BackgroundKind::kNone
             ? std::make_unique<system::Background>(system::RunConfig{}, bo)
             : std::make_unique<system::Background>(system::load_run_config(o.config), bo);
}

void emit_report(const CanLoadedOptions& o, const nlohmann::json& j) {
  const std::string text = j.dump(2) + "\n";
  std::cout << text;
  if (!o.json.empty()) apps::write_file_atomic(o.json, text);
}

namespace {

// Every round's figures, merged and per round.
struct LoadedTotals {
  rt::LatencyHistogram wake, master, jitter;
  std::vector<system::LatencyFigures> ours_rounds, ct_rounds, jitter_rounds;
  CyclictestResult ctr;
  std::uint64_t overruns = 0, failed = 0;
  control::RealtimeGrants grants;
};

nlohmann::json loaded_json(const CanLoadedOptions& o, const control::RealtimeConfig& cfg,
                           const LoadedTotals& t, const system::BackgroundThroughput& bt) {
  const system::LatencyFigures om = system::median_of(t.ours_rounds),
                               cm = system::median_of(t.ct_rounds);
  char grant_line[512];
  return {
      {"grants", control::describe_grants(cfg, t.grants, grant_line, sizeof grant_line)},
      {"wakeup_latency_us_median_of_rounds", figures_json(om)},
      {"wakeup_latency_us", figures_json(system::figures_of(t.wake))},
      {"sync_period_jitter_us_median_of_rounds", figures_json(system::median_of(t.jitter_rounds))},
      {"sync_period_jitter_us", figures_json(system::figures_of(t.jitter))},
      {"overruns", t.overruns},
      {"failed_cycles", t.failed},
      {"cyclictest_latency_us_median_of_rounds", figures_json(cm)},
      {"cyclictest_latency_us", figures_json(figures_of(t.ctr))},
      {"cyclictest_late_by_a_period", t.ctr.at_least_us(o.period_us)},
      {"ratio_wakeup_over_cyclictest_median_of_rounds", figures_json(system::ratio(om, cm))},
      {"background_throughput",
       {{"frames_per_s", bt.frames_per_s},
        {"plant_real_time_factor", bt.plant_real_time_factor},
        {"plant_max_lag_ms", bt.plant_max_lag_ms},
        {"log_frames_dropped", bt.log_dropped}}},
  };
}

}  // namespace

nlohmann::json run_loaded_rounds(const CanLoadedOptions& o, system::Background& bg,
                                 const std::function<std::unique_ptr<LoadedCanTask>()>& make_task,
                                 const std::function<void(LoadedCanTask&)>& after_round,
                                 const char* mode, const char* cycle_key) {
  control::RealtimeConfig cfg;
  cfg.period_ns = std::int64_t{o.period_us} * 1000;
  cfg.priority = o.priority;
  CyclictestOptions ct;
  ct.interval_us = o.period_us;
  ct.priority = o.priority;
  ct.seconds = static_cast<double>(o.cycles) * o.period_us * 1e-6;
  LoadedTotals t;
  const std::string load_before = loadavg();
  bg.start();
  for (int r = 0; r < o.rounds; ++r) {
    std::unique_ptr<LoadedCanTask> task = make_task();
    control::RealtimeExecutor ex(cfg);
    auto res = std::make_unique<control::RealtimeResult>();
    if (!ex.run(*task, *res).is_ok()) throw std::runtime_error("bench can: the executor failed");
    after_round(*task);
    t.grants = res->grants;
    t.wake.merge(res->stats.wakeup);
    t.master.merge(task->master);
    t.jitter.merge(task->sync_jitter);
    t.overruns += res->stats.overruns;
    t.failed += task->failed_cycles;
    t.ours_rounds.push_back(system::figures_of(res->stats.wakeup));
    t.jitter_rounds.push_back(system::figures_of(task->sync_jitter));
    const CyclictestResult one = run_cyclictest(ct);
    t.ct_rounds.push_back(figures_of(one));
    t.ctr.merge(one);
  }
  bg.stop();
  nlohmann::json j = {{"bench", "can"},
                      {"mode", mode},
                      {"background", o.background},
                      {"period_us", o.period_us},
                      {"cycles_each", o.cycles},
                      {"rounds", o.rounds},
                      {"loadavg_before", load_before},
                      {"loadavg_after", loadavg()}};
  j.update(loaded_json(o, cfg, t, bg.throughput()));
  j[cycle_key] = figures_json(system::figures_of(t.master));
  return j;
}

int run_can_loaded(const CanLoadedOptions& o) {
  const auto bg = make_background(o);
  const nlohmann::json j = run_loaded_rounds(
      o, *bg,
      [&] {
        return std::make_unique<InProcessCanTask>(static_cast<std::uint32_t>(o.period_us),
                                                  static_cast<std::uint64_t>(o.cycles), *bg);
      },
      [](LoadedCanTask&) {}, "in_process_loaded", "master_cycle_us");
  emit_report(o, j);
  return 0;
}

}  // namespace tissueq::cli
