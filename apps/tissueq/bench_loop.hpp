#pragma once
// `tissueq bench loop` (bench_loop.cpp): the options and what the rounds
// measured, shared with its JSON report (bench_loop_report.cpp).
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cyclictest.hpp"
#include "tissueq/control/realtime_executor.hpp"
#include "tissueq/rt/cycle_trace.hpp"
#include "tissueq/system/background.hpp"
#include "tissueq/system/latency_figures.hpp"
#include "tissueq/system/thread_sampler.hpp"

namespace tissueq::cli {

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
  std::string background = "none";
  std::string config = "configs/sim-c1.yaml";
  std::vector<int> background_cpus;
  int trace = 0;
  double phase_us = -1;  // -1: the executor's default (RealtimeConfig::phase())
  std::string trace_out;
};

// Both loops' figures over every round, and each round's.
struct LoopTotals {
  rt::LatencyHistogram wake;
  rt::LatencyHistogram compute;
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped = 0;
  control::RealtimeGrants grants;
  CyclictestResult ctr;
  std::vector<system::LatencyFigures> ours_rounds, ct_rounds;
  std::vector<std::uint64_t> overruns_rounds;
  // cyclictest's wake-ups at least one period late, each round: what our
  // overruns are for it (docs/timing.md "Overruns").
  std::vector<std::uint64_t> ct_late_rounds;
  system::BackgroundThroughput throughput;
  std::string load_before, load_after;  // /proc/loadavg
};

system::LatencyFigures figures_of(const CyclictestResult& r);
// /proc/loadavg's line (the load around a measurement, for its report).
std::string loadavg();
nlohmann::json loop_json(const LoopOptions& o, const control::RealtimeConfig& cfg,
                         const LoopTotals& t);
// The slowest cycles with what was runnable while each was due.
nlohmann::json trace_json(const rt::CycleTrace& trace, const system::ThreadSampler& sampler,
                          std::int64_t period_ns);

}  // namespace tissueq::cli
