// Region-of-interest rendering (RenderOptions::regions): inside each region the
// bytes equal a whole-frame render of the same state, outside they are left
// exactly as they were (a sentinel), and bad regions are handled as camera.hpp
// documents (count out of range refused untouched, rects clipped, empty ones
// skipped). States: a deformed sheet, a grasper over a TTP, regions across the
// background, the grid lines and the image border.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/desired.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::sim {
namespace {

constexpr std::uint8_t kSentinel = 0xA5;
// The clear colour (0.12, 0.10, 0.10) as 8-bit: glClearColor rounds to nearest.
constexpr std::array<std::uint8_t, 3> kBackgroundRgb{31, 26, 26};

Scene scene(const char* name) {
  return system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/" + name);
}

struct Frame {
  explicit Frame(const Scene& s)
      : w(s.camera.resolution[0]),
        h(s.camera.resolution[1]),
        px(static_cast<std::size_t>(w * h * 3), kSentinel),
        fb{px.data(), 0, 0, px.size()} {}
  int w, h;
  std::vector<std::uint8_t> px;
  hal::FrameBuffer fb;
  const std::uint8_t* at(int u, int v) const {
    return &px[3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(w) +
                    static_cast<std::size_t>(u))];
  }
};

bool inside(const PixelRect& r, int u, int v) {
  return u >= r.x && u < r.x + r.width && v >= r.y && v < r.y + r.height;
}

// Every pixel: inside one of `clipped` equal to `full`, outside the sentinel.
// Returns the number of pixels that break this (0 expected) and counts the
// background and marker pixels compared inside.
struct Comparison {
  int mismatches = 0;
  int outside_written = 0;
  int compared = 0;
  int background = 0;
  int marker = 0;
};
Comparison compare(const Frame& full, const Frame& roi, const std::vector<PixelRect>& clipped) {
  Comparison c;
  for (int v = 0; v < full.h; ++v)
    for (int u = 0; u < full.w; ++u) {
      bool in = false;
      for (const PixelRect& r : clipped) in = in || inside(r, u, v);
      const std::uint8_t* a = full.at(u, v);
      const std::uint8_t* b = roi.at(u, v);
      if (in) {
        ++c.compared;
        if (std::memcmp(a, b, 3) != 0) ++c.mismatches;
        if (std::memcmp(a, kBackgroundRgb.data(), 3) == 0) ++c.background;
        if (std::memcmp(a, kMarkerRgb.data(), 3) == 0) ++c.marker;
      } else if (b[0] != kSentinel || b[1] != kSentinel || b[2] != kSentinel) {
        ++c.outside_written;
      }
    }
  return c;
}

PixelRect around(const Pixel& p, int half) {
  return {static_cast<int>(std::lround(p.u)) - half, static_cast<int>(std::lround(p.v)) - half,
          2 * half, 2 * half};
}

class RegionRender : public ::testing::TestWithParam<const char*> {};

