// HsvThreshold against OpenCV's cvtColor(RGB2HSV / BGR2HSV) + inRange on all
// 2^24 colours, for the tracker's default ranges, ranges whose hue bounds sit
// on and beside the hues each largest channel can give (30, 90, 150), narrow
// S and V bounds, empty and clamped bounds, and seeded random ranges.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "tissueq/vision/hsv_threshold.hpp"
#include "tissueq/vision/tracker_config.hpp"

using tissueq::vision::HsvThreshold;
// Any bounds (each test sets both low and high), in either of the class's tables.
using HsvBounds = tissueq::vision::HsvRange;

namespace {

// 4096 x 4096 pixels, each colour once: (R, G, B) = (i >> 16, i >> 8, i) & 255.
const cv::Mat& all_colours() {
  static const cv::Mat m = [] {
    cv::Mat img(4096, 4096, CV_8UC3);
    for (int y = 0; y < img.rows; ++y) {
      auto* p = img.ptr<std::uint8_t>(y);
      for (int x = 0; x < img.cols; ++x) {
        const unsigned i = static_cast<unsigned>(y) * 4096U + static_cast<unsigned>(x);
        p[3 * x] = static_cast<std::uint8_t>(i >> 16);
        p[3 * x + 1] = static_cast<std::uint8_t>(i >> 8);
        p[3 * x + 2] = static_cast<std::uint8_t>(i);
      }
    }
    return img;
  }();
  return m;
}

std::string name(const HsvBounds& b) {
  char s[96];
  std::snprintf(s, sizeof s, "H [%d,%d] S [%d,%d] V [%d,%d]", b.low[0], b.high[0], b.low[1],
                b.high[1], b.low[2], b.high[2]);
  return s;
}

// inRange into a buffer kept between calls (16 MB: no page faults per range).
const cv::Mat& opencv_mask(const cv::Mat& hsv, const HsvBounds& b) {
  static cv::Mat m;
  cv::inRange(hsv, cv::Scalar(b.low[0], b.low[1], b.low[2]),
              cv::Scalar(b.high[0], b.high[1], b.high[2]), m);
  return m;
}

int differing(const cv::Mat& a, const cv::Mat& b) {
  static cv::Mat d;
  cv::compare(a, b, d, cv::CMP_NE);
  return cv::countNonZero(d);
}

// Both orders; ranges in pairs, the first of a pair in the class's first
// table, the second in its second (an odd last one is paired with the first).
void expect_same(const std::vector<HsvBounds>& ranges) {
  const cv::Mat& src = all_colours();
  static cv::Mat hsv, ma(src.size(), CV_8UC1), mb(src.size(), CV_8UC1);
  for (const bool rgb : {true, false}) {
    cv::cvtColor(src, hsv, rgb ? cv::COLOR_RGB2HSV : cv::COLOR_BGR2HSV);
    for (std::size_t i = 0; i < ranges.size(); i += 2) {
      const HsvBounds& a = ranges[i];
      const HsvBounds& b = ranges[(i + 1) % ranges.size()];
      HsvThreshold t;
      t.set({a.low, a.high}, {b.low, b.high});
      ASSERT_TRUE(t.apply(src, rgb, ma, &mb));
      EXPECT_EQ(differing(ma, opencv_mask(hsv, a)), 0)
          << name(a) << (rgb ? " RGB" : " BGR") << " (first)";
      EXPECT_EQ(differing(mb, opencv_mask(hsv, b)), 0)
          << name(b) << (rgb ? " RGB" : " BGR") << " (second)";
    }
  }
}

HsvBounds hue(int lo, int hi) {
  HsvBounds b;
  b.low = {lo, 0, 0};
  b.high = {hi, 255, 255};
  return b;
}

}  // namespace

