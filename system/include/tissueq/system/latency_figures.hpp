#pragma once
// The figures `tissueq bench loop` reports of a latency distribution (p50,
// p99, p99.9, max in microseconds), of one round or merged over rounds, the
// field-wise median over alternating rounds and the ratio ours / reference.
// Not real-time (pure functions over finished histograms and small vectors).
#include <vector>

#include "tissueq/rt/latency_histogram.hpp"

namespace tissueq::system {

struct LatencyFigures {
  double p50_us = 0;
  double p99_us = 0;
  double p99_9_us = 0;
  double max_us = 0;
};

// From a histogram of nanoseconds (all zero when it is empty).
LatencyFigures figures_of(const rt::LatencyHistogram& h) noexcept;
// Each field's median over `rounds` (the mean of the two middle values for an
// even count); all zero when empty.
LatencyFigures median_of(const std::vector<LatencyFigures>& rounds);
// a / b field by field; a field whose b is not > 0 is 0 (no ratio).
LatencyFigures ratio(const LatencyFigures& a, const LatencyFigures& b) noexcept;

}  // namespace tissueq::system
