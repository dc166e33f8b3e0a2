// Region culling (RenderOptions::cull_regions, sim/src/region_cull.hpp): a
// region pass that sends only the primitives that can reach its region writes
// the same bytes as one that sends everything, on C1-C4 along a grasper path
// that deforms the sheet, puts a jaw over each TTP and sweeps the shafts
// through the regions. Regions: around both TTPs (as the tracker's windows),
// around both jaws (the shafts start there), and across the image border.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "tissueq/sim/camera.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::sim {
namespace {

constexpr std::uint8_t kSentinel = 0xA5;

Scene scene(const std::string& name) {
  return system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/" + name);
}

PixelRect around(const Pixel& p, int half) {
  return {static_cast<int>(std::lround(p.u)) - half, static_cast<int>(std::lround(p.v)) - half,
          2 * half + 1, 2 * half + 1};
}

// Bytes that differ between a culled and an unculled render of the same state.
struct Renders {
  explicit Renders(const Scene& s)
      : culled(s),
        reference(s),
        a(static_cast<std::size_t>(s.camera.resolution[0] * s.camera.resolution[1] * 3)),
        b(a.size()) {}
  Renderer culled, reference;  // two contexts: no pixel is left over from the other
  std::vector<std::uint8_t> a, b;

  long differing(const Tissue& t, RenderOptions opt) {
    std::fill(a.begin(), a.end(), kSentinel);
    std::fill(b.begin(), b.end(), kSentinel);
    hal::FrameBuffer fa{a.data(), 0, 0, a.size()}, fb{b.data(), 0, 0, b.size()};
    opt.cull_regions = true;
    EXPECT_TRUE(culled.render(t, fa, opt).is_ok());
    opt.cull_regions = false;
    EXPECT_TRUE(reference.render(t, fb, opt).is_ok());
    long n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i] ? 1 : 0;
    return n;
  }
};

class RegionCull : public ::testing::TestWithParam<const char*> {};

TEST_P(RegionCull, SameBytesAsSendingEverythingAlongAGrasperPath) {
  const Scene s = scene(GetParam());
  Tissue tissue(s);
  Renders r(s);
  ASSERT_TRUE(r.culled.ok() && r.reference.ok());
  const PinholeCamera& cam = r.culled.camera();
  const double hgt = s.workspace.grasper_height_m;
  long differing = 0;
  int frames = 0;
  constexpr int kFrames = 48;
  for (int f = 0; f < kFrames; ++f) {
    // Each grasper toward its nearer TTP and back, with a sideways sweep.
    const double phase = 2 * M_PI * f / kFrames;
    std::array<hal::Vec2, rt::kGraspers> p{};
    for (int g = 0; g < rt::kGraspers; ++g) {
      const hal::Vec2 home = tissue.grasper_home(g);
      const Vec3 ttp = tissue.rest_position(tissue.ttp_node(g));
      const double k = 0.5 * (1 - std::cos(phase));  // 0 -> 1 -> 0
      p[static_cast<std::size_t>(g)] = {home.x + k * (ttp.x - home.x) + 0.003 * std::sin(phase),
                                        home.y + k * (ttp.y - home.y)};
    }
    tissue.set_grasper_positions(p);
    tissue.step_n(25);
    RenderOptions opt;
    opt.region_count = 2;
    switch (f % 3) {
      case 0:  // the tracker's windows
        opt.regions = {around(cam.project(tissue.ttp_position(0)), 55),
                       around(cam.project(tissue.ttp_position(1)), 55)};
        break;
      case 1:  // around the jaws, where the shafts leave them
        opt.regions = {around(cam.project({p[0].x, p[0].y, hgt}), 40),
                       around(cam.project({p[1].x, p[1].y, hgt}), 40)};
        break;
      default:  // over the image's corners and a long thin strip
        opt.regions = {PixelRect{-20, -20, 90, 70}, PixelRect{0, cam.height() / 2, cam.width(), 6}};
        break;
    }
    differing += r.differing(tissue, opt);
    ++frames;
  }
  EXPECT_EQ(frames, kFrames);
  EXPECT_EQ(differing, 0) << "bytes that culling changed over " << frames << " frames";
}

INSTANTIATE_TEST_SUITE_P(C1toC4, RegionCull,
                         ::testing::Values("c1.yaml", "c2.yaml", "c3.yaml", "c4.yaml"));

}  // namespace
}  // namespace tissueq::sim
