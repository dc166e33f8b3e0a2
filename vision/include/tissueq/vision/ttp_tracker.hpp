#pragma once
// The TTP tracker: frame -> Observation (both TTPs' pixel positions, validity,
// why invalid). Paper section III.A: Gaussian blur, HSV threshold, blobs (outer
// contours), centre of each blob's smallest enclosing circle; then TtpAssigner
// keeps TTP 1 and TTP 2 apart from frame to frame.
//
// Not real-time (OpenCV inside; it runs in the vision thread, or inline in
// lockstep simulation) but bounded: every image buffer is allocated once per
// resolution, on the first frame (or configure()), never per frame by our code.
// OpenCV's own calls still allocate small internal scratch (measured and listed
// in docs/vision.md). Never throws: a cv::Exception becomes an error Status and a
// message in last_error().
#include <array>
#include <cstdint>
#include <memory>

#include "tissueq/hal/camera.hpp"
#include "tissueq/rt/observation.hpp"
#include "tissueq/rt/status.hpp"
#include "tissueq/vision/tracker_config.hpp"
#include "tissueq/vision/ttp_assignment.hpp"

namespace cv {
class Mat;
}

namespace tissueq::vision {

enum class ChannelOrder : std::uint8_t { kRgb = 0, kBgr };

// Where the tracker looked in the last frame (for overlays and the benchmark).
struct SearchRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

// Where a frame's pixels come in one search rect at a time (a camera that
// reads out its areas of interest in turn, hal_sim::SimCamera's render
// thread): track() asks before it reads rect k (0-based, in plan_search()'s
// order) and goes on once the answer is true. false: that rect will not come
// (the grab failed); track() stops and refuses the frame (kIoError).
class RectGate {
 public:
  virtual ~RectGate() = default;
  virtual bool await_rect(int k) noexcept = 0;
};

class TtpTracker {
 public:
  // cfg must pass validate(); if not, every track() returns
  // error(kNotConfigured) and last_error() names the field.
  explicit TtpTracker(const TrackerConfig& cfg = {});
  ~TtpTracker();
  TtpTracker(const TtpTracker&) = delete;
  TtpTracker& operator=(const TtpTracker&) = delete;

  // Allocates the buffers for width x height now rather than on the first frame.
  // ok, or error(kInvalidArgument) for a size out of [1, 16384], or
  // error(kNotConfigured) for a bad config. Not real-time safe (allocates).
  rt::Status configure(int width, int height) noexcept;

  // Tracks one tightly packed RGB frame (the HAL camera format).
  // ok: the frame was processed; `out` holds both TTPs (each valid or not, with
  //   why) and the frame's stamp and sequence.
  // error(kInvalidArgument): empty (null data, zero size), short (capacity below
  //   width*height*3) or wrong-size frame; both TTPs kNoFrame, out.frame_error
  //   set, tracks untouched. last_error() says which.
  // error(kNotConfigured): the config failed validate().
  // error(kUnsupported): OpenCV threw (message in last_error()); both kNoFrame.
  // Not real-time safe (see top); never throws.
  rt::Status track(const hal::FrameBuffer& frame, const hal::FrameInfo& info,
                   rt::Observation& out) noexcept;

  // Same for an OpenCV image; it must be CV_8UC3 in `order`; any other type,
  // an empty Mat or a wrong size is error(kInvalidArgument) as above.
  rt::Status track(const cv::Mat& frame, ChannelOrder order, const hal::FrameInfo& info,
                   rt::Observation& out) noexcept;

  // track() waits on `gate` (not owned; null: the frame is whole when
  // track() is called, the default) before each search rect. A frame the
  // gate refuses is error(kIoError): both TTPs kNoFrame, as for a missing
  // frame. Not real-time safe; call between frames.
  void set_rect_gate(RectGate* gate) noexcept;

  // Forgets the tracks and the fixed resolution (buffers are kept if the next
  // frame has the same size). Not real-time safe.
  void reset() noexcept;

  // The message of the last error, "" after a successful track(). Never null.
  const char* last_error() const noexcept;
  const TtpAssigner& assigner() const noexcept;
  const TrackerConfig& config() const noexcept;
  // The blobs found in the last frame and where they were looked for.
  int blob_count() const noexcept;
  const Blob* blobs() const noexcept;
  int search_rect_count() const noexcept;
  // The rects the next track() will search (0 before the resolution is known).
  int plan_search(std::array<SearchRect, 2>& rects) const noexcept;
  const SearchRect* search_rects() const noexcept;
  // The blurred and thresholded image of the last frame (CV_8UC1, full size;
  // only the search rects are current). Null before the first frame.
  const cv::Mat* mask() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tissueq::vision
