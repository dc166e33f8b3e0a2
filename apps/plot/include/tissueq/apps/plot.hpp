#pragma once
// Small PNG charts drawn with OpenCV (no Python, no gnuplot at run time): line
// series, bars, axes with ticks, a title and a legend. Enough for the paper's
// Fig. 4 (reward per action with per-episode mean bars; error against actions).
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tissueq::apps {

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  // BGR colour.
  int b = 180, g = 90, r = 30;
  enum class Style { kLine, kBars, kPoints } style = Style::kLine;
  double bar_width = 1.0;  // in x units, for kBars
};

struct HorizontalLine {
  std::string label;
  double y = 0.0;
  int b = 60, g = 60, r = 200;
};

struct Chart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  std::vector<HorizontalLine> hlines;
  int width = 960;
  int height = 540;
  bool log_y = false;
};

// Renders the chart and writes it as PNG atomically. Throws std::runtime_error
// naming the file on failure, or when there is nothing to plot.
void write_chart_png(const Chart& chart, const std::filesystem::path& path);

// Encodes `img` (8-bit BGR) as PNG in memory and writes it with
// write_file_atomic: whole or not at all, and an error (naming the path) when
// the disk is full, where cv::imwrite reports success over a truncated file.
void write_png_atomic(const cv::Mat& img, const std::filesystem::path& path);

// "Nice" tick positions covering [lo, hi] (about `target` of them).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace tissueq::apps
