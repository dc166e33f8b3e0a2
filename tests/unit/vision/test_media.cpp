// hal_video's media module (media.hpp): found beside the build tree, and its
// PNG, image and video calls give what OpenCV called directly gives.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "tissueq/hal/video/media.hpp"

using namespace tissueq::hal::video;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tq_media_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

cv::Mat pattern(int w, int h, int seed) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(x * 7 + seed), static_cast<uchar>(y * 13),
                    static_cast<uchar>((x + y + seed) * 3));
  return m;
}

}  // namespace

TEST(Media, LoadsTheModuleBesideTheBuildTree) {
  ASSERT_NE(media(), nullptr) << media_error();
  EXPECT_EQ(media_error(), "");
  EXPECT_EQ(media(), media());  // loaded once
}

TEST(Media, PngIsOpenCvsOwnAndReadsBack) {
  Media* m = media();
  ASSERT_NE(m, nullptr) << media_error();
  const cv::Mat img = pattern(37, 23, 5);
  std::vector<std::uint8_t> ours, direct;
  ASSERT_TRUE(m->encode(".png", img, ours));
  ASSERT_TRUE(cv::imencode(".png", img, direct));
  EXPECT_EQ(ours, direct);  // the same encoder, byte for byte
  const fs::path p = scratch("a.png");
  ASSERT_TRUE(cv::imwrite(p.string(), img));
  const cv::Mat back = m->read_image(p.string(), cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
  EXPECT_TRUE(m->read_image(scratch("missing.png").string(), cv::IMREAD_COLOR).empty());
  fs::remove_all(p.parent_path());
}

TEST(Media, VideoWrittenThroughItReadsBackWithItsFrameCount) {
  Media* m = media();
  ASSERT_NE(m, nullptr) << media_error();
  EXPECT_EQ(fourcc('M', 'J', 'P', 'G'), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'));
  const fs::path p = scratch("v.avi");
  {
    auto w = m->open_writer(p.string(), fourcc('M', 'J', 'P', 'G'), 5.0, cv::Size(64, 48), true);
    ASSERT_NE(w, nullptr);
    for (int k = 0; k < 4; ++k) w->write(pattern(64, 48, k * 40));
    w->release();
  }
  auto r = m->open_reader(p.string(), cv::CAP_OPENCV_MJPEG);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->get(cv::CAP_PROP_FRAME_COUNT), 4.0);
  cv::Mat f;
  int n = 0;
  while (r->read(f) && !f.empty()) {
    EXPECT_EQ(f.size(), cv::Size(64, 48));
    ++n;
  }
  EXPECT_EQ(n, 4);
  EXPECT_EQ(m->open_reader(scratch("none.avi").string(), cv::CAP_OPENCV_MJPEG), nullptr);
  EXPECT_EQ(m->open_writer("/nonexistent-dir/x.avi", fourcc('M', 'J', 'P', 'G'), 5.0,
                           cv::Size(64, 48), true),
            nullptr);
  fs::remove_all(p.parent_path());
}
