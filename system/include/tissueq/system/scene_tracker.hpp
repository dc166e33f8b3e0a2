#pragma once
// `tissueq track --scene F`'s tracker settings: the scene (loaded and checked
// as by load_scene) gives camera.resolution and the TTPs' initial positions
// (their projections at rest: video recorded from the scene starts at rest);
// its optional top-level `vision:` section (docs/vision.md) tunes the rest,
// read by the same field reader, so a typo, a duplicate key or a bad value
// there is one line "file:line: vision.field: what" like anywhere else.
// Not real-time: allocates and throws ConfigError.
#include <string>

#include "tissueq/system/config_error.hpp"
#include "tissueq/vision/tracker_config.hpp"

namespace tissueq::system {

vision::TrackerConfig load_scene_tracker(const std::string& path);
vision::TrackerConfig parse_scene_tracker(const std::string& yaml_text, const std::string& source);

}  // namespace tissueq::system
