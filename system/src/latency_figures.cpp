#include "tissueq/system/latency_figures.hpp"

#include <algorithm>

namespace tissueq::system {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double div_or_zero(double a, double b) noexcept {
  return b > 0 ? a / b : 0.0;
}

}  // namespace

LatencyFigures figures_of(const rt::LatencyHistogram& h) noexcept {
  auto us = [](std::int64_t ns) { return static_cast<double>(ns) / 1000.0; };
  return {us(h.quantile(0.5)), us(h.quantile(0.99)), us(h.quantile(0.999)), us(h.max())};
}

LatencyFigures median_of(const std::vector<LatencyFigures>& rounds) {
  std::vector<double> a, b, c, d;
  for (const LatencyFigures& f : rounds) {
    a.push_back(f.p50_us);
    b.push_back(f.p99_us);
    c.push_back(f.p99_9_us);
    d.push_back(f.max_us);
  }
  return {median(a), median(b), median(c), median(d)};
}

LatencyFigures ratio(const LatencyFigures& a, const LatencyFigures& b) noexcept {
  return {div_or_zero(a.p50_us, b.p50_us), div_or_zero(a.p99_us, b.p99_us),
          div_or_zero(a.p99_9_us, b.p99_9_us), div_or_zero(a.max_us, b.max_us)};
}

}  // namespace tissueq::system
