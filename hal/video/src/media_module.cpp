// libtissueq_media.so: media.hpp's Media over OpenCV's imgcodecs and videoio.
// Loaded with dlopen by media_loader.cpp; it links only OpenCV.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "tissueq/hal/video/media.hpp"

namespace tissueq::hal::video {

namespace {

class CvReader final : public VideoReader {
 public:
  bool open(const std::string& source, int api) {
    return cap_.open(source, api) && cap_.isOpened();
  }
  bool read(cv::Mat& frame) override { return cap_.read(frame); }
  double get(int property) const override { return cap_.get(property); }
  void release() override { cap_.release(); }

 private:
  cv::VideoCapture cap_;
};

class CvWriter final : public VideoWriter {
 public:
  bool open(const std::string& path, int fourcc, double fps, cv::Size size, bool color) {
    return writer_.open(path, fourcc, fps, size, color) && writer_.isOpened();
  }
  void write(const cv::Mat& frame) override { writer_.write(frame); }
  void release() override { writer_.release(); }

 private:
  cv::VideoWriter writer_;
};

class CvMedia final : public Media {
 public:
  bool encode(const std::string& ext, const cv::Mat& image,
              std::vector<std::uint8_t>& out) override {
    return cv::imencode(ext, image, out);
  }
  cv::Mat read_image(const std::string& path, int flags) override {
    return cv::imread(path, flags);
  }
  std::unique_ptr<VideoReader> open_reader(const std::string& source, int api) override {
    auto r = std::make_unique<CvReader>();
    if (!r->open(source, api)) return nullptr;
    return r;
  }
  std::unique_ptr<VideoWriter> open_writer(const std::string& path, int fourcc, double fps,
                                           cv::Size size, bool color) override {
    auto w = std::make_unique<CvWriter>();
    if (!w->open(path, fourcc, fps, size, color)) return nullptr;
    return w;
  }
};

}  // namespace

}  // namespace tissueq::hal::video

extern "C" __attribute__((visibility("default"))) tissueq::hal::video::Media* tissueq_media_v1() {
  static tissueq::hal::video::CvMedia media;
  return &media;
}
