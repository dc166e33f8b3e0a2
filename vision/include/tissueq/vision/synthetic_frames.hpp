#pragma once
// Synthetic camera frames with known truth, for the tracker's tests and for
// `tissueq bench vision`: pink tissue with a smooth texture, TTPs as green
// anti-aliased discs at sub-pixel centres (cv::circle with 8 shift bits), grey
// grasper bars (anti-aliased polygons), then optional optics blur, brightness
// gain and Gaussian noise. Pixel convention: integer (u, v) is a pixel's centre
// (OpenCV's). Tools and tests only (allocates, may throw cv::Exception).
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace tissueq::vision {

struct SyntheticDisc {
  double u = 0.0;
  double v = 0.0;
  double radius = 8.0;
};

// A grey bar: a rectangle of the given size centred at (u, v), rotated by
// angle_deg (clockwise in the image).
struct SyntheticBar {
  double u = 0.0;
  double v = 0.0;
  double length = 200.0;
  double width = 12.0;
  double angle_deg = 0.0;
};

struct SyntheticFrame {
  int width = 640;
  int height = 480;
  std::array<SyntheticDisc, 2> ttp{};
  std::vector<SyntheticBar> bars;  // drawn over the TTPs
  double optics_blur_sigma = 0.0;  // 0: none
  double brightness = 1.0;         // gain on every channel
  double noise_sigma = 0.0;        // Gaussian noise per channel, grey levels
  std::uint64_t seed = 1;          // of the noise
};

// Draws `f` into `rgb` (reallocated to f.height x f.width, CV_8UC3, RGB order).
void draw_synthetic(const SyntheticFrame& f, cv::Mat& rgb);

// Fraction of disc d's area covered by the bars (numerical, 0.05 px grid).
double covered_fraction(const SyntheticDisc& d, const std::vector<SyntheticBar>& bars);

}  // namespace tissueq::vision
