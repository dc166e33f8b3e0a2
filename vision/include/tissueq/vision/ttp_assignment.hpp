#pragma once
// Blobs -> TTP 1 and TTP 2, consistently from frame to frame. Pure arithmetic on
// fixed-size arrays (no OpenCV, no allocation): the tracker feeds it the blobs
// of each frame; tests feed it hand-made blobs.
//
// Each TTP keeps a track: last position, a velocity (pixels per frame), its
// usual blob area and how many frames it has been invalid. The prediction is
// last position + velocity * frames since; a blob is a candidate for a TTP only
// inside that TTP's gate. The two TTPs are assigned jointly (the pairing with the
// least total squared distance to the predictions, an unassigned TTP costing its
// gate squared), so one blob never serves both and two TTPs crossing each other
// keep their identities as long as their motion is steady through the crossing.
#include <array>

#include "tissueq/rt/observation.hpp"
#include "tissueq/vision/tracker_config.hpp"

namespace tissueq::vision {

inline constexpr int kMaxBlobs = 64;

struct Blob {
  double u = 0.0;  // centre (by the configured CentreMethod), pixels
  double v = 0.0;
  double area_px = 0.0;
  double radius_px = 0.0;  // radius of the smallest enclosing circle
  // area / area of the smallest enclosing circle (radius + 0.5 px): about 1 for
  // a whole disc, lower for a disc with a part cut away by a grasper.
  double fill = 1.0;
  // Fraction of its outline next to occluder-coloured pixels (a grasper).
  double occluded_outline = 0.0;
  bool touches_border = false;  // its outline touches the image border
};

struct TtpTrack {
  bool initialised = false;
  double u = 0.0;
  double v = 0.0;
  double vel_u = 0.0;  // pixels per frame
  double vel_v = 0.0;
  double usual_area_px = 0.0;
  double usual_fill = 0.0;  // 0: not seen yet
  double radius_px = 0.0;
  int frames_invalid = 0;
};

class TtpAssigner {
 public:
  explicit TtpAssigner(const AssignmentConfig& cfg = {}) noexcept;

  // Forgets both tracks (initial positions from the config apply again).
  // Real-time safe: yes.
  void reset() noexcept;

  // One frame's blobs (n <= kMaxBlobs) of an image width x height -> out.ttp.
  // Updates the tracks. Real-time safe: yes (bounded by kMaxBlobs^2 pairings).
  void update(const Blob* blobs, int n, int width, int height, rt::Observation& out) noexcept;

  // Marks both TTPs kNoFrame at their last positions without touching the tracks:
  // a missing frame is no evidence of motion. Real-time safe: yes.
  void no_frame(rt::Observation& out) const noexcept;

  // True when both TTPs have a track (the gated search can be used).
  bool tracking() const noexcept { return track_[0].initialised && track_[1].initialised; }
  // Predicted position and current gate radius of TTP i (0 or 1).
  std::array<double, 2> predicted(int i) const noexcept;
  double gate(int i) const noexcept;
  const TtpTrack& track(int i) const noexcept { return track_[static_cast<unsigned>(i)]; }

 private:
  bool initialise(const Blob* blobs, int n, rt::Observation& out) noexcept;
  void finish(int i, const Blob* blob, rt::TtpInvalid why, rt::TtpObservation& o) noexcept;
  void learn_look(TtpTrack& t, const Blob& b) const noexcept;

  AssignmentConfig cfg_;
  std::array<TtpTrack, rt::kTtps> track_{};
};

}  // namespace tissueq::vision
