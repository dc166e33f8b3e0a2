#include "tissueq/vision/bare_pipeline.hpp"

#include <opencv2/imgproc.hpp>

namespace tissueq::vision {

int BarePipeline::run(const cv::Mat& rgb, const TrackerConfig& cfg, const SearchRect* rects,
                      int n) {
  blurred.create(rgb.size(), CV_8UC3);
  hsv.create(rgb.size(), CV_8UC3);
  mask.create(rgb.size(), CV_8UC1);
  occluder.create(rgb.size(), CV_8UC1);
  const cv::Scalar lo(cfg.hsv.low[0], cfg.hsv.low[1], cfg.hsv.low[2]);
  const cv::Scalar hi(cfg.hsv.high[0], cfg.hsv.high[1], cfg.hsv.high[2]);
  const cv::Scalar olo(cfg.occluder.low[0], cfg.occluder.low[1], cfg.occluder.low[2]);
  const cv::Scalar ohi(cfg.occluder.high[0], cfg.occluder.high[1], cfg.occluder.high[2]);
  int total = 0;
  for (int k = 0; k < n; ++k) {
    const cv::Rect r(rects[k].x, rects[k].y, rects[k].width, rects[k].height);
    cv::Mat blur_roi = blurred(r);
    cv::Mat hsv_roi = hsv(r);
    cv::Mat mask_roi = mask(r);
    cv::GaussianBlur(rgb(r), blur_roi, cv::Size(cfg.blur_kernel, cfg.blur_kernel), cfg.blur_sigma,
                     cfg.blur_sigma, cv::BORDER_REPLICATE);
    cv::cvtColor(blur_roi, hsv_roi, cv::COLOR_RGB2HSV);
    cv::inRange(hsv_roi, lo, hi, mask_roi);
    if (cfg.detect_occluders) {
      cv::Mat occ_roi = occluder(r);
      cv::inRange(hsv_roi, olo, ohi, occ_roi);
    }
    cv::findContours(mask_roi, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE,
                     cv::Point(r.x, r.y));
    for (const auto& c : contours) {
      const cv::Moments m = cv::moments(c);
      cv::Point2f centre;
      float radius = 0;
      cv::minEnclosingCircle(c, centre, radius);
      const cv::Rect box = cv::boundingRect(c);
      sink += m.m00 + centre.x + radius + box.x;
    }
    total += static_cast<int>(contours.size());
  }
  return total;
}

}  // namespace tissueq::vision
