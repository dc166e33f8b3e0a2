// apps::encode_png (libpng with OpenCV's settings): the very bytes
// cv::imencode(".png") writes, for grey, BGR, BGRA and sub-matrix images, and
// one-line refusals for what it cannot write.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "tissueq/apps/png.hpp"

using tissueq::apps::encode_png;

namespace {

cv::Mat noise(int rows, int cols, int type, int seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

std::vector<std::uint8_t> opencv_png(const cv::Mat& m) {
  std::vector<std::uint8_t> out;
  EXPECT_TRUE(cv::imencode(".png", m, out));
  return out;
}

}  // namespace

TEST(Png, BytesAreOpenCvsForEveryLayout) {
  cv::Mat chart(540, 960, CV_8UC3, cv::Scalar(255, 255, 255));  // a plot: mostly flat
  cv::line(chart, {90, 480}, {930, 50}, cv::Scalar(200, 60, 20), 2, cv::LINE_AA);
  const cv::Mat big = noise(61, 83, CV_8UC3, 3);
  for (const cv::Mat& m :
       {noise(17, 29, CV_8UC1, 1), noise(17, 29, CV_8UC3, 2), noise(9, 5, CV_8UC4, 4), chart,
        big(cv::Rect(7, 5, 40, 31)), cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3))}) {
    std::vector<std::uint8_t> ours;
    std::string why;
    ASSERT_TRUE(encode_png(m, ours, &why)) << why;
    EXPECT_EQ(ours, opencv_png(m)) << m.cols << "x" << m.rows << "x" << m.channels();
    const cv::Mat back = cv::imdecode(ours, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.size(), m.size());
    EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0);
  }
}

TEST(Png, RefusesWhatItCannotWrite) {
  std::vector<std::uint8_t> out;
  std::string why;
  EXPECT_FALSE(encode_png(cv::Mat(), out, &why));
  EXPECT_EQ(why, "empty image");
  EXPECT_FALSE(encode_png(cv::Mat(4, 4, CV_16UC3), out, &why));
  EXPECT_EQ(why, "not 8 bits per channel");
  EXPECT_FALSE(encode_png(cv::Mat(4, 4, CV_8UC2), out, &why));
  EXPECT_EQ(why, "not 1, 3 or 4 channels");
  EXPECT_FALSE(encode_png(cv::Mat(), out, nullptr));  // no message wanted
}
