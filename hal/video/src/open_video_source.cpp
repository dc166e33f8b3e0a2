#include "tissueq/hal/video/open_video_source.hpp"

#include <filesystem>

#include "tissueq/hal/video/image_sequence_camera.hpp"
#include "tissueq/hal/video/video_capture_camera.hpp"

namespace tissueq::hal::video {

OpenedSource open_video_source(const std::string& spec) {
  OpenedSource r;
  std::error_code ec;
  if (std::filesystem::is_directory(spec, ec)) {
    auto cam = std::make_unique<ImageSequenceCamera>();
    r.kind = "images";
    if (cam->open(spec).is_ok()) {
      r.camera = std::move(cam);
    } else {
      r.error = cam->last_error();
    }
    return r;
  }
  auto cam = std::make_unique<VideoCaptureCamera>();
  r.kind = spec.rfind("/dev/video", 0) == 0 ? "device" : "file";
  if (r.kind == "file" && !std::filesystem::exists(spec, ec)) {
    r.error = spec + ": no such file or folder";
    return r;
  }
  if (cam->open(spec).is_ok()) {
    r.camera = std::move(cam);
  } else {
    r.error = cam->last_error();
  }
  return r;
}

}  // namespace tissueq::hal::video
