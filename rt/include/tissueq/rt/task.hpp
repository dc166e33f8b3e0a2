#pragma once
// The task's sizes and the one pixel type, for every layer (the learner, the
// tracker, the controller, the plant and the HAL all use these): two graspers
// pinch the tissue at two Tissue Grasp Points (TGPs) and move two Tissue
// Target Points (TTPs) onto two Image Desired Points (IDPs), as in the paper.
namespace tissueq::rt {

inline constexpr int kTtps = 2;      // TTP/IDP pairs (the paper's two marked points)
inline constexpr int kGraspers = 2;  // TGPs, one grasper each

// A position on the camera image: u = column (0 at the left, to the right),
// v = row (0 at the top, down), pixels, sub-pixel as a double.
struct Pixel {
  double u = 0.0;
  double v = 0.0;
  friend constexpr bool operator==(Pixel, Pixel) noexcept = default;
};

}  // namespace tissueq::rt
