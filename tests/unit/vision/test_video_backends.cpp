// hal_video: the PNG-sequence and VideoCapture backends, their order, stamps,
// end of stream and every way of failing to open.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "tissueq/hal/video/image_sequence_camera.hpp"
#include "tissueq/hal/video/open_video_source.hpp"
#include "tissueq/hal/video/video_capture_camera.hpp"

using namespace tissueq;
using namespace tissueq::hal::video;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("tq_video_" + std::to_string(getpid()) + "_" + std::to_string(counter()++));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

// A BGR image whose pixel (0, 0) encodes `id` in its red channel.
cv::Mat tagged(int id, int w = 64, int h = 48) {
  cv::Mat m(h, w, CV_8UC3, cv::Scalar(10, 20, 0));
  m.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, static_cast<uchar>(id));
  return m;
}

}  // namespace

TEST(NaturalOrder, DigitRunsCompareByValue) {
  EXPECT_TRUE(natural_less("frame_2.png", "frame_10.png"));
  EXPECT_FALSE(natural_less("frame_10.png", "frame_2.png"));
  EXPECT_TRUE(natural_less("a.png", "b.png"));
  EXPECT_TRUE(natural_less("f007.png", "f8.png"));
  EXPECT_FALSE(natural_less("x1", "x1"));
  EXPECT_TRUE(natural_less("x1", "x1a"));
}

TEST(ImageSequenceCamera, DeliversInNaturalOrderAsRgbThenEnds) {
  TempDir d;
  for (int id : {10, 2, 1})
    cv::imwrite((d.path / ("frame_" + std::to_string(id) + ".png")).string(), tagged(id));
  std::ofstream(d.path / "notes.txt") << "not an image";
  ImageSequenceCamera cam;
  ASSERT_TRUE(cam.open(d.path.string(), 20.0).is_ok()) << cam.last_error();
  EXPECT_EQ(cam.size(), 3u);
  EXPECT_EQ(cam.width(), 64);
  EXPECT_EQ(cam.height(), 48);
  std::vector<std::uint8_t> px(64 * 48 * 3);
  const int expect[3] = {1, 2, 10};
  for (int k = 0; k < 3; ++k) {
    hal::FrameBuffer fb{px.data(), 0, 0, px.size()};
    hal::FrameInfo info;
    ASSERT_TRUE(cam.grab(fb, info).is_ok()) << cam.last_error();
    EXPECT_EQ(px[0], expect[k]) << "RGB: red first";
    EXPECT_EQ(px[2], 0);
    EXPECT_EQ(info.sequence, static_cast<std::uint64_t>(k) + 1);
    EXPECT_EQ(info.stamp_ns, k * 50'000'000LL) << "media time at 20 fps";
  }
  hal::FrameBuffer fb{px.data(), 0, 0, px.size()};
  hal::FrameInfo info;
  EXPECT_EQ(cam.grab(fb, info).reason, rt::Reason::kEndOfStream);
  EXPECT_EQ(cam.grab(fb, info).reason, rt::Reason::kEndOfStream) << "and stays ended";
}

TEST(ImageSequenceCamera, BadFoldersAndBadImages) {
  ImageSequenceCamera cam;
  EXPECT_EQ(cam.open("/nonexistent/folder").reason, rt::Reason::kIoError);
  EXPECT_NE(cam.last_error().find("not a folder"), std::string::npos);
  TempDir empty;
  EXPECT_EQ(cam.open(empty.path.string()).reason, rt::Reason::kIoError);
  EXPECT_NE(cam.last_error().find("no .png"), std::string::npos);
  hal::FrameBuffer fb;
  hal::FrameInfo info;
  EXPECT_EQ(cam.grab(fb, info).reason, rt::Reason::kNotConfigured);

  TempDir d;
  cv::imwrite((d.path / "a1.png").string(), tagged(1));
  std::ofstream(d.path / "a2.png") << "garbage, not a PNG";
  cv::imwrite((d.path / "a3.png").string(), tagged(3, 32, 24));  // another size
  cv::imwrite((d.path / "a4.png").string(), tagged(4));
  ASSERT_TRUE(cam.open(d.path.string()).is_ok());
  std::vector<std::uint8_t> px(64 * 48 * 3);
  fb = {px.data(), 0, 0, px.size()};
  EXPECT_TRUE(cam.grab(fb, info).is_ok());
  EXPECT_EQ(cam.grab(fb, info).reason, rt::Reason::kIoError) << "unreadable image";
  EXPECT_NE(cam.last_error().find("a2.png"), std::string::npos);
  EXPECT_TRUE(cam.grab(fb, info).is_ok()) << "a smaller image is delivered as it is";
  EXPECT_EQ(fb.width, 32);
  hal::FrameBuffer tiny{px.data(), 0, 0, 10};
  EXPECT_EQ(cam.grab(tiny, info).reason, rt::Reason::kInvalidArgument) << "buffer too small";
  EXPECT_EQ(cam.grab(fb, info).reason, rt::Reason::kEndOfStream);
}

