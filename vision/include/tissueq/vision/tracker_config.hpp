#pragma once
// Configuration of the TTP tracker (paper section III.A, "Vision Algorithm"):
// Gaussian blur, an HSV colour threshold, blobs, and the centre of the smallest
// circle holding each TTP's pixels. Plain values; defaults suit the simulated
// plant (green TTP discs on pink tissue, grey graspers) at 640x480.
#include <array>
#include <cstdint>

#include "tissueq/rt/task.hpp"

namespace tissueq::vision {

// OpenCV's 8-bit HSV: H in [0, 180), S and V in [0, 255]. Inclusive bounds.
struct HsvRange {
  std::array<int, 3> low{35, 80, 40};
  std::array<int, 3> high{85, 255, 255};
};

// Colours of what may hide a TTP: the graspers are grey (low saturation, not
// black). A TTP blob whose outline runs along such pixels is partly covered.
struct OccluderRange {
  std::array<int, 3> low{0, 0, 40};
  std::array<int, 3> high{179, 50, 255};
};

// How a blob's pixels become one position.
enum class CentreMethod : std::uint8_t {
  kMinEnclosingCircle = 0,  // the paper's: centre of the smallest enclosing circle
  kCentroid,                // area centroid of the blob's outline (moments)
};

// Where blobs are looked for each frame.
enum class SearchMode : std::uint8_t {
  kGated = 0,  // only inside each TTP's gate window (whole frame until both are tracked)
  kFullFrame,  // the whole frame every time (the paper's literal pipeline)
};

struct AssignmentConfig {
  // A blob is a TTP candidate only within this distance of the TTP's predicted
  // position. Grows by gate_growth_px per frame the TTP is not valid, up to
  // max_gate_px, so a TTP that moved while hidden is found again.
  double gate_px = 25.0;
  double gate_growth_px = 5.0;
  double max_gate_px = 80.0;
  // Gate used on the first frame when initial positions are given.
  double initial_gate_px = 60.0;
  // Blobs smaller than this are noise and are ignored.
  double min_blob_area_px = 6.0;
  // Valid only if area >= min_area_fraction * usual area and the blob's fill
  // (area over its smallest enclosing circle's) >= min_fill_fraction * usual
  // fill (else kTooSmall). The first catches a TTP hidden in part, the second
  // one whose visible part is still large but no longer its usual shape (its
  // centre would be biased). The fill is compared with its own usual value, not
  // with 1, because a disc seen obliquely is an ellipse. Both thresholds sit
  // well above "half covered" and below the noise of a fully visible marker;
  // see docs/vision.md for the measurement.
  double min_area_fraction = 0.75;
  double min_fill_fraction = 0.8;
  // The usual area and fill also follow a kTooSmall blob, but only while at
  // most this fraction of its outline has an occluder pixel
  // (TrackerConfig::occluder) within 2 px: a shape change away from any
  // grasper is the tissue deforming, one along a grasper is a cover.
  double max_occluded_outline = 0.02;
  // A blob in both TTPs' gates with area >= merge_area_fraction * (sum of both
  // usual areas) holds both TTPs: both are kMerged.
  double merge_area_fraction = 0.75;
  // Usual area and fill: running means over valid frames, this weight per frame.
  double area_smoothing = 0.02;
  // Expected area of one TTP blob in pixels; 0 learns it from the first frame.
  double expected_area_px = 0.0;
  // Velocity estimate weight (prediction = last position + velocity * frames).
  double velocity_smoothing = 0.5;
  // A TTP invalid for longer than this stops coasting on its velocity.
  int max_coast_frames = 15;
  // Initial image positions of TTP 1 and 2; used when has_initial is true, else
  // the first frame with two blobs sets them (the larger two, left to right).
  bool has_initial = false;
  std::array<rt::Pixel, rt::kTtps> initial_px{};
};

struct TrackerConfig {
  HsvRange hsv{};
  OccluderRange occluder{};
  bool detect_occluders = true;  // false: the usual look never follows a kTooSmall blob
  int blur_kernel = 5;           // odd, >= 1 (1: no blur)
  double blur_sigma = 1.0;       // pixels
  // The paper's enclosing circle by default: it keeps its centre while a
  // grasper covers a small part of the marker (the centroid moves by up to
  // 3 px then), though on the plant's aliased, unoccluded markers the centroid
  // is two to three times more accurate (docs/vision.md has both).
  CentreMethod centre = CentreMethod::kMinEnclosingCircle;
  SearchMode search = SearchMode::kGated;
  // Resolution the tracker accepts; 0 x 0: the first frame's (then fixed until
  // reset()). A frame of another size is refused (kNoFrame, kInvalidArgument).
  int width = 0;
  int height = 0;
  AssignmentConfig assign{};
};

// Null when cfg is usable; else a static message naming the field at fault.
const char* validate(const TrackerConfig& cfg) noexcept;

}  // namespace tissueq::vision
