#pragma once
// Two HSV colour thresholds of an 8-bit RGB (or BGR) image in one pass, with
// no HSV image: the masks cv::cvtColor(src, hsv, COLOR_RGB2HSV) followed by
// cv::inRange(hsv, low, high) gives, byte for byte, for every one of the 2^24
// colours (test_vision_hsv_threshold checks all of them against the installed
// OpenCV). Written by hand because it is the tracker's inner loop: it decides
// most pixels from V, max - min and which channel is largest, and works out H
// only where the range's hue bounds cut the hues that channel can give
// (docs/simulation.md, "Training speed").
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

#include "tissueq/vision/tracker_config.hpp"

namespace tissueq::vision {

class HsvThreshold {
 public:
  // The two ranges (any bounds, not only the defaults: the first need not be
  // green, nor the second grey). As inRange: bounds are clamped to [0, 255]
  // and a channel with low > high selects no pixel. Builds 1 KB of tables:
  // not real-time, once per config.
  void set(const HsvRange& first, const OccluderRange& second) noexcept;

  // mask_first(y, x) = 255 when pixel (y, x) of src lies in the first range,
  // else 0; mask_second likewise for the second (nullptr: not computed).
  // src is CV_8UC3 in RGB order (rgb = true) or BGR; the masks are CV_8UC1 of
  // src's size (ROIs of larger images are fine). Anything else: false, masks
  // untouched. Real-time safe: yes (no allocation, no exception).
  bool apply(const cv::Mat& src, bool rgb, cv::Mat& mask_first,
             cv::Mat* mask_second) const noexcept;

 private:
  struct Range {
    // S and V in range <=> lo_diff[v] <= max - min <= hi_diff[v] (empty: 1 > 0).
    std::array<std::uint8_t, 256> lo_diff{};
    std::array<std::uint8_t, 256> hi_diff{};
    int h_low = 0;
    int h_high = 179;
    // Per largest channel (0: R, 1: G, 2: B): 0 no hue of it is in range,
    // 1 all are, 2 H must be worked out.
    std::array<std::uint8_t, 3> hue_case{};
  };
  static void build(const std::array<int, 3>& low, const std::array<int, 3>& high,
                    Range& out) noexcept;
  static bool in_range(const Range& k, int largest, int r, int g, int b, int v, int diff) noexcept;

  Range first_{};
  Range second_{};
};

}  // namespace tissueq::vision
