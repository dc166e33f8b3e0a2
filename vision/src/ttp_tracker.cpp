// The OpenCV edge of the tracker: everything that can throw stays in this file,
// behind try/catch in track().
#include "tissueq/vision/ttp_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "tissueq/vision/hsv_threshold.hpp"

namespace tissueq::vision {

struct TtpTracker::Impl {
  TrackerConfig cfg;
  const char* config_error = nullptr;
  TtpAssigner assigner;
  int width = 0;  // fixed resolution (0: not yet)
  int height = 0;
  HsvThreshold threshold;           // cfg.hsv, then cfg.occluder
  cv::Mat blurred, mask, occluder;  // full size, allocated once per resolution
  std::vector<std::vector<cv::Point>> contours;
  std::array<Blob, kMaxBlobs> blobs{};
  int nblobs = 0;
  std::array<SearchRect, 2> rects{};
  int nrects = 0;
  RectGate* gate = nullptr;
  char error[256] = "";

  explicit Impl(const TrackerConfig& c) : cfg(c), config_error(validate(c)), assigner(c.assign) {
    threshold.set(c.hsv, c.occluder);
    if (config_error == nullptr && c.width > 0) allocate(c.width, c.height);
    contours.reserve(kMaxBlobs * 4);
  }

  void allocate(int w, int h) {
    width = w;
    height = h;
    blurred.create(h, w, CV_8UC3);
    mask.create(h, w, CV_8UC1);
    mask.setTo(0);
    occluder.create(h, w, CV_8UC1);
    occluder.setTo(0);
  }

  // Gate windows around both predictions, merged into one when they overlap;
  // the whole frame while a TTP has no track yet or in kFullFrame mode.
  void plan_search() { nrects = plan(rects); }

  int plan(std::array<SearchRect, 2>& out) const {
    int count = 0;
    if (cfg.search == SearchMode::kFullFrame || !assigner.tracking()) {
      out[0] = {0, 0, width, height};
      return 1;
    }
    cv::Rect r[2];
    for (int i = 0; i < 2; ++i) {
      const auto p = assigner.predicted(i);
      const TtpTrack& t = assigner.track(i);
      const double radius = t.radius_px > 0.0       ? t.radius_px
                            : t.usual_area_px > 0.0 ? std::sqrt(t.usual_area_px / CV_PI)
                                                    : 10.0;
      // Room for a whole blob whose centre is at the gate's edge, plus the blur.
      const double half = assigner.gate(i) + 2.0 * radius + cfg.blur_kernel + 2.0;
      const int x0 = static_cast<int>(std::floor(p[0] - half));
      const int y0 = static_cast<int>(std::floor(p[1] - half));
      const int x1 = static_cast<int>(std::ceil(p[0] + half));
      const int y1 = static_cast<int>(std::ceil(p[1] + half));
      r[i] = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) & cv::Rect(0, 0, width, height);
    }
    if ((r[0] & r[1]).area() > 0) {
      r[0] = r[0] | r[1];
      r[1] = cv::Rect();
    }
    for (const cv::Rect& x : r) {
      if (x.area() > 0) out[static_cast<unsigned>(count++)] = {x.x, x.y, x.width, x.height};
    }
    return count;
  }

  // Contours of one search rect -> blobs. A blob cut by the edge of a search
  // rect that is not the image edge is dropped: part of it was not looked at.
  void collect(const cv::Rect& r) {
    for (const auto& c : contours) {
      if (nblobs >= kMaxBlobs) return;
      const cv::Rect box = cv::boundingRect(c);
      const bool cut = (box.x == r.x && r.x > 0) || (box.y == r.y && r.y > 0) ||
                       (box.x + box.width == r.x + r.width && r.x + r.width < width) ||
                       (box.y + box.height == r.y + r.height && r.y + r.height < height);
      if (cut) continue;
      const cv::Moments m = cv::moments(c);
      // Pick's theorem: pixels = polygon area + boundary pixels / 2 + 1.
      const double area = m.m00 + 0.5 * static_cast<double>(c.size()) + 1.0;
      if (area < cfg.assign.min_blob_area_px) continue;
      cv::Point2f centre;
      float radius = 0;
      cv::minEnclosingCircle(c, centre, radius);
      Blob& b = blobs[static_cast<unsigned>(nblobs++)];
      b.area_px = area;
      b.radius_px = radius;
      const double r_px = radius + 0.5;  // outline through pixel centres: half a pixel in
      b.fill = area / (CV_PI * r_px * r_px);
      if (cfg.centre == CentreMethod::kCentroid && m.m00 > 0.0) {
        b.u = m.m10 / m.m00;
        b.v = m.m01 / m.m00;
      } else {
        b.u = centre.x;
        b.v = centre.y;
      }
      b.touches_border =
          box.x == 0 || box.y == 0 || box.x + box.width == width || box.y + box.height == height;
      b.occluded_outline = cfg.detect_occluders ? occluded_outline(c, r) : 1.0;
    }
  }

