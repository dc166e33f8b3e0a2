#include "tissueq/apps/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/png.hpp"

namespace tissueq::apps {

namespace {

constexpr int kLeft = 90;
constexpr int kRight = 30;
constexpr int kTop = 50;
constexpr int kBottom = 60;
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);

std::string fmt(double v) {
  char buf[32];
  if (v != 0 && (std::fabs(v) < 1e-3 || std::fabs(v) >= 1e5)) {
    std::snprintf(buf, sizeof(buf), "%.1e", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%g", v);
  }
  return buf;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5, bool center = false,
          bool right = false) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
  if (center) at.x -= sz.width / 2;
  if (right) at.x -= sz.width;
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::fabs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

namespace {

// The data range of a chart and its mapping onto the image's plot area.
struct Frame {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // y in plot units (log10 for log_y)
  bool log_y = false;
  int pw = 0, ph = 0;  // plot area size, pixels
  double ty(double y) const { return log_y ? std::log10(std::max(y, 1e-12)) : y; }
  int px(double x) const {
    return kLeft + static_cast<int>(std::lround((x - x0) / (x1 - x0) * pw));
  }
  int pyt(double t) const {  // t in plot units
    return kTop + ph - static_cast<int>(std::lround((t - y0) / (y1 - y0) * ph));
  }
  int py(double y) const { return pyt(ty(y)); }
};

Frame frame_of(const Chart& c, const std::filesystem::path& path) {
  Frame f;
  f.log_y = c.log_y;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : c.series) {
    if (s.x.size() != s.y.size())
      throw std::runtime_error(path.string() + ": series '" + s.label +
                               "' has x/y of different lengths");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double hw = s.style == Series::Style::kBars ? s.bar_width / 2 : 0.0;
      x0 = std::min(x0, s.x[i] - hw);
      x1 = std::max(x1, s.x[i] + hw);
      y0 = std::min(y0, f.ty(s.y[i]));
      y1 = std::max(y1, f.ty(s.y[i]));
      if (s.style == Series::Style::kBars && !c.log_y) y0 = std::min(y0, 0.0);
    }
  }
  for (const auto& h : c.hlines) {
    y0 = std::min(y0, f.ty(h.y));
    y1 = std::max(y1, f.ty(h.y));
  }
  if (!std::isfinite(x0) || !std::isfinite(y0))
    throw std::runtime_error(path.string() + ": nothing to plot");
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1;
  const double pad = (y1 - y0) * 0.05;
  y1 += pad;
  if (!(c.log_y) && y0 != 0.0) y0 -= pad;
  f.x0 = x0;
  f.x1 = x1;
  f.y0 = y0;
  f.y1 = y1;
  f.pw = c.width - kLeft - kRight;
  f.ph = c.height - kTop - kBottom;
  return f;
}

void draw_axes(cv::Mat& img, const Chart& c, const Frame& f) {
  for (double t : nice_ticks(f.x0, f.x1)) {
    cv::line(img, {f.px(t), kTop}, {f.px(t), kTop + f.ph}, kGrid, 1);
    text(img, fmt(t), {f.px(t), kTop + f.ph + 20}, 0.45, true);
  }
  for (double t : nice_ticks(f.y0, f.y1)) {
    cv::line(img, {kLeft, f.pyt(t)}, {kLeft + f.pw, f.pyt(t)}, kGrid, 1);
    text(img, c.log_y ? fmt(std::pow(10.0, t)) : fmt(t), {kLeft - 8, f.pyt(t) + 5}, 0.45, false,
         true);
  }
  cv::rectangle(img, {kLeft, kTop}, {kLeft + f.pw, kTop + f.ph}, kInk, 1);
}

void draw_series(cv::Mat& img, const Chart& c, const Frame& f) {
  for (const Series& s : c.series) {
    const cv::Scalar col(s.b, s.g, s.r);
    if (s.style == Series::Style::kBars) {
      cv::Mat overlay = img.clone();
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        const int xa = f.px(s.x[i] - s.bar_width / 2), xb = f.px(s.x[i] + s.bar_width / 2);
        const int base = c.log_y ? kTop + f.ph : f.py(0.0);
        cv::rectangle(overlay, {xa + 1, f.py(s.y[i])}, {xb - 1, base}, col, cv::FILLED);
      }
      cv::addWeighted(overlay, 0.35, img, 0.65, 0, img);
    } else {
      std::vector<cv::Point> pts;
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (std::isfinite(s.y[i])) pts.emplace_back(f.px(s.x[i]), f.py(s.y[i]));
      }
      if (s.style == Series::Style::kLine && pts.size() > 1) {
        cv::polylines(img, pts, false, col, 1, cv::LINE_AA);
      } else {
        for (const auto& p : pts) cv::circle(img, p, 2, col, cv::FILLED, cv::LINE_AA);
      }
    }
  }
  for (const auto& h : c.hlines) {
    const cv::Scalar col(h.b, h.g, h.r);
    for (int x = kLeft; x < kLeft + f.pw; x += 12)
      cv::line(img, {x, f.py(h.y)}, {std::min(x + 6, kLeft + f.pw), f.py(h.y)}, col, 1);
  }
}

void draw_labels(cv::Mat& img, const Chart& c, const Frame& f) {
  text(img, c.title, {c.width / 2, 30}, 0.65, true);
  text(img, c.x_label, {kLeft + f.pw / 2, c.height - 15}, 0.5, true);
  // Y label: drawn horizontally above the axis (OpenCV has no rotated text).
  text(img, c.y_label, {10, kTop - 12}, 0.5);
  int ly = kTop + 18;
  auto legend = [&](const std::string& label, const cv::Scalar& col) {
    if (label.empty()) return;
    cv::line(img, {kLeft + f.pw - 190, ly - 4}, {kLeft + f.pw - 165, ly - 4}, col, 3);
    text(img, label, {kLeft + f.pw - 158, ly}, 0.45);
    ly += 18;
  };
  for (const Series& s : c.series) legend(s.label, cv::Scalar(s.b, s.g, s.r));
  for (const auto& h : c.hlines) legend(h.label, cv::Scalar(h.b, h.g, h.r));
}

}  // namespace

void write_png_atomic(const cv::Mat& img, const std::filesystem::path& path) {
  std::vector<std::uint8_t> png;
  std::string why;
  if (!encode_png(img, png, &why))
    throw std::runtime_error(path.string() + ": cannot encode PNG: " + why);
  // Written whole or not at all: write_file_atomic checks the last flush, the
  // fsync and the close (cv::imwrite reported success on a full disk).
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

void write_chart_png(const Chart& c, const std::filesystem::path& path) {
  const Frame f = frame_of(c, path);
  cv::Mat img(c.height, c.width, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_axes(img, c, f);
  draw_series(img, c, f);
  draw_labels(img, c, f);
  write_png_atomic(img, path);
}

}  // namespace tissueq::apps