TEST_P(RegionRender, RegionsAreByteIdenticalToTheWholeFrameAndTheRestUntouched) {
  const Scene s = scene(GetParam());
  Tissue t(s);
  const Tissue other(s);  // the rest state, to leave other pixels in OSMesa's buffer
  // The references come from their own renderer: had the region renderer
  // drawn the full frame of this state first, a region drawn in the wrong
  // place would still copy the right (left-over) pixels.
  Renderer ref(s), r(s);
  ASSERT_TRUE(r.ok());
  drive_to_goal(s, t);  // a deformed sheet
  Frame before_jaw(s);  // state 0's frame: where state 1 differs, the jaw is drawn
  for (int state = 0; state < 3; ++state) {
    if (state == 1) {
      // Grasper 0's jaw straight above TTP 0: an instrument edge across the marker.
      const Vec3 q = t.ttp_position(0);
      t.set_grasper_positions(
          {{{q.x + 0.6 * s.targets[0].radius_m, q.y}, t.grasper_positions()[1]}});
    }
    if (state == 2)
      for (int i = 0; i < 200; ++i) t.step();  // the sheet follows the moved jaw
    Frame full(s), scratch(s), no_grid(s);
    ASSERT_TRUE(ref.render(t, full.fb).is_ok());
    RenderOptions plain;
    plain.draw_grid = false;
    ASSERT_TRUE(ref.render(t, no_grid.fb, plain).is_ok());
    if (state == 0) before_jaw.px = full.px;
    // Around both TTPs (what training renders), then a corner across the
    // background and the sheet's edge, then a rect overhanging the image.
    const std::vector<std::vector<PixelRect>> cases = {
        {around(ref.ttp_pixel(t, 0), 50), around(ref.ttp_pixel(t, 1), 50)},
        {{0, 0, full.w / 3, full.h / 3}, {full.w / 3, full.h / 2, full.w / 2, full.h / 2}},
        {{full.w - 37, full.h - 41, 100, 100}},
    };
    int background = 0, marker = 0, grid = 0, jaw = 0;
    for (std::size_t c = 0; c < cases.size(); ++c) {
      RenderOptions o;
      o.region_count = static_cast<int>(cases[c].size());
      std::vector<PixelRect> clipped;
      for (std::size_t k = 0; k < cases[c].size(); ++k) {
        o.regions[k] = cases[c][k];
        PixelRect x = cases[c][k];
        const int x1 = std::min(x.x + x.width, full.w), y1 = std::min(x.y + x.height, full.h);
        x.x = std::max(x.x, 0);
        x.y = std::max(x.y, 0);
        clipped.push_back({x.x, x.y, x1 - x.x, y1 - x.y});
      }
      Frame roi(s);
      ASSERT_TRUE(r.render(other, scratch.fb).is_ok());
      ASSERT_TRUE(r.render(t, roi.fb, o).is_ok());
      EXPECT_EQ(roi.fb.width, full.w);
      EXPECT_EQ(roi.fb.height, full.h);
      const Comparison cmp = compare(full, roi, clipped);
      EXPECT_GT(cmp.compared, 1000);
      EXPECT_EQ(cmp.mismatches, 0) << GetParam() << " state " << state << " case " << c;
      EXPECT_EQ(cmp.outside_written, 0) << GetParam() << " state " << state << " case " << c;
      background += cmp.background;
      marker += cmp.marker;
      for (const PixelRect& x : clipped)
        for (int v = x.y; v < x.y + x.height; ++v)
          for (int u = x.x; u < x.x + x.width; ++u) {
            grid += std::memcmp(full.at(u, v), no_grid.at(u, v), 3) != 0 ? 1 : 0;
            jaw += state == 1 && std::memcmp(full.at(u, v), before_jaw.at(u, v), 3) != 0 ? 1 : 0;
          }
    }
    EXPECT_GT(grid, 100) << GetParam() << " state " << state;  // grid-line pixels compared
    if (state == 1) {
      EXPECT_GT(jaw, 100) << GetParam();  // instrument pixels compared
    }
    // The comparison covered the clear colour and the markers, not only tissue.
    EXPECT_GT(background, 100) << GetParam() << " state " << state;
    EXPECT_GT(marker, 100) << GetParam() << " state " << state;
  }
}

INSTANTIATE_TEST_SUITE_P(C1toC4, RegionRender,
                         ::testing::Values("c1.yaml", "c2.yaml", "c3.yaml", "c4.yaml"));

TEST(RegionRender, PixelsOutsideKeepTheLastFrame) {
  // Whole frame of the rest state, then regions of a moved state: outside the
  // regions the buffer still shows the rest state, byte for byte.
  const Scene s = scene("c1.yaml");
  Tissue t(s);
  Renderer ref(s), r(s);
  Frame rest(s), buf(s), moved(s);
  ASSERT_TRUE(ref.render(t, rest.fb).is_ok());
  ASSERT_TRUE(r.render(t, buf.fb).is_ok());
  drive_to_goal(s, t);
  ASSERT_TRUE(ref.render(t, moved.fb).is_ok());
  RenderOptions o;
  o.region_count = 1;
  o.regions[0] = around(r.ttp_pixel(t, 1), 60);
  ASSERT_TRUE(r.render(t, buf.fb, o).is_ok());
  int changed_outside = 0, wrong_inside = 0;
  for (int v = 0; v < buf.h; ++v)
    for (int u = 0; u < buf.w; ++u) {
      const bool in = inside(o.regions[0], u, v);
      const std::uint8_t* want = in ? moved.at(u, v) : rest.at(u, v);
      if (std::memcmp(buf.at(u, v), want, 3) != 0) (in ? wrong_inside : changed_outside)++;
    }
  EXPECT_EQ(wrong_inside, 0);
  EXPECT_EQ(changed_outside, 0);
  EXPECT_NE(rest.px, moved.px);  // the state did change
}

