#pragma once
// One entry point for `--input`: a folder (PNG sequence), /dev/videoN (V4L2
// device) or a video file. Not real-time; never throws.
#include <memory>
#include <string>

#include "tissueq/hal/camera.hpp"

namespace tissueq::hal::video {

struct OpenedSource {
  std::unique_ptr<Camera> camera;  // null on failure
  std::string kind;                // "images", "device" or "file"
  std::string error;               // one line naming the source, on failure
};

OpenedSource open_video_source(const std::string& spec);

}  // namespace tissueq::hal::video
