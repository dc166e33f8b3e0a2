#include "tissueq/hal/video/image_sequence_camera.hpp"

#include <algorithm>
#include <cctype>
#include <exception>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>  // cv::IMREAD_* only: the reads go through media()
#include <opencv2/imgproc.hpp>

#include "tissueq/hal/video/media.hpp"

namespace tissueq::hal::video {

namespace fs = std::filesystem;

bool natural_less(const std::string& a, const std::string& b) noexcept {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const auto ca = static_cast<unsigned char>(a[i]);
    const auto cb = static_cast<unsigned char>(b[j]);
    if (std::isdigit(ca) && std::isdigit(cb)) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare the runs by value: strip leading zeros, then length, then digits.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
    } else {
      if (ca != cb) return ca < cb;
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

rt::Status ImageSequenceCamera::open(const std::string& dir, double fps) noexcept {
  try {
    files_.clear();
    next_ = 0;
    width_ = height_ = 0;
    fps_ = fps > 0.0 ? fps : 30.0;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      error_ = dir + ": not a folder";
      return rt::Status::error(rt::Reason::kIoError);
    }
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (e.is_regular_file() && ext == ".png") files_.push_back(e.path().string());
    }
    if (ec) {
      error_ = dir + ": " + ec.message();
      return rt::Status::error(rt::Reason::kIoError);
    }
    if (files_.empty()) {
      error_ = dir + ": no .png images";
      return rt::Status::error(rt::Reason::kIoError);
    }
    std::sort(files_.begin(), files_.end(), natural_less);
    Media* m = media();
    if (m == nullptr) {
      error_ = dir + ": " + media_error();
      return rt::Status::error(rt::Reason::kUnsupported);
    }
    const cv::Mat first = m->read_image(files_.front(), cv::IMREAD_COLOR);
    if (first.empty()) {
      error_ = files_.front() + ": cannot read the image";
      return rt::Status::error(rt::Reason::kIoError);
    }
    width_ = first.cols;
    height_ = first.rows;
    error_.clear();
    return rt::Status::ok();
  } catch (const std::exception& e) {
    error_ = dir + ": " + e.what();
    return rt::Status::error(rt::Reason::kIoError);
  }
}

rt::Status ImageSequenceCamera::grab(FrameBuffer& buf, FrameInfo& info) noexcept {
  try {
    if (width_ == 0) return rt::Status::error(rt::Reason::kNotConfigured);
    if (next_ >= files_.size()) {
      error_ = "end of the image sequence";
      return rt::Status::error(rt::Reason::kEndOfStream);
    }
    const std::size_t index = next_++;
    current_ = files_[index];
    const cv::Mat img = media()->read_image(current_, cv::IMREAD_COLOR);  // loaded by open()
    if (img.empty()) {
      error_ = current_ + ": cannot read the image";
      return rt::Status::error(rt::Reason::kIoError);
    }
    buf.width = img.cols;
    buf.height = img.rows;
    if (buf.data == nullptr || buf.capacity < buf.bytes()) {
      error_ = current_ + ": " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
               " does not fit the frame buffer";
      return rt::Status::error(rt::Reason::kInvalidArgument);
    }
    cv::Mat out(img.rows, img.cols, CV_8UC3, buf.data);
    cv::cvtColor(img, out, cv::COLOR_BGR2RGB);
    info.sequence = index + 1;
    info.stamp_ns = static_cast<std::int64_t>(static_cast<double>(index) / fps_ * 1e9);
    return rt::Status::ok();
  } catch (const std::exception& e) {
    error_ = current_ + ": " + e.what();
    return rt::Status::error(rt::Reason::kIoError);
  }
}

}  // namespace tissueq::hal::video