  // Fraction of outline points with an occluder pixel within 2 px (inside the
  // search rect, where the occluder mask is current).
  double occluded_outline(const std::vector<cv::Point>& c, const cv::Rect& r) const {
    if (c.empty()) return 0.0;
    int hits = 0;
    for (const cv::Point& p : c) {
      const int y0 = std::max(p.y - 2, r.y), y1 = std::min(p.y + 2, r.y + r.height - 1);
      const int x0 = std::max(p.x - 2, r.x), x1 = std::min(p.x + 2, r.x + r.width - 1);
      bool hit = false;
      for (int y = y0; y <= y1 && !hit; ++y) {
        const std::uint8_t* row = occluder.ptr<std::uint8_t>(y);
        for (int x = x0; x <= x1; ++x) {
          if (row[x] != 0) {
            hit = true;
            break;
          }
        }
      }
      hits += hit ? 1 : 0;
    }
    return static_cast<double>(hits) / static_cast<double>(c.size());
  }

  // false: the gate refused a rect (nothing assigned).
  // The masks of cv::cvtColor(blurred, hsv, RGB2HSV or BGR2HSV) + inRange
  // (cfg.hsv; cfg.occluder when detect_occluders), from HsvThreshold in one
  // pass: the same bytes in about two thirds of the time (docs/vision.md).
  // apply() refuses only other types or sizes; these buffers have the
  // frame's size and types by construction.
  bool process(const cv::Mat& frame, bool rgb, rt::Observation& out) {
    plan_search();
    nblobs = 0;
    for (int k = 0; k < nrects; ++k) {
      if (gate != nullptr && !gate->await_rect(k)) return false;
      const SearchRect& s = rects[static_cast<unsigned>(k)];
      const cv::Rect r(s.x, s.y, s.width, s.height);
      cv::Mat blur_roi = blurred(r);
      cv::Mat mask_roi = mask(r);
      cv::Mat occ_roi = occluder(r);
      cv::GaussianBlur(frame(r), blur_roi, cv::Size(cfg.blur_kernel, cfg.blur_kernel),
                       cfg.blur_sigma, cfg.blur_sigma, cv::BORDER_REPLICATE);
      (void)threshold.apply(blur_roi, rgb, mask_roi, cfg.detect_occluders ? &occ_roi : nullptr);
      cv::findContours(mask_roi, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE,
                       cv::Point(r.x, r.y));
      collect(r);
    }
    assigner.update(blobs.data(), nblobs, width, height, out);
    return true;
  }

  rt::Status refuse(rt::Reason why, rt::Observation& out) {
    assigner.no_frame(out);
    out.frame_error = why;
    return rt::Status::error(why);
  }

  rt::Status run(const cv::Mat& frame, bool rgb, const hal::FrameInfo& info, rt::Observation& out) {
    out.frame_stamp_ns = info.stamp_ns;
    out.sequence = info.sequence;
    out.frame_error = rt::Reason::kNone;
    if (config_error != nullptr) {
      std::snprintf(error, sizeof error, "tracker config: %s", config_error);
      return refuse(rt::Reason::kNotConfigured, out);
    }
    try {
      if (width == 0) allocate(frame.cols, frame.rows);  // once per resolution
      if (frame.cols != width || frame.rows != height) {
        std::snprintf(error, sizeof error, "frame %llu: %dx%d, the tracker runs at %dx%d",
                      static_cast<unsigned long long>(info.sequence), frame.cols, frame.rows, width,
                      height);
        return refuse(rt::Reason::kInvalidArgument, out);
      }
      if (!process(frame, rgb, out)) {
        std::snprintf(error, sizeof error, "frame %llu: its pixels did not come",
                      static_cast<unsigned long long>(info.sequence));
        return refuse(rt::Reason::kIoError, out);
      }
    } catch (const cv::Exception& e) {
      std::snprintf(error, sizeof error, "frame %llu: OpenCV: %s",
                    static_cast<unsigned long long>(info.sequence), e.what());
      return refuse(rt::Reason::kUnsupported, out);
    } catch (const std::exception& e) {
      std::snprintf(error, sizeof error, "frame %llu: %s",
                    static_cast<unsigned long long>(info.sequence), e.what());
      return refuse(rt::Reason::kUnsupported, out);
    }
    error[0] = '\0';
    return rt::Status::ok();
  }
};

