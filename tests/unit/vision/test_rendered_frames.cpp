// The tracker on frames rendered by the simulated plant (OSMesa), against the
// plant's true projections of the TTP centres (sim::Renderer::ttp_pixel). The
// graspers move on a slow Lissajous path of +-12 mm around their homes, so the
// tissue deforms and the grasper shafts sometimes pass over a TTP. Visibility
// truth: the renderer's ttp_visible() (centre and four points at 0.7 r show the
// marker colour) and the fraction of the marker's pixels still showing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/tissue.hpp"
#include "tissueq/system/scene_loader.hpp"
#include "tissueq/vision/ttp_tracker.hpp"
#include "vision_test_util.hpp"

using namespace tissueq;
using namespace tissueq::vision;
using namespace tissueq::rt;

namespace {

// Count and centroid of the marker-coloured pixels within r px of p.
struct MarkerStats {
  int n = 0;
  double su = 0, sv = 0;
};
MarkerStats marker_stats(const hal::FrameBuffer& f, sim::Pixel p, int r) {
  MarkerStats m;
  for (int v = std::max(0, static_cast<int>(p.v) - r);
       v <= std::min(f.height - 1, static_cast<int>(p.v) + r); ++v) {
    for (int u = std::max(0, static_cast<int>(p.u) - r);
         u <= std::min(f.width - 1, static_cast<int>(p.u) + r); ++u) {
      const std::uint8_t* px =
          f.data + 3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(f.width) +
                        static_cast<std::size_t>(u));
      if (std::memcmp(px, sim::kMarkerRgb.data(), 3) == 0) {
        m.su += u;
        m.sv += v;
        ++m.n;
      }
    }
  }
  return m;
}

int marker_pixels(const hal::FrameBuffer& f, sim::Pixel p, int r) {
  return marker_stats(f, p, r).n;
}

// Distance of the marker pixels' centroid (within r px of p) to p.
double marker_centroid_error(const hal::FrameBuffer& f, sim::Pixel p, int r) {
  const MarkerStats m = marker_stats(f, p, r);
  const int n = m.n;
  const double su = m.su, sv = m.sv;
  return n > 0 ? std::hypot(su / n - p.u, sv / n - p.v) : -1.0;
}

struct SceneFigures {
  std::vector<double> err;  // visible and valid
  int visible = 0, visible_valid = 0;
  int half_hidden = 0, half_hidden_invalid = 0;
  int swaps = 0;
};

