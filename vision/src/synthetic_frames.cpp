#include "tissueq/vision/synthetic_frames.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tissueq::vision {

namespace {

constexpr int kShift = 8;  // sub-pixel bits of cv::circle / cv::fillConvexPoly
constexpr double kScale = 1 << kShift;

// OpenCV's anti-aliased drawing puts integer coordinates at pixel centres.
int fixed(double x) {
  return static_cast<int>(std::lround(x * kScale));
}

std::array<cv::Point2d, 4> bar_corners(const SyntheticBar& b) {
  const double a = b.angle_deg * CV_PI / 180.0;
  const double cu = std::cos(a), su = std::sin(a);
  const double hl = b.length / 2, hw = b.width / 2;
  std::array<cv::Point2d, 4> p{};
  const double s[4][2] = {{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}};
  for (int k = 0; k < 4; ++k) {
    p[static_cast<unsigned>(k)] = {b.u + s[k][0] * cu - s[k][1] * su,
                                   b.v + s[k][0] * su + s[k][1] * cu};
  }
  return p;
}

bool in_bar(const SyntheticBar& b, double u, double v) {
  const double a = b.angle_deg * CV_PI / 180.0;
  const double du = u - b.u, dv = v - b.v;
  const double along = du * std::cos(a) + dv * std::sin(a);
  const double across = -du * std::sin(a) + dv * std::cos(a);
  return std::abs(along) <= b.length / 2 && std::abs(across) <= b.width / 2;
}

}  // namespace

void draw_synthetic(const SyntheticFrame& f, cv::Mat& rgb) {
  // Tissue: pink with a slow shading and a faint texture, so the background is
  // neither uniform nor anywhere near the TTPs' green. Computed once per size.
  static thread_local cv::Mat tissue;
  if (tissue.cols != f.width || tissue.rows != f.height) {
    tissue.create(f.height, f.width, CV_8UC3);
    for (int y = 0; y < f.height; ++y) {
      auto* row = tissue.ptr<cv::Vec3b>(y);
      for (int x = 0; x < f.width; ++x) {
        const double shade = 0.85 + 0.15 * std::sin(x * 0.011) * std::cos(y * 0.013) +
                             0.04 * std::sin(x * 0.31 + y * 0.17);
        row[x] =
            cv::Vec3b(cv::saturate_cast<uchar>(205 * shade), cv::saturate_cast<uchar>(120 * shade),
                      cv::saturate_cast<uchar>(130 * shade));
      }
    }
  }
  tissue.copyTo(rgb);
  for (const SyntheticDisc& d : f.ttp) {
    cv::circle(rgb, cv::Point(fixed(d.u), fixed(d.v)), fixed(d.radius), cv::Scalar(40, 180, 60),
               cv::FILLED, cv::LINE_AA, kShift);
  }
  for (const SyntheticBar& b : f.bars) {
    const auto c = bar_corners(b);
    cv::Point pts[4];
    for (int k = 0; k < 4; ++k)
      pts[k] =
          cv::Point(fixed(c[static_cast<unsigned>(k)].x), fixed(c[static_cast<unsigned>(k)].y));
    cv::fillConvexPoly(rgb, pts, 4, cv::Scalar(128, 128, 128), cv::LINE_AA, kShift);
  }
  if (f.optics_blur_sigma > 0) cv::GaussianBlur(rgb, rgb, cv::Size(0, 0), f.optics_blur_sigma);
  if (f.brightness != 1.0 || f.noise_sigma > 0) {
    static thread_local cv::Mat work;
    static thread_local cv::Mat noise;
    rgb.convertTo(work, CV_32FC3, f.brightness);
    if (f.noise_sigma > 0) {
      cv::RNG rng(f.seed);
      noise.create(work.size(), CV_32FC3);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, f.noise_sigma);
      work += noise;
    }
    work.convertTo(rgb, CV_8UC3);
  }
}

double covered_fraction(const SyntheticDisc& d, const std::vector<SyntheticBar>& bars) {
  const double step = 0.05;
  long inside = 0, covered = 0;
  for (double y = -d.radius; y <= d.radius; y += step) {
    for (double x = -d.radius; x <= d.radius; x += step) {
      if (x * x + y * y > d.radius * d.radius) continue;
      ++inside;
      for (const SyntheticBar& b : bars) {
        if (in_bar(b, d.u + x, d.v + y)) {
          ++covered;
          break;
        }
      }
    }
  }
  return inside > 0 ? static_cast<double>(covered) / static_cast<double>(inside) : 0.0;
}

}  // namespace tissueq::vision