TtpTracker::TtpTracker(const TrackerConfig& cfg) : impl_(std::make_unique<Impl>(cfg)) {}
TtpTracker::~TtpTracker() = default;

void TtpTracker::set_rect_gate(RectGate* gate) noexcept {
  impl_->gate = gate;
}

rt::Status TtpTracker::configure(int width, int height) noexcept {
  // Every refusal says why in last_error() (it once left it empty: "tracker: ").
  if (impl_->config_error != nullptr) {
    std::snprintf(impl_->error, sizeof impl_->error, "tracker config: %s", impl_->config_error);
    return rt::Status::error(rt::Reason::kNotConfigured);
  }
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    std::snprintf(impl_->error, sizeof impl_->error, "configure %dx%d: outside 1..16384", width,
                  height);
    return rt::Status::error(rt::Reason::kInvalidArgument);
  }
  try {
    impl_->allocate(width, height);
  } catch (const std::exception& e) {
    std::snprintf(impl_->error, sizeof impl_->error, "configure %dx%d: %s", width, height,
                  e.what());
    impl_->width = impl_->height = 0;
    return rt::Status::error(rt::Reason::kUnsupported);
  }
  return rt::Status::ok();
}

rt::Status TtpTracker::track(const hal::FrameBuffer& frame, const hal::FrameInfo& info,
                             rt::Observation& out) noexcept {
  Impl& m = *impl_;
  out.frame_stamp_ns = info.stamp_ns;
  out.sequence = info.sequence;
  const char* bad = nullptr;
  if (frame.data == nullptr || frame.width <= 0 || frame.height <= 0) {
    bad = "empty frame (no data or zero size)";
  } else if (frame.width > 16384 || frame.height > 16384) {
    bad = "frame larger than 16384 pixels on a side";
  } else if (frame.capacity < frame.bytes()) {
    bad = "frame buffer shorter than width*height*3 bytes";
  }
  if (bad != nullptr) {
    std::snprintf(m.error, sizeof m.error, "frame %llu: %s",
                  static_cast<unsigned long long>(info.sequence), bad);
    return m.refuse(rt::Reason::kInvalidArgument, out);
  }
  // A header over the caller's bytes: no copy, no allocation.
  const cv::Mat view(frame.height, frame.width, CV_8UC3, frame.data);
  return m.run(view, true, info, out);
}

rt::Status TtpTracker::track(const cv::Mat& frame, ChannelOrder order, const hal::FrameInfo& info,
                             rt::Observation& out) noexcept {
  Impl& m = *impl_;
  out.frame_stamp_ns = info.stamp_ns;
  out.sequence = info.sequence;
  if (frame.empty() || frame.type() != CV_8UC3 || frame.dims != 2) {
    std::snprintf(m.error, sizeof m.error, "frame %llu: %s",
                  static_cast<unsigned long long>(info.sequence),
                  frame.empty() ? "empty frame" : "frame is not 8-bit 3-channel (CV_8UC3)");
    return m.refuse(rt::Reason::kInvalidArgument, out);
  }
  return m.run(frame, order == ChannelOrder::kRgb, info, out);
}

void TtpTracker::reset() noexcept {
  impl_->assigner.reset();
  impl_->width = impl_->cfg.width;
  impl_->height = impl_->cfg.height;
  impl_->nblobs = 0;
  impl_->nrects = 0;
  impl_->error[0] = '\0';
}

const char* TtpTracker::last_error() const noexcept {
  return impl_->error;
}
const TtpAssigner& TtpTracker::assigner() const noexcept {
  return impl_->assigner;
}
int TtpTracker::plan_search(std::array<SearchRect, 2>& rects) const noexcept {
  if (impl_->width == 0) return 0;
  return impl_->plan(rects);
}
const TrackerConfig& TtpTracker::config() const noexcept {
  return impl_->cfg;
}
int TtpTracker::blob_count() const noexcept {
  return impl_->nblobs;
}
const Blob* TtpTracker::blobs() const noexcept {
  return impl_->blobs.data();
}
int TtpTracker::search_rect_count() const noexcept {
  return impl_->nrects;
}
const SearchRect* TtpTracker::search_rects() const noexcept {
  return impl_->rects.data();
}
const cv::Mat* TtpTracker::mask() const noexcept {
  return impl_->mask.empty() ? nullptr : &impl_->mask;
}

}  // namespace tissueq::vision
