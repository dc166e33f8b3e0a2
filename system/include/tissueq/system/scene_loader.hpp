#pragma once
// Scene files (YAML) -> sim::Scene: a scene file is bring-up configuration,
// read by the same field reader as the run configuration (yaml_reader.hpp),
// with the same one-line errors (config_error.hpp), e.g.
//   scenes/c1.yaml:12: graspers[1].node: (30, 12) is outside the 25 x 25 grid
// The Scene type and what is pure about it (default_scene, desired pixels,
// the stability bound) stay in sim/. Not real-time: allocates and throws.
#include <string>

#include "tissueq/sim/scene.hpp"
#include "tissueq/system/config_error.hpp"

namespace tissueq::system {

using SceneError = ConfigError;

// Reads and validates a scene file. Throws SceneError.
sim::Scene load_scene(const std::string& path);
// Parses YAML text; `source` names it in errors. Throws SceneError.
sim::Scene parse_scene(const std::string& yaml_text, const std::string& source);

// Cross-field and range checks on a scene however it was made: node indices
// inside the grid and off the fixed faces, distinct grasp and target nodes,
// camera above the tissue and not looking along `up`, workspace inside the
// sheet, offsets inside the workspace, IDP pixels inside the image, and the
// stability bound of tissue.hpp. `lines` names each field's line (a scene
// built in code has none: line 0, and its name stands for the file). Throws
// SceneError.
void validate_scene(const sim::Scene& scene, const FieldLines& lines = {});

}  // namespace tissueq::system
