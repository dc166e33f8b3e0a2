#pragma once
// PNG encoding with libpng, with OpenCV's own settings (cv::imencode(".png")
// with no parameters: filter SUB, zlib level 1, Z_RLE), so the bytes are the
// ones cv::imencode writes (tests/unit/apps/test_png.cpp) without loading
// OpenCV's imgcodecs and the ~110 shared objects behind it: a training run
// writes its plots and never loads them (docs/simulation.md, "Start-up").
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tissueq::apps {

// img: CV_8UC1 (grey), CV_8UC3 (BGR) or CV_8UC4 (BGRA), as OpenCV stores
// them. true with the file's bytes in out; false with a one-line reason in
// *error (another depth or channel count, an empty image, libpng's message).
bool encode_png(const cv::Mat& img, std::vector<std::uint8_t>& out, std::string* error) noexcept;

}  // namespace tissueq::apps