SceneFigures run_scene(const char* name, CentreMethod method, int frames) {
  const sim::Scene scene = system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/" + name);
  sim::Tissue tissue(scene);
  sim::Renderer renderer(scene);
  EXPECT_TRUE(renderer.ok());
  std::vector<std::uint8_t> px(static_cast<std::size_t>(scene.camera.resolution[0]) *
                               static_cast<std::size_t>(scene.camera.resolution[1]) * 3U);
  TrackerConfig cfg;
  cfg.centre = method;
  cfg.assign.has_initial = true;
  for (int t = 0; t < 2; ++t) {
    const sim::Pixel p = renderer.ttp_pixel(tissue, t);
    cfg.assign.initial_px[static_cast<std::size_t>(t)] = {p.u, p.v};
  }
  TtpTracker tracker(cfg);
  const hal::Vec2 home[2] = {tissue.grasper_home(0), tissue.grasper_home(1)};
  std::array<int, 2> rest_pixels{};
  SceneFigures fig;
  for (int k = 0; k < frames; ++k) {
    const double t = 0.02 * k;
    tissue.set_grasper_positions({hal::Vec2{home[0].x + 0.012 * std::sin(1.3 * t),
                                            home[0].y + 0.012 * std::sin(0.7 * t + 0.5)},
                                  hal::Vec2{home[1].x + 0.012 * std::sin(0.9 * t + 1.0),
                                            home[1].y + 0.012 * std::cos(1.1 * t)}});
    tissue.step_n(20);
    hal::FrameBuffer fb{px.data(), 0, 0, px.size()};
    EXPECT_TRUE(renderer.render(tissue, fb).is_ok());
    rt::Observation o;
    const hal::FrameInfo info{k * 20'000'000LL, static_cast<std::uint64_t>(k) + 1};
    EXPECT_TRUE(tracker.track(fb, info, o).is_ok()) << tracker.last_error();
    for (int i = 0; i < 2; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const sim::Pixel truth = renderer.ttp_pixel(tissue, i);
      const int seen = marker_pixels(fb, truth, 25);
      if (k == 0) rest_pixels[ui] = seen;
      const bool visible = renderer.ttp_visible(tissue, fb, i);
      const auto& ob = o.ttp[ui];
      const double e = std::hypot(ob.u - truth.u, ob.v - truth.v);
      if (ob.valid && e > 5.0) ++fig.swaps;  // valid but elsewhere: a swap or a wrong blob
      if (ob.valid && e > 2.0 && std::getenv("TQ_DEBUG"))
        std::printf("k %d ttp %d FAR e %.2f area %.1f visible %d seen %d/%d centroid-truth %.2f\n",
                    k, i, e, ob.area_px, visible, seen, rest_pixels[ui],
                    marker_centroid_error(fb, truth, 25));
      if (visible) {
        ++fig.visible;
        if (!ob.valid && std::getenv("TQ_DEBUG"))
          std::printf("k %d ttp %d %s area %.1f e %.2f seen %d/%d\n", k, i, rt::to_string(ob.why),
                      ob.area_px, e, seen, rest_pixels[ui]);
        if (ob.valid) {
          ++fig.visible_valid;
          fig.err.push_back(e);
        }
      } else if (seen < rest_pixels[ui] / 2) {
        ++fig.half_hidden;
        if (!ob.valid) ++fig.half_hidden_invalid;
      }
    }
  }
  return fig;
}

}  // namespace

class RenderedFrames : public ::testing::TestWithParam<const char*> {};

TEST_P(RenderedFrames, AccuracyAndValidityAgainstTheTrueProjections) {
  for (const CentreMethod m : {CentreMethod::kMinEnclosingCircle, CentreMethod::kCentroid}) {
    const SceneFigures f = run_scene(GetParam(), m, 400);
    const double med = test::quantile(f.err, 0.5), p99 = test::quantile(f.err, 0.99);
    std::printf(
        "[figures] %s %-8s: median %.3f px p99 %.3f px max %.3f px; visible valid %d/%d; "
        ">half hidden invalid %d/%d; far-off valid %d\n",
        GetParam(), m == CentreMethod::kCentroid ? "centroid" : "mec", med, p99,
        test::quantile(f.err, 1.0), f.visible_valid, f.visible, f.half_hidden_invalid,
        f.half_hidden, f.swaps);
    // The issue's goals for the paper's enclosing circle: median <= 0.5 px,
    // p99 <= 1.5 px unoccluded; every marker more than half hidden flagged.
    // Visible-valid is 99.8-100 % per scene (99.96 % over all four,
    // docs/vision.md); the per-scene bound is 99.5 % (c3 has one miss in 511).
    EXPECT_GE(f.half_hidden_invalid, 0.99 * f.half_hidden);
    EXPECT_GE(f.visible_valid, 0.995 * f.visible);
    EXPECT_EQ(f.swaps, 0);
    if (m == CentreMethod::kMinEnclosingCircle) {
      EXPECT_LE(med, 0.5);
      EXPECT_LE(p99, 1.5);
    } else {
      // The centroid: better medians, but a worse tail in c3 (2.25 px).
      EXPECT_LE(med, 0.5);
      EXPECT_LE(p99, 2.5);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, RenderedFrames,
                         ::testing::Values("c1.yaml", "c2.yaml", "c3.yaml", "c4.yaml"));
