#include "episode_frames.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>  // cv::CAP_* constants only: the calls go through media()
#include <stdexcept>

#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/plot.hpp"
#include "tissueq/hal/video/media.hpp"

namespace tissueq::cli {

namespace {
const cv::Scalar kIdpColour(0, 0, 0);        // black, as the paper's IDPs
const cv::Scalar kTtpColour(0, 200, 255);    // amber cross on the green marker
const cv::Scalar kInvalidColour(0, 0, 255);  // red: TTP invalid this frame

// "" when `path` is a whole video of `frames` frames, flushed to disk; else why not.
std::string check_video(const std::filesystem::path& path, long frames) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return std::string("video not written: ") + std::strerror(errno);
  const bool synced = ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!synced) return std::string("write failed: ") + std::strerror(err);
  // Read back with OpenCV's own MJPEG/AVI reader (the writer's format),
  // silently: a damaged file must be our one line, not GStreamer's five.
  // (The AVI parser also prints to stderr itself: fd 2 goes to /dev/null meanwhile.)
  const auto level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int null = ::open("/dev/null", O_WRONLY);
  if (saved >= 0 && null >= 0) ::dup2(null, 2);
  if (null >= 0) ::close(null);
  long n = -1;
  try {
    // media() is loaded: the writer came from it.
    if (auto cap = hal::video::media()->open_reader(path.string(), cv::CAP_OPENCV_MJPEG)) {
      n = std::lround(cap->get(cv::CAP_PROP_FRAME_COUNT));
      cap->release();
    }
  } catch (const cv::Exception&) {
    n = -1;
  }
  std::fflush(stderr);
  if (saved >= 0) {
    ::dup2(saved, 2);
    ::close(saved);
  }
  cv::utils::logging::setLogLevel(level);
  if (n < 0) return "write failed: the closed video cannot be read back (disk full?)";
  if (n != frames)
    return "write failed: the closed video has " + std::to_string(n) + " of " +
           std::to_string(frames) + " frames (disk full?)";
  return {};
}
}  // namespace

EpisodeFrames::EpisodeFrames(const std::filesystem::path& video, int width, int height,
                             const std::array<std::array<double, 2>, 2>& idp_px, double fps)
    : video_(video), video_tmp_(apps::temp_path_for(video)), idp_(idp_px) {
  hal::video::Media* media = hal::video::media();
  if (media == nullptr) throw std::runtime_error(video.string() + ": " + hal::video::media_error());
  try {
    writer_ = media->open_writer(video_tmp_.string(), hal::video::fourcc('M', 'J', 'P', 'G'), fps,
                                 cv::Size(width, height), true);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(video.string() + ": cannot open the video writer: " + e.what());
  }
  if (!writer_) throw std::runtime_error(video.string() + ": cannot open the video writer (MJPG)");
}

EpisodeFrames::~EpisodeFrames() {
  if (!finished_ && writer_) {
    writer_->release();
    std::error_code ec;
    std::filesystem::remove(video_tmp_, ec);  // never leave a partial video as if whole
  }
}

void EpisodeFrames::add(const hal::FrameBuffer& frame, const rt::Observation& obs,
                        const std::string& caption) {
  const cv::Mat rgb(frame.height, frame.width, CV_8UC3, frame.data);
  cv::Mat img;
  cv::cvtColor(rgb, img, cv::COLOR_RGB2BGR);
  for (int k = 0; k < 2; ++k) {
    const cv::Point d(static_cast<int>(std::lround(idp_[k][0])),
                      static_cast<int>(std::lround(idp_[k][1])));
    cv::circle(img, d, 7, kIdpColour, 2, cv::LINE_AA);
    char dlabel[8];
    std::snprintf(dlabel, sizeof(dlabel), "D%d", k + 1);
    cv::putText(img, dlabel, d + cv::Point(9, -9), cv::FONT_HERSHEY_SIMPLEX, 0.5, kIdpColour, 1,
                cv::LINE_AA);
    const auto& t = obs.ttp[static_cast<std::size_t>(k)];
    const cv::Point p(static_cast<int>(std::lround(t.u)), static_cast<int>(std::lround(t.v)));
    const cv::Scalar col = t.valid ? kTtpColour : kInvalidColour;
    cv::drawMarker(img, p, col, cv::MARKER_CROSS, 14, 2, cv::LINE_AA);
    char label[8];
    std::snprintf(label, sizeof(label), "T%d%s", k + 1, t.valid ? "" : "?");
    cv::putText(img, label, p + cv::Point(9, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, col, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, {0, 0}, {img.cols, 26}, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::putText(img, caption, {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(30, 30, 30), 1,
              cv::LINE_AA);
  writer_->write(img);
  cv::Mat small;
  cv::resize(img, small, cv::Size(img.cols / 2, img.rows / 2), 0, 0, cv::INTER_AREA);
  thumbs_.push_back(small);
}

void EpisodeFrames::finish_video() {
  writer_->release();
  finished_ = true;
  const std::string why = check_video(video_tmp_, static_cast<long>(thumbs_.size()));
  if (!why.empty()) {
    std::error_code ec;
    std::filesystem::remove(video_tmp_, ec);
    throw std::runtime_error(video_.string() + ": " + why);
  }
  apps::commit_atomic(video_tmp_, video_);
}

void EpisodeFrames::write_strip(const std::filesystem::path& strip, int panels) const {
  if (thumbs_.empty()) return;
  std::vector<cv::Mat> chosen;
  const int n = static_cast<int>(thumbs_.size());
  const int k = std::min(panels, n);
  for (int i = 0; i < k; ++i) {
    const int idx =
        k == 1 ? n - 1 : static_cast<int>(std::lround(static_cast<double>(i) * (n - 1) / (k - 1)));
    cv::Mat panel = thumbs_[static_cast<std::size_t>(idx)].clone();
    const char label = static_cast<char>('a' + i);
    cv::putText(panel, std::string("(") + label + ")", {8, panel.rows - 10},
                cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(30, 30, 30), 2, cv::LINE_AA);
    chosen.push_back(panel);
  }
  cv::Mat out;
  cv::hconcat(chosen, out);
  apps::write_png_atomic(out, strip);
}

}  // namespace tissueq::cli

namespace tissueq::cli {
std::size_t EpisodeFrames::count() const noexcept {
  return thumbs_.size();
}
}  // namespace tissueq::cli
