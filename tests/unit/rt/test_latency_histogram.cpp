#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "tissueq/rt/latency_histogram.hpp"

namespace rt = tissueq::rt;
using tissueq::rt::LatencyHistogram;

TEST(LatencyHistogram, SmallValuesAreExact) {
  for (int v = 0; v < 128; ++v)
    EXPECT_EQ(LatencyHistogram::bin_upper(LatencyHistogram::bin_of(v)), v);
}

TEST(LatencyHistogram, BinsAreMonotoneAndWithinOneAndAHalfPercent) {
  int last_bin = -1;
  for (std::int64_t v = 1; v < (std::int64_t{1} << 40); v = v * 9 / 8 + 1) {
    const int b = LatencyHistogram::bin_of(v);
    EXPECT_GE(b, last_bin);
    last_bin = b;
    const std::int64_t up = LatencyHistogram::bin_upper(b);
    EXPECT_GE(up, v);
    EXPECT_LE(static_cast<double>(up - v), static_cast<double>(v) / 64.0 + 1.0) << v;
  }
}

TEST(LatencyHistogram, QuantilesMatchSortedSamples) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(10.0, 1.0);  // ~22 us median, long tail
  std::vector<std::int64_t> xs;
  LatencyHistogram h;
  for (int i = 0; i < 20000; ++i) {
    const auto v = static_cast<std::int64_t>(dist(rng));
    xs.push_back(v);
    h.record(v);
  }
  std::sort(xs.begin(), xs.end());
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * xs.size())) - 1;
    const double truth = static_cast<double>(xs[rank]);
    const double got = static_cast<double>(h.quantile(q));
    EXPECT_GE(got, truth) << q;
    EXPECT_LE(got, truth * (1.0 + 1.0 / 64) + 1) << q;
  }
  EXPECT_EQ(h.max(), xs.back());
  EXPECT_EQ(h.min(), xs.front());
  EXPECT_EQ(h.count(), xs.size());
  EXPECT_EQ(h.quantile(1.0), xs.back());
}

TEST(LatencyHistogram, EmptyAndMerge) {
  LatencyHistogram a;
  LatencyHistogram b;
  EXPECT_EQ(a.quantile(0.5), 0);
  EXPECT_EQ(a.max(), 0);
  a.record(100);
  b.record(300);
  b.record(-5);  // clock step backwards: recorded as 0
  a.merge(b);
  EXPECT_EQ(a.count(), 3u);
  EXPECT_EQ(a.min(), 0);
  EXPECT_EQ(a.max(), 300);
  a.reset();
  EXPECT_EQ(a.count(), 0u);
}

TEST(LatencyHistogram, HugeValuesLandInTheLastBin) {
  LatencyHistogram h;
  h.record(INT64_MAX / 2);
  EXPECT_EQ(h.count(), 1u);
  EXPECT_EQ(h.quantile(0.5), INT64_MAX / 2);  // clamped to the exact max
}
