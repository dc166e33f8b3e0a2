#pragma once
// The task's sizes and the one pixel type, for every layer (the learner, the
// tracker, the controller, the plant and the HAL all use these): two graspers
// pinch the tissue at two Tissue Grasp Points (TGPs) and move two Tissue
// Target Points (TTPs) onto two Image Desired Points (IDPs), as in the paper.
namespace tissueq::rt {

inline constexpr int kTtps = 2;      // TTP/IDP pairs (the paper's two marked points)
inline constexpr int kGraspers = 2;  // TGPs, one grasper each
// The most drive axes an arm may have (compile time; the count in use comes
// from the configuration): two RCM instruments of yaw, pitch, insertion and a
// jaw each are 8. Every per-axis array of the cycle is this long.
inline constexpr int kMaxAxes = 8;

// A position on the camera image: u = column (0 at the left, to the right),
// v = row (0 at the top, down), pixels, sub-pixel as a double.
struct Pixel {
  double u = 0.0;
  double v = 0.0;
  friend constexpr bool operator==(Pixel, Pixel) noexcept = default;
};

// A point or displacement in the robot base frame's motion plane (the plane the
// graspers move in, parallel to the tissue), metres. hal::Vec2 is this type.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  friend constexpr bool operator==(Vec2, Vec2) noexcept = default;
};

}  // namespace tissueq::rt
