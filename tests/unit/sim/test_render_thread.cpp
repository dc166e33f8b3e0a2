// SimCamera's render thread (hal/sim/src/render_worker.hpp) and the two ways
// it saves time (sim::Renderer::prepare_regions, RenderOptions::region_ready):
// every frame it draws is byte for byte the frame the caller's thread draws,
// whether the instruments were drawn ahead at the right pose, at a wrong one,
// or not at all, and whether the regions are awaited one by one or not.
// Along a grasper path on C1-C4 that deforms the sheet and brings each jaw
// over its TTP (the shafts through the tracker's windows); and those region
// frames, which draw the instruments before the tissue, equal the whole
// frames, which draw them after it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tissueq/hal_sim/sim_camera.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::hal_sim {
namespace {

using Regions = std::array<sim::PixelRect, sim::kMaxRenderRegions>;

sim::Scene scene(const std::string& name) {
  return system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/" + name);
}

sim::PixelRect around(const sim::Pixel& p, int half) {
  return {static_cast<int>(std::lround(p.u)) - half, static_cast<int>(std::lround(p.v)) - half,
          2 * half + 1, 2 * half + 1};
}

// Bytes inside `regions` that differ between a and b (640 x 480 or the scene's).
long differing_inside(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                      int width, const Regions& regions, int count) {
  long n = 0;
  for (int k = 0; k < count; ++k) {
    const sim::PixelRect& r = regions[static_cast<std::size_t>(k)];
    for (int v = std::max(r.y, 0);
         v < r.y + r.height && v < static_cast<int>(a.size()) / (3 * width); ++v)
      for (int u = std::max(r.x, 0); u < r.x + r.width && u < width; ++u)
        for (int c = 0; c < 3; ++c) {
          const std::size_t i = 3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                                     static_cast<std::size_t>(u)) +
                                static_cast<std::size_t>(c);
          n += a[i] != b[i] ? 1 : 0;
        }
  }
  return n;
}

class RenderThread : public ::testing::TestWithParam<const char*> {};

TEST_P(RenderThread, FramesAreTheCallersThreadsByteForByte) {
  const sim::Scene s = scene(GetParam());
  SimPlant plant(s);
  rt::SimClock clock;
  SimCamera threaded(plant, clock), reference(plant, clock);
  ASSERT_TRUE(threaded.start_render_thread().is_ok());
  ASSERT_TRUE(threaded.start_render_thread().is_ok());  // a second start changes nothing
  const int w = reference.width(), h = reference.height();
  std::vector<std::uint8_t> a(static_cast<std::size_t>(w * h * 3)), b(a.size()), whole(a.size());
  hal::FrameBuffer fa{a.data(), 0, 0, a.size()}, fb{b.data(), 0, 0, b.size()},
      fw{whole.data(), 0, 0, whole.size()};
  long against_whole = 0;
  const sim::PinholeCamera& cam = reference.renderer().camera();
  sim::Tissue& tissue = plant.tissue();
  long differing = 0;
  int regions_seen = 0;
  constexpr int kFrames = 32;
  for (int f = 0; f < kFrames; ++f) {
    const double phase = 2 * M_PI * f / kFrames;
    std::array<hal::Vec2, rt::kGraspers> p{};
    for (int g = 0; g < rt::kGraspers; ++g) {
      const hal::Vec2 home = tissue.grasper_home(g);
      const sim::Vec3 ttp = tissue.rest_position(tissue.ttp_node(g));
      const double k = 0.5 * (1 - std::cos(phase));  // home -> over the TTP -> home
      p[static_cast<std::size_t>(g)] = {home.x + k * (ttp.x - home.x) + 0.003 * std::sin(phase),
                                        home.y + k * (ttp.y - home.y)};
    }
    tissue.set_grasper_positions(p);
    tissue.step_n(25);
    const Regions regions{around(cam.project(tissue.ttp_position(0)), 52),
                          around(cam.project(tissue.ttp_position(1)), 52)};
    hal::FrameInfo ia, ib, iw;
    ASSERT_TRUE(reference.grab_regions(fb, ib, regions, 2).is_ok());
    // A region frame draws the instruments first, a whole frame last: the
    // same winner at every pixel (sim::Renderer::prepare_regions).
    ASSERT_TRUE(reference.grab(fw, iw).is_ok());
    against_whole += differing_inside(b, whole, w, regions, 2);
    switch (f % 4) {
      case 0:  // drawn ahead at the pose the frame has
        threaded.prepare_regions(regions, 2);
        break;
      case 1: {  // drawn ahead at a pose the graspers then left: not used
        std::array<hal::Vec2, rt::kGraspers> off = p;
        off[0].x += 0.002;
        threaded.prepare_regions_at(off, regions, 2);
        break;
      }
      case 2:  // drawn ahead for other regions: not used
        threaded.prepare_regions({regions[1], regions[0]}, 2);
        break;
      default:  // nothing ahead
        break;
    }
    // The regions one by one, as the tracker reads them.
    ASSERT_TRUE(threaded.begin_grab_regions(fa, ia, regions, 2).is_ok());
    for (int k = 0; k < 2; ++k) {
      ASSERT_TRUE(threaded.await_region(k));
      differing += differing_inside(a, b, w, {regions[static_cast<std::size_t>(k)]}, 1);
      ++regions_seen;
    }
    ASSERT_TRUE(threaded.end_grab().is_ok());
    EXPECT_EQ(2 * ia.sequence, iw.sequence);  // the reference takes two frames a step
    differing += differing_inside(a, b, w, regions, 2);
  }
  EXPECT_EQ(regions_seen, 2 * kFrames);
  EXPECT_EQ(differing, 0) << "bytes the render thread drew otherwise";
  EXPECT_EQ(against_whole, 0) << "region bytes unlike the whole frame's";
  // A whole frame through the thread: the caller's, every byte.
  hal::FrameInfo ia, ib;
  ASSERT_TRUE(threaded.grab(fa, ia).is_ok());
  ASSERT_TRUE(reference.grab(fb, ib).is_ok());
  EXPECT_EQ(a, b);
}