TEST(RegionRender, BadRegionsAreHandledAsDocumented) {
  const Scene s = scene("c1.yaml");
  Tissue t(s);
  const Tissue other = [&] {
    Tissue o(s);
    drive_to_goal(s, o);
    return o;
  }();
  Renderer ref(s), r(s);
  Frame full(s), scratch(s);
  ASSERT_TRUE(ref.render(t, full.fb).is_ok());
  ASSERT_TRUE(r.render(other, scratch.fb).is_ok());  // other pixels left in OSMesa's buffer
  const std::vector<std::uint8_t> untouched(full.px.size(), kSentinel);
  for (int count : {-1, kMaxRenderRegions + 1, 1000}) {
    Frame f(s);
    RenderOptions o;
    o.region_count = count;
    EXPECT_EQ(r.render(t, f.fb, o), rt::Status::error(rt::Reason::kInvalidArgument)) << count;
    EXPECT_EQ(f.px, untouched) << count;
    EXPECT_EQ(f.fb.width, 0) << count;  // nothing set either
  }
  // Rects with nothing inside the image: skipped, the call succeeds, no byte written.
  const std::vector<PixelRect> empty = {
      {full.w, 0, 50, 50}, {0, full.h, 50, 50}, {-60, -60, 50, 50},      {10, 10, 0, 20},
      {10, 10, 20, -5},    {10, 10, -20, -20},  {2147483600, 5, 100, 5}, {5, -2147483600, 5, 100}};
  for (const PixelRect& e : empty) {
    Frame f(s);
    RenderOptions o;
    o.region_count = 1;
    o.regions[0] = e;
    EXPECT_TRUE(r.render(t, f.fb, o).is_ok()) << e.x << "," << e.y;
    EXPECT_EQ(f.px, untouched) << e.x << "," << e.y << " " << e.width << "x" << e.height;
  }
  // One empty and one real rect: only the real one is drawn.
  {
    Frame f(s);
    RenderOptions o;
    o.region_count = 2;
    o.regions[0] = {-100, 20, 50, 50};
    o.regions[1] = {-20, -10, 60, 50};  // clipped to [0, 40) x [0, 40)
    ASSERT_TRUE(r.render(t, f.fb, o).is_ok());
    const Comparison c = compare(full, f, {{0, 0, 40, 40}});
    EXPECT_EQ(c.compared, 1600);
    EXPECT_EQ(c.mismatches, 0);
    EXPECT_EQ(c.outside_written, 0);
  }
  // region_count 0 is the whole frame, whatever regions[] holds.
  {
    Frame f(s);
    RenderOptions o;
    o.regions[0] = {0, 0, 10, 10};
    ASSERT_TRUE(r.render(t, f.fb, o).is_ok());
    EXPECT_EQ(f.px, full.px);
  }
  // A short buffer is refused with regions too (the regions index a whole frame).
  {
    std::vector<std::uint8_t> small(100, kSentinel);
    hal::FrameBuffer fb{small.data(), 0, 0, small.size()};
    RenderOptions o;
    o.region_count = 1;
    o.regions[0] = {0, 0, 2, 2};
    EXPECT_EQ(r.render(t, fb, o), rt::Status::error(rt::Reason::kInvalidArgument));
    EXPECT_EQ(small, std::vector<std::uint8_t>(100, kSentinel));
  }
}

TEST(RegionRender, AWholeFrameAfterRegionsIsUnchanged) {
  // The scissor state must not leak into the next whole frame.
  const Scene s = scene("c3.yaml");
  Tissue t(s);
  drive_to_goal(s, t);
  Renderer r(s);
  Frame a(s), roi(s), b(s);
  ASSERT_TRUE(r.render(t, a.fb).is_ok());
  RenderOptions o;
  o.region_count = 2;
  o.regions[0] = around(r.ttp_pixel(t, 0), 30);
  o.regions[1] = around(r.ttp_pixel(t, 1), 30);
  ASSERT_TRUE(r.render(t, roi.fb, o).is_ok());
  ASSERT_TRUE(r.render(t, b.fb).is_ok());
  EXPECT_EQ(a.px, b.px);
}

TEST(RegionRender, ARendererMadeAfterAnotherIsDestroyedDrawsItsOwnFrames) {
  // render() skips MakeCurrent for a context already current on the thread;
  // a renderer made after one is destroyed (maybe at the same address) must
  // still bind its own buffer.
  const Scene s = scene("c2.yaml");
  Tissue t(s);
  drive_to_goal(s, t);
  Frame want(s), got(s);
  {
    Renderer first(s);
    ASSERT_TRUE(first.render(t, want.fb).is_ok());
  }
  for (int i = 0; i < 3; ++i) {
    Renderer next(s);
    std::fill(got.px.begin(), got.px.end(), kSentinel);
    ASSERT_TRUE(next.render(t, got.fb).is_ok());
    EXPECT_EQ(got.px, want.px) << i;
  }
}

TEST(RasteriserThreads, SetsZeroOnlyWhenTheUserHasNot) {
  const char* was = std::getenv("LP_NUM_THREADS");
  const std::string saved = was != nullptr ? was : "";
  ::setenv("LP_NUM_THREADS", "3", 1);
  EXPECT_FALSE(prefer_inline_rasteriser());
  EXPECT_STREQ(std::getenv("LP_NUM_THREADS"), "3");  // the user's value stays
  ::unsetenv("LP_NUM_THREADS");
  EXPECT_TRUE(prefer_inline_rasteriser());
  ASSERT_NE(std::getenv("LP_NUM_THREADS"), nullptr);
  EXPECT_STREQ(std::getenv("LP_NUM_THREADS"), "0");
  if (was != nullptr) {
    ::setenv("LP_NUM_THREADS", saved.c_str(), 1);
  } else {
    ::unsetenv("LP_NUM_THREADS");
  }
}

}  // namespace
}  // namespace tissueq::sim
