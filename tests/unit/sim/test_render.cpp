// Rendering: the marker's pixel centroid is the projected TTP (within 1 px),
// graspers hide what lies under them, IDPs appear only when asked for, frames
// are deterministic, and the pinhole model agrees with a hand calculation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/desired.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::sim {
namespace {

struct Frame {
  explicit Frame(const Scene& s)
      : px(static_cast<std::size_t>(s.camera.resolution[0] * s.camera.resolution[1] * 3)),
        fb{px.data(), 0, 0, px.size()} {}
  std::vector<std::uint8_t> px;
  hal::FrameBuffer fb;
  bool is(int u, int v, const std::array<std::uint8_t, 3>& rgb) const {
    return std::memcmp(&px[3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(fb.width) +
                                static_cast<std::size_t>(u))],
                       rgb.data(), 3) == 0;
  }
};

// Centroid and count of marker pixels within `r` px of `near`.
struct Blob {
  double u = 0, v = 0;
  int n = 0;
};
Blob marker_blob(const Frame& f, Pixel near, int r) {
  Blob b;
  for (int v = std::max(0, int(near.v) - r); v <= std::min(f.fb.height - 1, int(near.v) + r); ++v)
    for (int u = std::max(0, int(near.u) - r); u <= std::min(f.fb.width - 1, int(near.u) + r); ++u)
      if (f.is(u, v, kMarkerRgb)) {
        b.u += u;
        b.v += v;
        ++b.n;
      }
  if (b.n > 0) b.u /= b.n, b.v /= b.n;
  return b;
}

Scene scene(const char* name) {
  return system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/" + name);
}

TEST(PinholeCamera, MatchesHandProjection) {
  CameraSpec c;
  c.position_m = {0, 0, 1};
  c.look_at_m = {0, 0, 0};
  c.up = {0, 1, 0};
  c.fov_y_deg = 90;  // focal = 240 px for 480 rows
  c.resolution = {640, 480};
  const PinholeCamera cam(c);
  EXPECT_NEAR(cam.focal_px(), 240.0, 1e-9);
  // Straight below: the image centre (pixel centres at integers).
  EXPECT_NEAR(cam.project({0, 0, 0}).u, 319.5, 1e-9);
  EXPECT_NEAR(cam.project({0, 0, 0}).v, 239.5, 1e-9);
  // x = 0.1 m to the right at 1 m: 24 px right; y = 0.1 (up in the image): 24 px up.
  EXPECT_NEAR(cam.project({0.1, 0, 0}).u, 343.5, 1e-9);
  EXPECT_NEAR(cam.project({0, 0.1, 0}).v, 215.5, 1e-9);
  EXPECT_NEAR(cam.depth({0, 0, 0}), 1.0, 1e-12);
}

class SceneRender : public ::testing::TestWithParam<const char*> {};

TEST_P(SceneRender, MarkerCentroidIsTheProjectedTtp) {
  const Scene s = scene(GetParam());
  Tissue t(s);
  Renderer r(s);
  ASSERT_TRUE(r.ok());
  Frame f(s);
  for (int state = 0; state < 2; ++state) {
    if (state == 1) drive_to_goal(s, t);  // a deformed sheet
    ASSERT_TRUE(r.render(t, f.fb).is_ok());
    for (int k = 0; k < rt::kTtps; ++k) {
      const Pixel p = r.ttp_pixel(t, k);
      const Blob b = marker_blob(f, p, 25);
      ASSERT_GT(b.n, 20) << GetParam() << " ttp " << k;
      EXPECT_NEAR(b.u, p.u, 1.0) << GetParam() << " ttp " << k << " state " << state;
      EXPECT_NEAR(b.v, p.v, 1.0) << GetParam() << " ttp " << k << " state " << state;
      EXPECT_TRUE(r.ttp_visible(t, f.fb, k)) << GetParam() << " ttp " << k << " state " << state;
    }
  }
}

