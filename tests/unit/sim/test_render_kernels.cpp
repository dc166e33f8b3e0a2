// The renderer's small kernels against their plain versions: the RGBA -> RGB
// row pack, the cell-box culling of the mesh's triangles, and
// Tissue::positions. The frames they make are checked whole elsewhere
// (test_sim_render_cull, test_sim_render_roi, test_sim_render_thread); these
// pin each kernel to its reference on cases the frames seldom reach.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "region_cull.hpp"
#include "rgba_pack.hpp"
#include "tissueq/sim/camera.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::sim {
namespace {

TEST(RgbaPack, EveryWidthPacksLikeThePlainLoopAndWritesNothingOutside) {
  std::mt19937 rng(7);
  for (int n = 1; n <= 70; ++n) {
    std::vector<std::uint8_t> src(4 * static_cast<std::size_t>(n));
    for (auto& b : src) b = static_cast<std::uint8_t>(rng());
    constexpr std::size_t kGuard = 32;
    std::vector<std::uint8_t> dst(3 * static_cast<std::size_t>(n) + 2 * kGuard, 0xA5);
    detail::pack_rgba_row(src.data(), dst.data() + kGuard, n);
    for (std::size_t i = 0; i < kGuard; ++i) {
      ASSERT_EQ(dst[i], 0xA5) << "n " << n << ": byte " << i << " before the row written";
      ASSERT_EQ(dst[kGuard + 3 * static_cast<std::size_t>(n) + i], 0xA5)
          << "n " << n << ": byte " << i << " after the row written";
    }
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(dst[kGuard + static_cast<std::size_t>(3 * i + c)],
                  src[static_cast<std::size_t>(4 * i + c)])
            << "n " << n << " pixel " << i << " channel " << c;
  }
}

Scene scene(const std::string& name) {
  return system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/" + name);
}

// The renderer's triangle layout: two per cell, cell by cell.
std::vector<std::uint32_t> grid_triangles(int nx, int ny) {
  std::vector<std::uint32_t> t;
  auto idx = [nx](int i, int j) { return static_cast<std::uint32_t>(i + nx * j); };
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i)
      t.insert(t.end(), {idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j), idx(i + 1, j + 1),
                         idx(i, j + 1)});
  return t;
}

TEST(CellCull, KeepsExactlyTheTrianglesThePerTriangleTestKeeps) {
  for (const char* name : {"c1.yaml", "c2.yaml", "c3.yaml", "c4.yaml"}) {
    const Scene s = scene(name);
    const PinholeCamera cam(s.camera);
    Tissue tissue(s);
    tissue.set_grasper_positions({hal::Vec2{tissue.grasper_positions()[0].x + 0.006,
                                            tissue.grasper_positions()[0].y - 0.004},
                                  tissue.grasper_positions()[1]});
    for (int k = 0; k < 200; ++k) tissue.step();
    const int nx = tissue.nx(), ny = tissue.ny(), n = nx * ny;
    std::vector<float> xyz(3 * static_cast<std::size_t>(n));
    for (int m = 0; m < n; ++m) {
      const Vec3 p = tissue.position(m);
      xyz[3 * static_cast<std::size_t>(m)] = static_cast<float>(p.x);
      xyz[3 * static_cast<std::size_t>(m) + 1] = static_cast<float>(p.y);
      xyz[3 * static_cast<std::size_t>(m) + 2] = static_cast<float>(p.z);
    }
    std::vector<detail::ScreenPoint> pts(static_cast<std::size_t>(n));
    detail::project_points(cam, 0.01, xyz.data(), n, pts.data());
    const auto tris = grid_triangles(nx, ny);
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> pos(-60, 700), size(1, 240);
    // The projected mesh as it is, then with some points unsure, NaN or far off.
    for (int variant = 0; variant < 3; ++variant) {
      std::vector<detail::ScreenPoint> p = pts;
      if (variant > 0)
        for (int m = 0; m < n; m += 7 + variant) {
          auto& q = p[static_cast<std::size_t>(m)];
          if (variant == 1) q.unsure = true;
          if (variant == 2) q.u = std::numeric_limits<float>::quiet_NaN();
        }
      std::vector<detail::CellBox> boxes(static_cast<std::size_t>((nx - 1) * (ny - 1)));
      detail::cell_boxes(p, nx, ny, boxes);
      std::vector<std::uint32_t> want, got;
      want.reserve(tris.size());
      got.reserve(tris.size());
      long kept = 0;
      for (int r = 0; r < 300; ++r) {
        const PixelRect rect{pos(rng), pos(rng), size(rng), size(rng)};
        detail::cull_to_region(tris, 3, p, rect, want);
        detail::cull_cells_to_region(tris, boxes, p, rect, got);
        ASSERT_EQ(got, want) << name << " variant " << variant << " rect " << rect.x << ","
                             << rect.y << " " << rect.width << "x" << rect.height;
        kept += static_cast<long>(got.size());
      }
      EXPECT_GT(kept, 0) << name << ": the regions must meet the mesh";
      EXPECT_LT(kept, 300L * static_cast<long>(tris.size())) << name << ": and not keep all";
    }
  }
}

TEST(TissuePositions, EqualPositionOfEveryNodeAndClampTheCount) {
  const Scene s = scene("c3.yaml");
  Tissue tissue(s);
  tissue.set_grasper_positions(
      {hal::Vec2{tissue.grasper_positions()[0].x - 0.005, tissue.grasper_positions()[0].y},
       tissue.grasper_positions()[1]});
  for (int k = 0; k < 100; ++k) tissue.step();
  const int n = tissue.node_count();
  std::vector<double> x(static_cast<std::size_t>(n) + 1, -1.0), y(x), z(x);
  tissue.positions(n + 5, x.data(), y.data(), z.data());  // clamped to n
  for (int m = 0; m < n; ++m) {
    const Vec3 p = tissue.position(m);
    ASSERT_EQ(x[static_cast<std::size_t>(m)], p.x) << m;
    ASSERT_EQ(y[static_cast<std::size_t>(m)], p.y) << m;
    ASSERT_EQ(z[static_cast<std::size_t>(m)], p.z) << m;
  }
  EXPECT_EQ(x[static_cast<std::size_t>(n)], -1.0) << "nothing past node_count()";
}

}  // namespace
}  // namespace tissueq::sim