TEST(HsvThreshold, TrackerDefaultsAndHueEdgesMatchOpenCvOnEveryColour) {
  const tissueq::vision::TrackerConfig cfg;
  HsvBounds marker, occluder;
  marker.low = cfg.hsv.low;
  marker.high = cfg.hsv.high;
  occluder.low = cfg.occluder.low;
  occluder.high = cfg.occluder.high;
  expect_same({marker, occluder, hue(0, 179), hue(0, 0), hue(179, 179), hue(0, 30), hue(30, 30),
               hue(29, 31), hue(31, 89), hue(90, 90), hue(89, 91), hue(91, 149), hue(150, 150),
               hue(149, 151), hue(150, 179), hue(151, 179), hue(0, 29), hue(35, 85)});
}

TEST(HsvThreshold, NarrowEmptyAndClampedBoundsMatchOpenCv) {
  expect_same({
      HsvBounds{{0, 80, 40}, {179, 80, 255}},      // one S value
      HsvBounds{{0, 0, 0}, {179, 0, 255}},         // grey only
      HsvBounds{{0, 255, 0}, {179, 255, 255}},     // full saturation only
      HsvBounds{{0, 0, 0}, {179, 255, 0}},         // black only
      HsvBounds{{0, 0, 255}, {179, 255, 255}},     // V 255 only
      HsvBounds{{40, 100, 100}, {30, 255, 255}},   // low > high: nothing
      HsvBounds{{-5, -10, -20}, {300, 400, 500}},  // clamped: everything
      HsvBounds{{10, 300, 0}, {20, 400, 255}},     // S above 255: nothing
  });
}

TEST(HsvThreshold, SeededRandomRangesMatchOpenCv) {
  std::mt19937 rng(20261225);
  std::uniform_int_distribution<int> h(0, 179), sv(0, 255);
  std::vector<HsvBounds> r;
  for (int i = 0; i < 12; ++i) {
    HsvBounds b;
    for (int c = 0; c < 3; ++c) {
      auto& d = c == 0 ? h : sv;
      int lo = d(rng), hi = d(rng);
      if (lo > hi) std::swap(lo, hi);
      b.low[static_cast<std::size_t>(c)] = lo;
      b.high[static_cast<std::size_t>(c)] = hi;
    }
    r.push_back(b);
  }
  expect_same(r);
}

TEST(HsvThreshold, WorksOnRoisAndWithoutTheSecondMaskAndRefusesWrongTypes) {
  const cv::Mat& all = all_colours();
  const cv::Rect roi(123, 456, 301, 77);
  const cv::Mat src = all(roi);
  const tissueq::vision::TrackerConfig cfg;
  HsvBounds marker;
  marker.low = cfg.hsv.low;
  marker.high = cfg.hsv.high;
  HsvThreshold t;
  t.set({marker.low, marker.high}, {{0, 0, 0}, {179, 255, 255}});
  cv::Mat big(all.size(), CV_8UC1, cv::Scalar(7));
  cv::Mat m = big(roi);
  ASSERT_TRUE(t.apply(src, true, m, nullptr));
  cv::Mat hsv;
  cv::cvtColor(src, hsv, cv::COLOR_RGB2HSV);
  EXPECT_EQ(differing(m, opencv_mask(hsv, marker)), 0);
  EXPECT_EQ(big.at<std::uint8_t>(roi.y - 1, roi.x), 7);  // nothing outside the ROI written
  EXPECT_EQ(big.at<std::uint8_t>(roi.y, roi.x + roi.width), 7);

  cv::Mat grey(src.size(), CV_8UC1), wrong(src.size(), CV_8UC3), small(10, 10, CV_8UC1);
  EXPECT_FALSE(t.apply(grey, true, m, nullptr));     // not 3-channel
  EXPECT_FALSE(t.apply(src, true, wrong, nullptr));  // mask not 1-channel
  EXPECT_FALSE(t.apply(src, true, small, nullptr));  // mask of another size
  EXPECT_FALSE(t.apply(src, true, m, &small));
}
