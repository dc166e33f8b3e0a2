#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "tissueq/apps/plot.hpp"

namespace fs = std::filesystem;
using tissueq::apps::Chart;
using tissueq::apps::Series;

TEST(Plot, NiceTicksCoverTheRangeWithRoundSteps) {
  const auto t = tissueq::apps::nice_ticks(0.0, 2000.0, 5);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 2000.0);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 500.0);
  const auto u = tissueq::apps::nice_ticks(0.013, 0.087, 6);
  for (double v : u) {
    EXPECT_GE(v, 0.013 - 1e-12);
    EXPECT_LE(v, 0.087 + 1e-12);
  }
  EXPECT_GE(u.size(), 3u);
}

TEST(Plot, DrawsSeriesIntoAPng) {
  Chart c;
  c.title = "reward";
  c.x_label = "action";
  c.y_label = "R";
  Series line{"reward", {}, {}};
  for (int i = 0; i < 200; ++i) {
    line.x.push_back(i);
    line.y.push_back(0.01 + 0.0004 * i);
  }
  Series bars{"episode mean", {99.5}, {0.05}};
  bars.style = Series::Style::kBars;
  bars.bar_width = 200;
  bars.r = 200;
  bars.g = 120;
  bars.b = 30;
  c.series = {bars, line};
  c.hlines.push_back({"success 0.08", 0.08});
  const fs::path p = fs::temp_directory_path() / ("tq-plot-" + std::to_string(::getpid()) + ".png");
  tissueq::apps::write_chart_png(c, p);
  const cv::Mat img = cv::imread(p.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 960);
  EXPECT_EQ(img.rows, 540);
  // The line's colour (BGR 180, 90, 30) appears on the image.
  int hits = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const auto px = img.at<cv::Vec3b>(y, x);
      hits += (px[0] == 180 && px[1] == 90 && px[2] == 30);
    }
  EXPECT_GT(hits, 100);
  fs::remove(p);
}

TEST(Plot, RefusesAnEmptyChartWithTheFileName) {
  Chart c;
  try {
    tissueq::apps::write_chart_png(c, "/tmp/empty-chart.png");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("empty-chart.png"), std::string::npos);
  }
}
