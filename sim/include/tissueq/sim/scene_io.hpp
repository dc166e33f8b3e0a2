#pragma once
// Loading and validating scene files (yaml-cpp). Not real-time: allocates and
// throws. Target tissueq::sim_io (outside the real-time core).
//
// Every error is one line "file:line: field: what" (line 1-based; 0 when the
// scene was built in code and has no line), e.g.
//   scenes/c1.yaml:12: graspers[1].node: (30, 12) is outside the 25 x 25 grid
#include <map>
#include <stdexcept>
#include <string>

#include "tissueq/sim/scene.hpp"

namespace tissueq::sim {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads and validates a scene file. Throws SceneError.
Scene load_scene(const std::string& path);
// Parses YAML text; `source` names it in errors. Throws SceneError.
Scene parse_scene(const std::string& yaml_text, const std::string& source);

// Field path ("graspers[1].node") -> 1-based line, filled by the parser.
using FieldLines = std::map<std::string, int>;

// Cross-field and range checks on a scene however it was made: node indices
// inside the grid and off the fixed faces, distinct grasp and target nodes,
// camera above the tissue and not looking along `up`, workspace inside the
// sheet, offsets inside the workspace, IDP pixels inside the image, and the
// stability bound of tissue.hpp. Throws SceneError.
void validate_scene(const Scene& scene, const FieldLines& lines = {});

}  // namespace tissueq::sim