INSTANTIATE_TEST_SUITE_P(C1toC4, RenderThread,
                         ::testing::Values("c1.yaml", "c2.yaml", "c3.yaml", "c4.yaml"));

TEST(RenderThreadGrab, StepsOutOfOrderAndBadCountsAreRefused) {
  SimPlant plant(scene("c1.yaml"));
  rt::SimClock clock;
  SimCamera cam(plant, clock);
  ASSERT_TRUE(cam.start_render_thread().is_ok());
  std::vector<std::uint8_t> px(640 * 480 * 3);
  hal::FrameBuffer fb{px.data(), 0, 0, px.size()};
  hal::FrameInfo info;
  EXPECT_EQ(cam.end_grab(), rt::Status::error(rt::Reason::kInvalidArgument));  // none begun
  EXPECT_FALSE(cam.await_region(0));
  EXPECT_EQ(cam.begin_grab_regions(fb, info, {}, 3),
            rt::Status::error(rt::Reason::kInvalidArgument));
  // A buffer too small: the render fails on the thread; the region never
  // comes, end_grab() says why, and no sequence number is used up.
  hal::FrameBuffer small{px.data(), 0, 0, 10};
  ASSERT_TRUE(cam.begin_grab_regions(small, info, {{{10, 10, 20, 20}, {}}}, 1).is_ok());
  EXPECT_FALSE(cam.await_region(0));
  EXPECT_EQ(cam.end_grab(), rt::Status::error(rt::Reason::kInvalidArgument));
  ASSERT_TRUE(cam.grab(fb, info).is_ok());
  EXPECT_EQ(info.sequence, 1u);
  // A whole frame awaited by window: every window is there once it all is.
  ASSERT_TRUE(cam.begin_grab_regions(fb, info, {}, 0).is_ok());
  EXPECT_TRUE(cam.await_region(1));
  ASSERT_TRUE(cam.end_grab().is_ok());
  EXPECT_EQ(info.sequence, 2u);
}

TEST(RenderThreadGrab, RegionsAreAnnouncedInOrderEmptyOnesToo) {
  const sim::Scene s = scene("c1.yaml");
  sim::Tissue tissue(s);
  sim::Renderer r(s);
  std::vector<std::uint8_t> px(640 * 480 * 3);
  hal::FrameBuffer fb{px.data(), 0, 0, px.size()};
  std::vector<int> seen;
  sim::RenderOptions opt;
  opt.region_count = 2;
  opt.regions = {sim::PixelRect{-50, -50, 10, 10}, sim::PixelRect{300, 200, 40, 40}};  // 0 is empty
  opt.region_ready = [](void* ctx, int k) noexcept {
    static_cast<std::vector<int>*>(ctx)->push_back(k);
  };
  opt.region_ready_context = &seen;
  ASSERT_TRUE(r.render(tissue, fb, opt).is_ok());
  EXPECT_EQ(seen, (std::vector<int>{0, 1}));
  seen.clear();
  opt.region_count = 0;  // a whole frame: once, 0
  ASSERT_TRUE(r.render(tissue, fb, opt).is_ok());
  EXPECT_EQ(seen, (std::vector<int>{0}));
}

}  // namespace
}  // namespace tissueq::hal_sim
