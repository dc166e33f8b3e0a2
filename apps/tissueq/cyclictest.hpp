#pragma once
// Runs rt-tests' cyclictest (an independent, standard measuring stick) with
// one thread and parses its latency histogram, so that `tissueq bench loop`
// can put its own figures beside cyclictest's from the same run.
#include <cstdint>
#include <string>
#include <vector>

namespace tissueq::cli {

struct CyclictestOptions {
  int interval_us = 1000;
  int priority = 80;
  int cpu = -1;
  bool mlock = true;
  double seconds = 10.0;
  int histogram_us = 20000;  // bins of 1 us up to this; beyond counts as overflow
};

struct CyclictestResult {
  std::vector<std::uint64_t> bins;  // bins[i]: samples with latency in [i, i+1) us
  std::uint64_t overflows = 0;      // samples >= histogram_us
  std::uint64_t total = 0;
  double max_us = 0;    // cyclictest's own "Max Latencies"
  std::string command;  // the command line run, for the report

  void merge(const CyclictestResult& o);
  // The q-quantile in microseconds (bin midpoint; overflows count as max_us).
  double quantile_us(double q) const;
  // Samples with a latency of at least `us` microseconds (overflows included):
  // at `us` = the interval, the wake-ups that came a whole period late, which
  // for our executor are overruns.
  std::uint64_t at_least_us(int us) const;
};

// Throws std::runtime_error with a clear line if cyclictest is missing or fails.
CyclictestResult run_cyclictest(const CyclictestOptions& opt);

}  // namespace tissueq::cli
