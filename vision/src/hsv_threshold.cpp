// HSV thresholds without the HSV image (hsv_threshold.hpp). OpenCV's 8-bit
// RGB -> HSV, which these masks reproduce exactly, is, with V = max(R, G, B)
// and diff = V - min(R, G, B):
//   S = (diff * round(255 * 4096 / V) + 2048) >> 12            (0 when V = 0)
//   H = (h' * round(180 * 4096 / (6 diff)) + 2048) >> 12, + 180 if negative,
//   h' = G - B if V = R, else B - R + 2 diff if V = G, else R - G + 4 diff.
// S grows with diff for a given V, so "S and V in range" is an interval of
// diff per V (two tables). H lies in [0, 30] or [150, 179] when R is largest,
// in [30, 90] when G is, in [90, 150] when B is: a hue range that holds all or
// none of a channel's hues decides its pixels without H.
#include "tissueq/vision/hsv_threshold.hpp"

#include <algorithm>
#include <cmath>

namespace tissueq::vision {

namespace {

constexpr int kShift = 12;

// OpenCV's tables: saturate_cast<int> rounds to nearest, ties to even.
int s_div(int v) noexcept {
  return v == 0 ? 0 : static_cast<int>(std::lrint((255 << kShift) / (1.0 * v)));
}
int h_div(int diff) noexcept {
  return diff == 0 ? 0 : static_cast<int>(std::lrint((180 << kShift) / (6.0 * diff)));
}

struct HueDivTable {
  std::array<int, 256> d{};
  HueDivTable() noexcept {
    for (int i = 0; i < 256; ++i) d[static_cast<std::size_t>(i)] = h_div(i);
  }
};
const HueDivTable kHueDiv;

int saturation(int v, int diff) noexcept {
  return (diff * s_div(v) + (1 << (kShift - 1))) >> kShift;
}

// 0: no hue of [a, b] (or of [a2, b2] when given) lies in [lo, hi]; 1: all do; 2: some.
std::uint8_t hue_case(int lo, int hi, int a, int b, int a2 = 1, int b2 = 0) noexcept {
  const auto part = [lo, hi](int x, int y) {  // of [x, y]: 0 none, 1 all, 2 some (x > y: empty)
    if (x > y) return -1;
    if (hi < x || lo > y) return 0;
    if (lo <= x && y <= hi) return 1;
    return 2;
  };
  const int p = part(a, b), q = part(a2, b2);
  if (q < 0 || p == q) return static_cast<std::uint8_t>(p);
  return 2;
}

}  // namespace

void HsvThreshold::build(const std::array<int, 3>& low, const std::array<int, 3>& high,
                         Range& out) noexcept {
  std::array<int, 3> lo{}, hi{};
  bool empty = false;
  for (std::size_t c = 0; c < 3; ++c) {
    lo[c] = std::clamp(low[c], 0, 255);
    hi[c] = std::clamp(high[c], 0, 255);
    empty = empty || low[c] > high[c] || high[c] < 0 || low[c] > 255;
  }
  for (int v = 0; v < 256; ++v) {
    int first = 1, last = 0;  // the diffs (0..v) whose S is in range
    if (!empty && v >= lo[2] && v <= hi[2]) {
      for (int d = 0; d <= v; ++d) {
        const int s = saturation(v, d);
        if (s < lo[1] || s > hi[1]) continue;
        if (first > last) first = d;
        last = d;
      }
    }
    out.lo_diff[static_cast<std::size_t>(v)] = static_cast<std::uint8_t>(first);
    out.hi_diff[static_cast<std::size_t>(v)] = static_cast<std::uint8_t>(last);
  }
  out.h_low = lo[0];
  out.h_high = hi[0];
  out.hue_case = {hue_case(lo[0], hi[0], 0, 30, 150, 179), hue_case(lo[0], hi[0], 30, 90),
                  hue_case(lo[0], hi[0], 90, 150)};
}

void HsvThreshold::set(const HsvRange& first, const OccluderRange& second) noexcept {
  build(first.low, first.high, first_);
  build(second.low, second.high, second_);
}

// The hue case first: it needs no table, and decides most pixels of a
// range whose hues exclude the largest channel's (the tissue for the marker
// range); then S and V; H itself last, only where the case is split.
inline bool HsvThreshold::in_range(const Range& k, int largest, int r, int g, int b, int v,
                                   int diff) noexcept {
  const std::uint8_t c = k.hue_case[static_cast<std::size_t>(largest)];
  if (c == 0) return false;
  if (diff < k.lo_diff[static_cast<std::size_t>(v)] ||
      diff > k.hi_diff[static_cast<std::size_t>(v)])
    return false;
  if (c == 1) return true;
  const int num = largest == 0 ? g - b : largest == 1 ? b - r + 2 * diff : r - g + 4 * diff;
  int h = (num * kHueDiv.d[static_cast<std::size_t>(diff)] + (1 << (kShift - 1))) >> kShift;
  if (h < 0) h += 180;
  return h >= k.h_low && h <= k.h_high;
}

bool HsvThreshold::apply(const cv::Mat& src, bool rgb, cv::Mat& mask_first,
                         cv::Mat* mask_second) const noexcept {
  if (src.type() != CV_8UC3 || src.dims != 2 || mask_first.type() != CV_8UC1 ||
      mask_first.size() != src.size())
    return false;
  if (mask_second != nullptr &&
      (mask_second->type() != CV_8UC1 || mask_second->size() != src.size()))
    return false;
  const int ri = rgb ? 0 : 2, bi = 2 - ri;
  for (int y = 0; y < src.rows; ++y) {
    const std::uint8_t* p = src.ptr<std::uint8_t>(y);
    std::uint8_t* m1 = mask_first.ptr<std::uint8_t>(y);
    std::uint8_t* m2 = mask_second != nullptr ? mask_second->ptr<std::uint8_t>(y) : nullptr;
    for (int x = 0; x < src.cols; ++x, p += 3) {
      const int r = p[ri], g = p[1], b = p[bi];
      const int v = std::max(r, std::max(g, b));
      const int diff = v - std::min(r, std::min(g, b));
      const int largest = v == r ? 0 : v == g ? 1 : 2;  // OpenCV's order: R, then G
      m1[x] = in_range(first_, largest, r, g, b, v, diff) ? 255 : 0;
      if (m2 != nullptr) m2[x] = in_range(second_, largest, r, g, b, v, diff) ? 255 : 0;
    }
  }
  return true;
}

}  // namespace tissueq::vision
