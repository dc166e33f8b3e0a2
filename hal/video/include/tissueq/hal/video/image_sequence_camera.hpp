#pragma once
// hal::Camera over a folder of PNG images, delivered in natural order of their
// names (frame_2.png before frame_10.png), for replaying recorded video. Stamps
// are media time: index / fps. The first image fixes width()/height(); a later
// image of another size is delivered as it is (the tracker refuses it). An image
// that cannot be read is error(kIoError) and is skipped. Not real-time; never throws.
#include <cstdint>
#include <string>
#include <vector>

#include "tissueq/hal/camera.hpp"

namespace tissueq::hal::video {

class ImageSequenceCamera final : public Camera {
 public:
  // ok; error(kIoError) when `dir` is not a readable folder, holds no .png file,
  // or its first image cannot be read (message in last_error()).
  rt::Status open(const std::string& dir, double fps = 30.0) noexcept;

  int width() const noexcept override { return width_; }
  int height() const noexcept override { return height_; }
  // ok / error(kInvalidArgument: buffer too small) / error(kIoError: this image is
  // unreadable; the next grab moves on) / error(kEndOfStream) / error(kNotConfigured).
  rt::Status grab(FrameBuffer& buf, FrameInfo& info) noexcept override;

  std::size_t size() const noexcept { return files_.size(); }
  // Path of the image the last grab() delivered (or failed on).
  const std::string& current_file() const noexcept { return current_; }
  const std::string& last_error() const noexcept { return error_; }

 private:
  std::vector<std::string> files_;
  std::size_t next_ = 0;
  double fps_ = 30.0;
  int width_ = 0;
  int height_ = 0;
  std::string current_;
  std::string error_;
};

// Natural order: digit runs compare by value ("f2" < "f10").
bool natural_less(const std::string& a, const std::string& b) noexcept;

}  // namespace tissueq::hal::video
