#pragma once
// Frames of a test episode for people: each tracked frame with the IDPs and
// the tracked TTPs drawn in, streamed to episode.avi (MJPG) and kept small for
// frames.png, the paper's Fig. 3 strip from initialisation to completion.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tissueq/hal/camera.hpp"
#include "tissueq/rt/observation.hpp"

namespace cv {
class Mat;
}  // namespace cv

namespace tissueq::hal::video {
class VideoWriter;
}  // namespace tissueq::hal::video

namespace tissueq::cli {

class EpisodeFrames {
 public:
  // Opens the video on a temporary name next to `video` (renamed by finish()).
  // Throws std::runtime_error naming the file if it cannot be opened.
  EpisodeFrames(const std::filesystem::path& video, int width, int height,
                const std::array<std::array<double, 2>, 2>& idp_px, double fps = 5.0);
  ~EpisodeFrames();

  // Adds one frame (RGB) with its observation; `caption` is drawn on it.
  void add(const hal::FrameBuffer& frame, const rt::Observation& obs, const std::string& caption);
  // Closes the video, checks it (it reopens with as many frames as were
  // added: OpenCV's writer reports no write error, a full disk leaves a
  // truncated file), fsyncs it and renames it into place. Throws naming the
  // video when it is not whole (the temporary file is removed).
  void finish_video();
  // Writes the strip of `panels` frames (PNG, atomically). Throws.
  void write_strip(const std::filesystem::path& strip, int panels = 4) const;
  std::size_t count() const noexcept;

 private:
  std::filesystem::path video_;
  std::filesystem::path video_tmp_;
  std::unique_ptr<hal::video::VideoWriter> writer_;  // from hal::video::media()
  std::vector<cv::Mat> thumbs_;
  std::array<std::array<double, 2>, 2> idp_;
  bool finished_ = false;
};

}  // namespace tissueq::cli