TEST_P(SceneRender, IdpsInsideTheImageAndReachable) {
  const Scene s = scene(GetParam());
  const auto idp = desired_pixels(s);
  Tissue t(s);
  drive_to_goal(s, t);
  const PinholeCamera cam(s.camera);
  for (int k = 0; k < rt::kTtps; ++k) {
    const Pixel p = idp[static_cast<std::size_t>(k)];
    EXPECT_TRUE(cam.in_image(p)) << GetParam();
    // Reachable: the goal state puts the TTP exactly there.
    EXPECT_NEAR(cam.project(t.ttp_position(k)).u, p.u, 1e-9);
    EXPECT_NEAR(cam.project(t.ttp_position(k)).v, p.v, 1e-9);
    // And it is a real task: the rest state is away from the goal.
    Tissue rest(s);
    const Pixel p0 = cam.project(rest.ttp_position(k));
    EXPECT_GT(std::hypot(p0.u - p.u, p0.v - p.v), 8.0) << GetParam() << " ttp " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(C1toC4, SceneRender,
                         ::testing::Values("c1.yaml", "c2.yaml", "c3.yaml", "c4.yaml"));

TEST(Render, AGrasperMovedOverATtpHidesIt) {
  const Scene s = scene("c1.yaml");
  Tissue t(s);
  Renderer r(s);
  Frame f(s);
  ASSERT_TRUE(r.render(t, f.fb).is_ok());
  const Pixel p = r.ttp_pixel(t, 0);
  ASSERT_TRUE(r.ttp_visible(t, f.fb, 0));
  ASSERT_GT(marker_blob(f, p, 25).n, 20);
  // Grasper 0 straight above TTP 0 (no stepping: the tissue has not moved).
  const Vec3 q = t.ttp_position(0);
  t.set_grasper_positions({{{q.x, q.y}, t.grasper_positions()[1]}});
  ASSERT_TRUE(r.render(t, f.fb).is_ok());
  EXPECT_FALSE(r.ttp_visible(t, f.fb, 0));
  EXPECT_EQ(marker_blob(f, p, 25).n, 0);
  EXPECT_TRUE(r.ttp_visible(t, f.fb, 1));
}

// Is the pixel the grey of an instrument (R ~ G ~ B) rather than pink tissue?
bool grey(const Frame& f, Pixel p) {
  const auto i =
      3 * (static_cast<std::size_t>(std::lround(p.v)) * static_cast<std::size_t>(f.fb.width) +
           static_cast<std::size_t>(std::lround(p.u)));
  return std::abs(int(f.px[i]) - int(f.px[i + 1])) < 20 &&
         std::abs(int(f.px[i]) - int(f.px[i + 2])) < 30;
}

TEST(Render, TheShaftLeansTowardItsAzimuth) {
  Scene s = scene("c1.yaml");
  const Tissue t(s);
  // A point 30 mm up grasper 0's shaft when it leans toward azimuth `az`.
  auto shaft_point = [&](double az_deg) {
    const hal::Vec2 g = t.grasper_positions()[0];
    const double lean = s.graspers[0].shaft_lean_deg * M_PI / 180.0, az = az_deg * M_PI / 180.0;
    const double z = t.rest_position(t.tgp_node(0)).z + s.workspace.grasper_height_m;
    return Vec3{g.x + 0.03 * std::sin(lean) * std::cos(az),
                g.y + 0.03 * std::sin(lean) * std::sin(az), z + 0.03 * std::cos(lean)};
  };
  Frame plus_y(s), minus_y(s), unset(s), explicit_default(s);
  s.graspers[0].shaft_azimuth_deg = 90;
  Renderer r1(s);
  ASSERT_TRUE(r1.render(t, plus_y.fb).is_ok());
  s.graspers[0].shaft_azimuth_deg = -90;
  Renderer r2(s);
  ASSERT_TRUE(r2.render(t, minus_y.fb).is_ok());
  const Pixel a = r1.camera().project(shaft_point(90)), b = r1.camera().project(shaft_point(-90));
  ASSERT_TRUE(r1.camera().in_image(a) && r1.camera().in_image(b));
  EXPECT_TRUE(grey(plus_y, a));
  EXPECT_FALSE(grey(minus_y, a));
  EXPECT_TRUE(grey(minus_y, b));
  EXPECT_FALSE(grey(plus_y, b));
  // Unset is C1's layout: grasper 1 to -x, grasper 2 to +x, pixel for pixel.
  s.graspers[0].shaft_azimuth_deg = std::numeric_limits<double>::quiet_NaN();
  Renderer r3(s);
  ASSERT_TRUE(r3.render(t, unset.fb).is_ok());
  s.graspers[0].shaft_azimuth_deg = 180;
  s.graspers[1].shaft_azimuth_deg = 0;
  Renderer r4(s);
  ASSERT_TRUE(r4.render(t, explicit_default.fb).is_ok());
  EXPECT_EQ(unset.px, explicit_default.px);
  EXPECT_NE(unset.px, plus_y.px);
}

TEST(Render, AMarkerOffScreenIsNotVisible) {
  Scene s = scene("c1.yaml");
  s.camera.look_at_m = {0.048, 0.3, 0.0};  // looking far past the sheet
  Tissue t(s);
  Renderer r(s);
  Frame f(s);
  ASSERT_TRUE(r.render(t, f.fb).is_ok());
  EXPECT_FALSE(r.camera().in_image(r.ttp_pixel(t, 0)));
  EXPECT_FALSE(r.ttp_visible(t, f.fb, 0));
}

TEST(Render, IdpsOnlyWhenAskedAndFramesDeterministic) {
  const Scene s = scene("c2.yaml");
  Tissue t(s);
  Renderer r(s);
  Frame a(s), b(s);
  RenderOptions o;
  o.idps = desired_pixels(s);
  ASSERT_TRUE(r.render(t, a.fb, o).is_ok());
  ASSERT_TRUE(r.render(t, b.fb, o).is_ok());
  EXPECT_EQ(a.px, b.px);
  auto count = [](const Frame& f, const std::array<std::uint8_t, 3>& rgb) {
    int n = 0;
    for (int v = 0; v < f.fb.height; ++v)
      for (int u = 0; u < f.fb.width; ++u) n += f.is(u, v, rgb) ? 1 : 0;
    return n;
  };
  EXPECT_EQ(count(a, kIdpRgb), 0);
  o.draw_idps = true;
  ASSERT_TRUE(r.render(t, b.fb, o).is_ok());
  EXPECT_GT(count(b, kIdpRgb), 50);
}

TEST(Render, RefusesASmallBuffer) {
  const Scene s = scene("c1.yaml");
  Tissue t(s);
  Renderer r(s);
  std::vector<std::uint8_t> small(100);
  hal::FrameBuffer fb{small.data(), 0, 0, small.size()};
  EXPECT_EQ(r.render(t, fb), rt::Status::error(rt::Reason::kInvalidArgument));
}

}  // namespace
}  // namespace tissueq::sim
