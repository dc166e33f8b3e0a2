#pragma once
// Generated scenes (issue 18, item 1): valid scene files drawn from the
// documented distributions of docs/simulation.md "Generated scenes", for
// benchmarks over hundreds of scenes. Each scene is drawn, written as YAML
// text, parsed back by the strict loader (parse_scene) and checked on what
// was parsed: both TTPs visible at rest and at the goal (rendered), each TTP
// more than kMinStartErrorPx from its IDP, each goal offset within the safety
// stretch cap. A draw that fails a check is redrawn (rejection sampling) at
// most max_tries times. Scene i of a (family, seed) depends on nothing else
// (not on the count): the same bytes for the same (family, seed, i).
// Not real-time: allocates, renders (OSMesa) and throws nothing; errors are
// values.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tissueq/system/defaults.hpp"

namespace tissueq::system {

enum class SceneFamily { paper_like, wide };
const char* family_name(SceneFamily f) noexcept;  // "paper-like", "wide"
// "paper-like" / "wide"; false for anything else.
bool parse_family(std::string_view text, SceneFamily& out) noexcept;

// The format of the generator's draws: in every file's header and summary.
inline constexpr const char* kSceneGeneratorFormat = "tissueq-scenegen/1";
// The paper's per-TTP success radius: a TTP that starts closer is no task.
inline constexpr double kMinStartErrorPx = 8.0;

// What was drawn for one scene (the numbers a benchmark plots against).
struct SceneDraw {
  double camera_distance_m = 0, azimuth_deg = 0, elevation_deg = 0, roll_deg = 0, fov_deg = 0;
  std::array<int, 2> resolution{0, 0};
  double stiffness_factor = 1, damping = 0, grasper_spring_n_per_m = 0;
  int substeps = 1;
  std::array<std::array<int, 2>, 2> grasp{}, target{};
  std::array<double, 2> offset_mm{0, 0};  // |goal offset| per grasper, <= the stretch cap
  std::array<double, 2> shaft_azimuth_deg{0, 0};
};

struct GeneratedScene {
  std::string name;  // "<family>-s<seed>-<index, 4 digits>": the file's stem
  int index = 0;
  std::string yaml;  // the file's bytes (a comment header says how it was drawn)
  SceneDraw draw;
  std::array<double, 2> ttp_error_px{0, 0};  // |TTP at rest - IDP| per TTP
  double initial_error_px = 0;               // |e| over both TTPs
  int tries = 0;                             // draws until this one passed
};

struct SceneGenOptions {
  SceneFamily family = SceneFamily::paper_like;
  std::uint64_t seed = 1;
  int count = 1;
  int max_tries = 200;  // per scene
  double max_stretch_m =
      defaults::kMaxStretchM;  // the goal offsets' cap: the
                               // wide family draws up to it, paper-like up to min(15.2 mm, it)
};

// Why draws were rejected, summed over the scenes.
struct SceneRejections {
  int invalid = 0;    // the strict loader refused the drawn file
  int hidden = 0;     // a TTP not visible at rest or at the goal
  int too_close = 0;  // a TTP within kMinStartErrorPx of its IDP
  int total() const noexcept { return invalid + hidden + too_close; }
};

struct SceneSet {
  std::vector<GeneratedScene> scenes;
  SceneRejections rejections;
};

struct SceneGenError {
  std::string message;  // one line, e.g. "scene 7: no valid draw in 200 tries (...)"
};

// Draws and checks scene `index` of (family, seed). Error when max_tries
// draws all failed (naming the last reason) or the renderer cannot start.
std::variant<GeneratedScene, SceneGenError> generate_scene(const SceneGenOptions& o, int index,
                                                           SceneRejections& rejections);
// Scenes 0 .. count-1 (count in [1, 100000], max_tries in [1, 100000]).
std::variant<SceneSet, SceneGenError> generate_scenes(const SceneGenOptions& o);

// Initial-error histogram: counts per bin of `width_px` from 0 (the last bin
// holds everything at or beyond bins * width).
std::vector<int> error_histogram(const std::vector<GeneratedScene>& scenes, double width_px,
                                 int bins);
// DIR/scenes.csv: one row per scene (name, file, family, seed, index, tries,
// the draw, the errors), RFC 4180 (csv.hpp).
std::string scenes_csv(const SceneSet& set, const SceneGenOptions& o);

}  // namespace tissueq::system