// Grabs 64 x 48 frames until one fails, calling on_frame(pixels, info) for
// each; returns the failing grab's status.
template <typename F>
rt::Status grab_all(VideoCaptureCamera& cam, F&& on_frame) {
  std::vector<std::uint8_t> px(64 * 48 * 3);
  for (;;) {
    hal::FrameBuffer fb{px.data(), 0, 0, px.size()};
    hal::FrameInfo info;
    const rt::Status st = cam.grab(fb, info);
    if (!st.is_ok()) return st;
    on_frame(px, info);
  }
}

TEST(VideoCaptureCamera, ReadsAVideoFileThenEnds) {
  TempDir d;
  const std::string file = (d.path / "clip.avi").string();
  {
    cv::VideoWriter w(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened()) << "OpenCV cannot write MJPG AVI here";
    for (int k = 0; k < 5; ++k) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 40 * k + 20)));
  }
  VideoCaptureCamera cam;
  ASSERT_TRUE(cam.open(file).is_ok()) << cam.last_error();
  EXPECT_FALSE(cam.is_device());
  EXPECT_EQ(cam.width(), 64);
  int frames = 0;
  const rt::Status st =
      grab_all(cam, [&](const std::vector<std::uint8_t>& px, const hal::FrameInfo& info) {
        EXPECT_NEAR(px[0], 40 * frames + 20, 6) << "red channel first (JPEG is lossy)";
        EXPECT_EQ(info.sequence, static_cast<std::uint64_t>(frames) + 1);
        EXPECT_EQ(info.stamp_ns, frames * 40'000'000LL) << "media time at 25 fps";
        ++frames;
      });
  EXPECT_EQ(frames, 5);
  EXPECT_EQ(st.reason, rt::Reason::kEndOfStream);
  EXPECT_EQ(cam.declared_frames(), 5);
  EXPECT_FALSE(cam.truncated()) << cam.last_error();
}

// Issue 15: a cut .avi was tracked to "end of stream" as if whole. Its
// container still declares 60 frames; fewer arrive: truncated.
TEST(VideoCaptureCamera, ATruncatedFileSaysSo) {
  TempDir d;
  const std::string file = (d.path / "cut.avi").string();
  {
    cv::VideoWriter w(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    cv::Mat noise(48, 64, CV_8UC3);
    for (int k = 0; k < 60; ++k) {
      cv::randu(noise, 0, 255);
      w.write(noise);
    }
  }
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  VideoCaptureCamera cam;
  ASSERT_TRUE(cam.open(file).is_ok()) << cam.last_error();
  EXPECT_EQ(cam.declared_frames(), 60);
  int frames = 0;
  const rt::Status st =
      grab_all(cam, [&](const std::vector<std::uint8_t>&, const hal::FrameInfo&) { ++frames; });
  EXPECT_LT(frames, 60);
  EXPECT_EQ(st.reason, rt::Reason::kEndOfStream);
  EXPECT_TRUE(cam.truncated());
  EXPECT_NE(cam.last_error().find("truncated: the file ended after " + std::to_string(frames) +
                                  " of the 60 frames"),
            std::string::npos)
      << cam.last_error();
}

TEST(VideoCaptureCamera, SourcesThatDoNotOpen) {
  VideoCaptureCamera cam;
  EXPECT_EQ(cam.open("/dev/video99").reason, rt::Reason::kIoError);
  EXPECT_TRUE(cam.is_device());
  EXPECT_NE(cam.last_error().find("/dev/video99"), std::string::npos);
  hal::FrameBuffer fb;
  hal::FrameInfo info;
  EXPECT_EQ(cam.grab(fb, info).reason, rt::Reason::kNotConfigured);
  TempDir d;
  const std::string junk = (d.path / "junk.mp4").string();
  std::ofstream(junk) << "this is not a video";
  EXPECT_EQ(cam.open(junk).reason, rt::Reason::kIoError);
}

TEST(OpenVideoSource, PicksTheBackendAndExplainsFailures) {
  TempDir d;
  cv::imwrite((d.path / "f1.png").string(), tagged(1));
  OpenedSource s = open_video_source(d.path.string());
  ASSERT_NE(s.camera, nullptr) << s.error;
  EXPECT_EQ(s.kind, "images");
  s = open_video_source("/no/such/clip.avi");
  EXPECT_EQ(s.camera, nullptr);
  EXPECT_NE(s.error.find("no such file"), std::string::npos) << s.error;
  s = open_video_source("/dev/video99");
  EXPECT_EQ(s.camera, nullptr);
  EXPECT_EQ(s.kind, "device");
  EXPECT_FALSE(s.error.empty());
}
