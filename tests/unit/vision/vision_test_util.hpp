#pragma once
// Shared helpers of the tracker tests: run the tracker on synthetic frames and
// collect position errors against the drawn truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <vector>

#include "tissueq/vision/synthetic_frames.hpp"
#include "tissueq/vision/ttp_tracker.hpp"

namespace tissueq::test {

inline rt::Observation track_mat(vision::TtpTracker& t, const cv::Mat& rgb, std::uint64_t seq) {
  hal::FrameBuffer fb;
  fb.data = const_cast<std::uint8_t*>(rgb.ptr<std::uint8_t>());
  fb.width = rgb.cols;
  fb.height = rgb.rows;
  fb.capacity = rgb.total() * rgb.elemSize();
  hal::FrameInfo info;
  info.sequence = seq;
  info.stamp_ns = static_cast<std::int64_t>(seq) * 16'666'667;
  rt::Observation o;
  const rt::Status st = t.track(fb, info, o);
  if (!st.is_ok()) std::fprintf(stderr, "track: %s\n", t.last_error());
  return o;
}

inline double quantile(std::vector<double> xs, double q) {
  if (xs.empty()) return 0.0;
  std::sort(xs.begin(), xs.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(xs.size()))) - 1;
  return xs[std::min(rank, xs.size() - 1)];
}

inline double error_px(const rt::TtpObservation& o, const vision::SyntheticDisc& d) {
  return std::hypot(o.u - d.u, o.v - d.v);
}

// A smooth path of two TTPs at sub-pixel positions (a Lissajous figure each),
// radius changing slowly as a deforming tissue's would.
inline vision::SyntheticFrame path_frame(int k) {
  vision::SyntheticFrame f;
  const double t = 0.037 * k;
  f.ttp[0] = {200 + 120 * std::sin(t), 240 + 150 * std::sin(1.7 * t + 0.3),
              7.0 + 0.5 * std::sin(0.011 * k)};
  f.ttp[1] = {450 + 100 * std::cos(1.3 * t), 240 + 140 * std::cos(0.9 * t),
              9.0 + 0.5 * std::cos(0.013 * k)};
  return f;
}

}  // namespace tissueq::test
