// CyclictestResult's figures from a histogram (apps/tissueq/cyclictest.hpp):
// the quantiles and the count of wake-ups a period late that `bench loop` and
// `bench can` put beside our overruns.
#include "cyclictest.hpp"

#include <gtest/gtest.h>

namespace tissueq::cli {
namespace {

// 1000 us bins; `late` samples at 999 us, `at` at 1000 us, `over` overflows.
CyclictestResult result_with(std::uint64_t early, std::uint64_t late, std::uint64_t at,
                             std::uint64_t over) {
  CyclictestResult r;
  r.bins.assign(2000, 0);
  r.bins[20] = early;
  r.bins[999] = late;
  r.bins[1000] = at;
  r.overflows = over;
  r.total = early + late + at + over;
  r.max_us = over ? 5000.0 : (at ? 1000.0 : 999.0);
  return r;
}

TEST(Cyclictest, AtLeastCountsTheBinAtTheThresholdAndTheOverflows) {
  const CyclictestResult r = result_with(990, 4, 3, 2);
  EXPECT_EQ(r.at_least_us(1000), 5u);  // 3 at 1000 us + 2 beyond the histogram
  EXPECT_EQ(r.at_least_us(999), 9u);
  EXPECT_EQ(r.at_least_us(1001), 2u);
  EXPECT_EQ(r.at_least_us(0), r.total);
  EXPECT_EQ(r.at_least_us(-5), r.total);
  EXPECT_EQ(r.at_least_us(5000), 2u);  // past the bins: the overflows only
}

TEST(Cyclictest, NothingLateWithoutLateSamples) {
  EXPECT_EQ(result_with(1000, 0, 0, 0).at_least_us(1000), 0u);
}

TEST(Cyclictest, QuantilesAreBinMidpointsClampedToTheMax) {
  const CyclictestResult r = result_with(990, 4, 3, 3);
  EXPECT_DOUBLE_EQ(r.quantile_us(0.5), 20.5);
  EXPECT_DOUBLE_EQ(r.quantile_us(0.994), 999.5);
  EXPECT_DOUBLE_EQ(r.quantile_us(1.0), 5000.0);  // an overflow: the max
  EXPECT_DOUBLE_EQ(CyclictestResult{}.quantile_us(0.5), 0.0);
}

TEST(Cyclictest, MergeAddsBinsOverflowsAndKeepsTheLargerMax) {
  CyclictestResult a = result_with(10, 1, 0, 0);
  a.merge(result_with(5, 0, 2, 1));
  EXPECT_EQ(a.total, 19u);
  EXPECT_EQ(a.at_least_us(1000), 3u);
  EXPECT_DOUBLE_EQ(a.max_us, 5000.0);
}

}  // namespace
}  // namespace tissueq::cli
