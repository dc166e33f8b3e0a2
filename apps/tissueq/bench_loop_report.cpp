// `tissueq bench loop`'s JSON: the figures of both loops, their ratios, the
// background's throughput, and the slowest-cycle trace.
#include <algorithm>
#include <fstream>

#include "bench_loop.hpp"

namespace tissueq::cli {

namespace {

nlohmann::json latency_json(const system::LatencyFigures& f) {
  return {{"p50", f.p50_us}, {"p99", f.p99_us}, {"p99_9", f.p99_9_us}, {"max", f.max_us}};
}

nlohmann::json rounds_json(const std::vector<system::LatencyFigures>& rounds) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& f : rounds) a.push_back(latency_json(f));
  return a;
}

nlohmann::json throughput_json(const system::BackgroundThroughput& t) {
  return {{"seconds", t.seconds},
          {"frames", t.frames},
          {"frames_per_s", t.frames_per_s},
          {"tracker_errors", t.tracker_errors},
          {"plant_steps", t.plant_steps},
          {"plant_real_time_factor", t.plant_real_time_factor},
          {"plant_max_lag_ms", t.plant_max_lag_ms},
          {"log_frames_written", t.log_written},
          {"log_frames_dropped", t.log_dropped}};
}

nlohmann::json usage_json(const rt::ThreadUsage& u) {
  return {{"minor_faults", u.minor_faults},
          {"major_faults", u.major_faults},
          {"voluntary_switches", u.voluntary_switches},
          {"involuntary_switches", u.involuntary_switches}};
}

double us(std::int64_t ns) {
  return static_cast<double>(ns) / 1000.0;
}

}  // namespace

std::string loadavg() {
  std::ifstream in("/proc/loadavg");
  std::string line;
  std::getline(in, line);
  return line;
}

system::LatencyFigures figures_of(const CyclictestResult& r) {
  return {r.quantile_us(0.5), r.quantile_us(0.99), r.quantile_us(0.999), r.max_us};
}

nlohmann::json loop_json(const LoopOptions& o, const control::RealtimeConfig& cfg,
                         const LoopTotals& t) {
  const system::LatencyFigures ours = system::figures_of(t.wake);
  const system::LatencyFigures ct = figures_of(t.ctr);
  const system::LatencyFigures ours_med = system::median_of(t.ours_rounds);
  const system::LatencyFigures ct_med = system::median_of(t.ct_rounds);
  char grant_line[512];
  return {
      {"bench", "loop"},
      {"hz", o.hz},
      {"seconds_each", o.seconds},
      {"rounds", o.rounds},
      {"priority", o.priority},
      {"cpu", o.cpu},
      {"load_reps", o.load},
      {"phase_us", static_cast<double>(cfg.phase()) / 1000.0},
      {"background", o.background},
      {"background_cpus", o.background_cpus},
      {"loadavg_before", t.load_before},
      {"loadavg_after", t.load_after},
      {"grants", control::describe_grants(cfg, t.grants, grant_line, sizeof(grant_line))},
      {"cpu_dma_latency_held", t.grants.dma_latency_held},
      {"traced", o.trace > 0},
      {"ours",
       {{"cycles", t.cycles},
        {"wakeup_latency_us", latency_json(ours)},
        {"wakeup_latency_us_median_of_rounds", latency_json(ours_med)},
        {"wakeup_latency_us_rounds", rounds_json(t.ours_rounds)},
        {"compute_us", latency_json(system::figures_of(t.compute))},
        {"overruns", t.overruns},
        {"overruns_rounds", t.overruns_rounds},
        {"skipped_periods", t.skipped}}},
      {"cyclictest",
       {{"samples", t.ctr.total},
        {"latency_us", latency_json(ct)},
        {"latency_us_median_of_rounds", latency_json(ct_med)},
        {"latency_us_rounds", rounds_json(t.ct_rounds)},
        {"histogram_overflows", t.ctr.overflows},
        {"late_by_a_period", t.ctr.at_least_us(static_cast<int>(cfg.period_ns / 1000))},
        {"late_by_a_period_rounds", t.ct_late_rounds},
        {"command", t.ctr.command}}},
      {"ratio_ours_over_cyclictest", latency_json(system::ratio(ours, ct))},
      {"ratio_ours_over_cyclictest_median_of_rounds",
       latency_json(system::ratio(ours_med, ct_med))},
      {"background_throughput", throughput_json(t.throughput)},
  };
}

nlohmann::json trace_json(const rt::CycleTrace& trace, const system::ThreadSampler& sampler,
                          std::int64_t period_ns) {
  nlohmann::json cycles = nlohmann::json::array();
  for (const system::SlowCycle& s : sampler.attribute(trace, period_ns)) {
    const rt::CycleTraceRecord& c = s.cycle;
    cycles.push_back({{"index", c.index},
                      {"start_ns", c.start_ns},
                      {"lateness_us", us(c.lateness_ns())},
                      {"wakeup_us", us(c.wakeup_ns())},
                      {"usage_read_us", us(c.usage_ns)},
                      {"compute_us", us(c.compute_ns())},
                      {"sleep", usage_json(c.sleep)},
                      {"work", usage_json(c.work)},
                      {"samples", s.samples},
                      {"max_machine_runnable", s.max_machine_runnable},
                      {"runnable_threads", s.runnable}});
  }
  return {{"cycles_offered", trace.offered()},
          {"kept", trace.size()},
          {"sampler",
           {{"samples", sampler.taken()}, {"mean_sample_us", sampler.mean_sample_ns() / 1000.0}}},
          {"slowest", cycles}};
}

}  // namespace tissueq::cli
