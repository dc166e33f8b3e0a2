#include "tissueq/hal/video/video_capture_camera.hpp"

#include <cstring>
#include <exception>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tissueq/rt/clock.hpp"

namespace tissueq::hal::video {

struct VideoCaptureCamera::Impl {
  cv::VideoCapture cap;
  cv::Mat frame;         // as decoded (BGR)
  bool pending = false;  // the frame read by open() is still to be delivered
  double fps = 30.0;
  rt::MonotonicClock clock;
};

VideoCaptureCamera::VideoCaptureCamera() : impl_(std::make_unique<Impl>()) {}
VideoCaptureCamera::~VideoCaptureCamera() = default;

rt::Status VideoCaptureCamera::open(const std::string& source) noexcept {
  try {
    device_ = source.rfind("/dev/video", 0) == 0;
    width_ = height_ = 0;
    sequence_ = 0;
    const bool ok = device_ ? impl_->cap.open(source, cv::CAP_V4L2) : impl_->cap.open(source);
    if (!ok || !impl_->cap.isOpened()) {
      error_ = source + ": cannot open " + (device_ ? "the video device" : "the video file");
      return rt::Status::error(rt::Reason::kIoError);
    }
    if (!impl_->cap.read(impl_->frame) || impl_->frame.empty()) {
      error_ = source + ": opened but delivered no frame";
      impl_->cap.release();
      return rt::Status::error(rt::Reason::kIoError);
    }
    const double fps = impl_->cap.get(cv::CAP_PROP_FPS);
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
    if (!impl_->cap.isOpened()) return rt::Status::error(rt::Reason::kNotConfigured);
    if (!impl_->pending) {
      if (!impl_->cap.read(impl_->frame) || impl_->frame.empty()) {
        if (device_) {
          error_ = "video device stopped delivering frames";
          return rt::Status::error(rt::Reason::kIoError);
        }
        error_ = "end of video file";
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
