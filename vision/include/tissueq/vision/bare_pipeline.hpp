#pragma once
// The bare OpenCV calls the tracker is made of, in the same order on the same
// rectangles, with nothing around them: GaussianBlur, cvtColor(->HSV), inRange
// (TTP colour, and occluder colour when enabled; the tracker now has the same
// masks from HsvThreshold), findContours, then per contour moments and
// minEnclosingCircle. It is the
// baseline of `tissueq bench vision` (ours / bare) and of the allocation test
// (the tracker may allocate only what these calls allocate themselves).
// Throws cv::Exception like the calls it makes (tools and tests only).
#include <opencv2/core.hpp>
#include <vector>

#include "tissueq/vision/tracker_config.hpp"
#include "tissueq/vision/ttp_tracker.hpp"

namespace tissueq::vision {

struct BarePipeline {
  cv::Mat blurred, hsv, mask, occluder;
  std::vector<std::vector<cv::Point>> contours;
  double sink = 0.0;  // keeps the per-contour results alive against the optimiser

  // Runs the calls on `rgb` (CV_8UC3, RGB) inside each rect; returns the number
  // of contours seen.
  int run(const cv::Mat& rgb, const TrackerConfig& cfg, const SearchRect* rects, int n);
};

}  // namespace tissueq::vision
