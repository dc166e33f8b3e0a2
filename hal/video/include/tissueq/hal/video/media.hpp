#pragma once
// Image files and video streams through OpenCV's imgcodecs and videoio, from
// a module (libtissueq_media.so) loaded on first use. Those two libraries pull
// in about 215 more shared objects (GStreamer, FFmpeg, GDAL, GDCM, libjxl, ...)
// whose loading and static initialisers cost ~0.17 s at every process start
// (docs/simulation.md, "Start-up"); a program that never reads or writes an
// image or a video (training, a CAN run with the simulated camera) now never
// loads them.
//
// Where the module is looked for, in this order, the first that exists wins:
//   1. $TISSUEQ_MEDIA_MODULE, when set (that file only: no fallback);
//   2. <directory of the running executable>/../lib/tissueq/libtissueq_media.so
//      (the build tree: build/bin and build/tests; an install with lib/);
//   3. <the configured install libdir>/tissueq/libtissueq_media.so.
//
// Threads: media() may be called from any thread (loaded once); the objects
// it returns are used by one thread at a time. Not real-time: it loads a
// library, allocates and may throw (OpenCV's exceptions pass through, as when
// OpenCV was called directly).
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tissueq::hal::video {

// cv::VideoCapture's part that tissueq uses.
class VideoReader {
 public:
  virtual ~VideoReader() = default;
  // The next frame (BGR, as decoded); false at the end or on a read error.
  virtual bool read(cv::Mat& frame) = 0;
  // cv::VideoCapture::get (cv::CAP_PROP_*); 0 when the backend does not know.
  virtual double get(int property) const = 0;
  virtual void release() = 0;
};

// cv::VideoWriter's part that tissueq uses.
class VideoWriter {
 public:
  virtual ~VideoWriter() = default;
  virtual void write(const cv::Mat& frame) = 0;
  virtual void release() = 0;
};

class Media {
 public:
  virtual ~Media() = default;
  // cv::imencode: ext is ".png", ".jpg", ...; false when OpenCV refuses.
  virtual bool encode(const std::string& ext, const cv::Mat& image,
                      std::vector<std::uint8_t>& out) = 0;
  // cv::imread; an empty Mat when the file cannot be read or decoded.
  virtual cv::Mat read_image(const std::string& path, int flags) = 0;
  // cv::VideoCapture::open(source, api) (api: cv::CAP_*); nullptr when it did
  // not open.
  virtual std::unique_ptr<VideoReader> open_reader(const std::string& source, int api) = 0;
  // cv::VideoWriter::open; nullptr when it did not open.
  virtual std::unique_ptr<VideoWriter> open_writer(const std::string& path, int fourcc, double fps,
                                                   cv::Size size, bool color) = 0;
};

// The module's Media, loading it on the first call (later calls return the
// same object, or nullptr again without retrying). nullptr when it cannot be
// loaded: media_error() then names every path tried and why it failed.
Media* media() noexcept;
// "" after a successful load; else one line for the user.
const std::string& media_error() noexcept;

// cv::VideoWriter::fourcc without linking videoio.
constexpr int fourcc(char a, char b, char c, char d) noexcept {
  return (a & 255) | ((b & 255) << 8) | ((c & 255) << 16) | ((d & 255) << 24);
}

// The module's entry point (a C name: looked up with dlsym). Bump the number
// when Media changes: an older module is then refused, not misused.
inline constexpr const char* kMediaEntryPoint = "tissueq_media_v1";

}  // namespace tissueq::hal::video
