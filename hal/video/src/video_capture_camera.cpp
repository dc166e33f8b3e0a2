#include "tissueq/hal/video/video_capture_camera.hpp"

#include <cstdlib>
#include <cstring>
#include <exception>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>  // cv::CAP_* constants only: the calls go through media()

#include "tissueq/hal/video/media.hpp"
#include "tissueq/rt/clock.hpp"

namespace tissueq::hal::video {

struct VideoCaptureCamera::Impl {
  std::unique_ptr<VideoReader> cap;  // from the media module; null until open() succeeds
  cv::Mat frame;                     // as decoded (BGR)
  bool pending = false;              // the frame read by open() is still to be delivered
  double fps = 30.0;
  rt::MonotonicClock clock;
};

namespace {

// OpenCV's own log lines (a backend that could not open a file prints five of
// them) are silenced while it opens and reads: our one line says what failed.
// FFmpeg's (av_log: "[mjpeg @ 0x...] overread 8" on a cut file) are silenced
// in open(), see there.
class QuietOpenCv {
 public:
  QuietOpenCv() : old_(cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT)) {}
  ~QuietOpenCv() { cv::utils::logging::setLogLevel(old_); }
  QuietOpenCv(const QuietOpenCv&) = delete;
  QuietOpenCv& operator=(const QuietOpenCv&) = delete;

 private:
  cv::utils::logging::LogLevel old_;
};

}  // namespace

VideoCaptureCamera::VideoCaptureCamera() : impl_(std::make_unique<Impl>()) {}
VideoCaptureCamera::~VideoCaptureCamera() = default;

rt::Status VideoCaptureCamera::open(const std::string& source) noexcept {
  try {
    // OpenCV sets FFmpeg's log level from OPENCV_FFMPEG_LOGLEVEL when it first
    // loads it; -8 is AV_LOG_QUIET. A value the user set (to debug) is kept.
    // Here, at configure time, not in grab() (setenv races with getenv).
    ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
    const QuietOpenCv quiet;
    device_ = source.rfind("/dev/video", 0) == 0;
    width_ = height_ = 0;
    sequence_ = 0;
    declared_frames_ = 0;
    truncated_ = false;
    // Files through FFmpeg only: its frame count is the container's (the
    // truncation check below), and no other backend is tried (and logs).
    impl_->cap.reset();
    Media* m = media();
    if (m == nullptr) {
      error_ = source + ": " + media_error();
      return rt::Status::error(rt::Reason::kUnsupported);
    }
    impl_->cap = m->open_reader(source, device_ ? cv::CAP_V4L2 : cv::CAP_FFMPEG);
    if (!impl_->cap) {
      error_ = source + ": cannot open " + (device_ ? "the video device" : "the video file");
      return rt::Status::error(rt::Reason::kIoError);
    }
    if (!impl_->cap->read(impl_->frame) || impl_->frame.empty()) {
      error_ = source + ": opened but delivered no frame";
      impl_->cap.reset();
      return rt::Status::error(rt::Reason::kIoError);
    }
    if (!device_) {
      const double n = impl_->cap->get(cv::CAP_PROP_FRAME_COUNT);
      declared_frames_ = n > 0 && n < 1e12 ? static_cast<std::int64_t>(n) : 0;
    }
    const double fps = impl_->cap->get(cv::CAP_PROP_FPS);
    impl_->fps = fps > 0.0 && fps < 1000.0 ? fps : 30.0;
    impl_->pending = true;
    width_ = impl_->frame.cols;
    height_ = impl_->frame.rows;
    error_.clear();
    return rt::Status::ok();
  } catch (const std::exception& e) {
    error_ = source + ": " + e.what();
    return rt::Status::error(rt::Reason::kIoError);
  }
}

rt::Status VideoCaptureCamera::grab(FrameBuffer& buf, FrameInfo& info) noexcept {
  try {
    const QuietOpenCv quiet;
    if (!impl_->cap) return rt::Status::error(rt::Reason::kNotConfigured);
    if (!impl_->pending) {
      if (!impl_->cap->read(impl_->frame) || impl_->frame.empty()) {
        if (device_) {
          error_ = "video device stopped delivering frames";
          return rt::Status::error(rt::Reason::kIoError);
        }
        error_ = "end of video file";
        if (declared_frames_ > 0 && static_cast<std::int64_t>(sequence_) < declared_frames_) {
          truncated_ = true;
          error_ = "truncated: the file ended after " + std::to_string(sequence_) + " of the " +
                   std::to_string(declared_frames_) + " frames its container declares";
        }
        return rt::Status::error(rt::Reason::kEndOfStream);
      }
    }
    impl_->pending = false;
    const cv::Mat& f = impl_->frame;
    if (f.cols != width_ || f.rows != height_ || f.type() != CV_8UC3) {
      error_ = "the stream changed to " + std::to_string(f.cols) + "x" + std::to_string(f.rows);
      return rt::Status::error(rt::Reason::kInvalidArgument);
    }
    buf.width = width_;
    buf.height = height_;
    if (buf.data == nullptr || buf.capacity < buf.bytes()) {
      error_ = "frame buffer too small";
      return rt::Status::error(rt::Reason::kInvalidArgument);
    }
    cv::Mat out(height_, width_, CV_8UC3, buf.data);
    cv::cvtColor(f, out, cv::COLOR_BGR2RGB);
    ++sequence_;
    info.sequence = sequence_;
    info.stamp_ns =
        device_ ? impl_->clock.now_ns()
                : static_cast<std::int64_t>(static_cast<double>(sequence_ - 1) / impl_->fps * 1e9);
    return rt::Status::ok();
  } catch (const std::exception& e) {
    error_ = e.what();
    return rt::Status::error(rt::Reason::kIoError);
  }
}

}  // namespace tissueq::hal::video
