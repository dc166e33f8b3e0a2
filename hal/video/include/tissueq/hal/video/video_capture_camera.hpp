#pragma once
// hal::Camera over OpenCV VideoCapture: a V4L2 device (/dev/videoN, an
// endoscope's frame grabber) or a video file. Frames are converted to RGB into
// the caller's buffer. Stamps: CLOCK_MONOTONIC when the frame arrived for a
// device; media time (frame index / fps, 30 fps if the file does not say) for a
// file, so a replay is deterministic. Not real-time; never throws.
#include <cstdint>
#include <memory>
#include <string>

#include "tissueq/hal/camera.hpp"

namespace tissueq::hal::video {

class VideoCaptureCamera final : public Camera {
 public:
  VideoCaptureCamera();
  ~VideoCaptureCamera() override;

  // Opens `source`: "/dev/videoN" (V4L2) or a video file path (FFmpeg).
  // ok; error(kIoError) when it cannot be opened or delivers no first frame
  // (message in last_error()). The first frame fixes width()/height().
  rt::Status open(const std::string& source) noexcept;

  int width() const noexcept override { return width_; }
  int height() const noexcept override { return height_; }
  // ok / error(kInvalidArgument: buffer too small, or the stream changed size) /
  // error(kEndOfStream: a file ended; truncated() says whether early) /
  // error(kIoError: a device stopped
  // delivering; retry may help) / error(kNotConfigured: not open).
  rt::Status grab(FrameBuffer& buf, FrameInfo& info) noexcept override;

  const std::string& last_error() const noexcept { return error_; }
  bool is_device() const noexcept { return device_; }
  // A file's frame count as its container's metadata declares it
  // (CAP_PROP_FRAME_COUNT; 0: unknown, or a device).
  std::int64_t declared_frames() const noexcept { return declared_frames_; }
  // True once a file ended before declared_frames() frames were delivered
  // (last_error() then says "truncated: ... N of the M frames ...").
  bool truncated() const noexcept { return truncated_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
  bool device_ = false;
  bool truncated_ = false;
  std::int64_t declared_frames_ = 0;
  std::uint64_t sequence_ = 0;
  std::string error_;
};

}  // namespace tissueq::hal::video
