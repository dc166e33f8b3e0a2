#pragma once
// The scene camera (unknown to the learner): a pinhole model for true TTP pixel
// positions, and the OSMesa off-screen renderer for the frames the tracker sees.
//
// Pixel coordinates (u, v): u to the right, v down, row 0 at the top; pixel
// centres at integers (OpenCV's convention), so the centroid of a blob's pixel
// indices is directly comparable with project().
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "tissueq/hal/camera.hpp"
#include "tissueq/rt/status.hpp"
#include "tissueq/sim/scene.hpp"
#include "tissueq/sim/tissue.hpp"

namespace tissueq::sim {

namespace detail {
struct ScreenPoint;   // sim/src/region_cull.hpp
struct CellBox;       // sim/src/region_cull.hpp
struct CylinderMesh;  // sim/src/cylinder_mesh.hpp
}  // namespace detail

using rt::Pixel;  // one pixel type at every boundary (rt/task.hpp)

class PinholeCamera {
 public:
  // Precondition: a validated CameraSpec (up not parallel to the view direction).
  explicit PinholeCamera(const CameraSpec& spec) noexcept;

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  double focal_px() const noexcept { return focal_px_; }

  // World point -> pixel. Real-time safe: yes. A point behind the camera gives
  // a pixel far outside the image (check in_image()). Inline: the renderer
  // projects every node of the mesh each frame.
  Pixel project(const Vec3& world) const noexcept {
    const Vec3 d{world.x - eye_.x, world.y - eye_.y, world.z - eye_.z};
    double z = dot(d, forward_);
    if (z <= 1e-9) z = 1e-9;  // behind the camera: lands far outside
    // Window coordinates from the top-left corner, minus half a pixel for
    // integer pixel centres.
    return {0.5 * width_ + focal_px_ * dot(d, right_) / z - 0.5,
            0.5 * height_ - focal_px_ * dot(d, up_) / z - 0.5};
  }
  // Distance of a world point along the viewing axis (m); <= 0 behind the camera.
  double depth(const Vec3& world) const noexcept {
    return dot({world.x - eye_.x, world.y - eye_.y, world.z - eye_.z}, forward_);
  }
  bool in_image(const Pixel& p) const noexcept {
    return p.u >= -0.5 && p.v >= -0.5 && p.u < width_ - 0.5 && p.v < height_ - 0.5;
  }

  // Column-major OpenGL matrices matching project() exactly.
  std::array<double, 16> gl_view() const noexcept;
  std::array<double, 16> gl_projection(double near_m, double far_m) const noexcept;

 private:
  static double dot(const Vec3& a, const Vec3& b) noexcept {
    return a.x * b.x + a.y * b.y + a.z * b.z;
  }
  int width_, height_;
  double focal_px_;
  Vec3 eye_, right_, up_, forward_;
};

// Colours of the rendered scene (RGB). The marker colour is flat (unlit), so a
// pixel is "marker" iff it equals kMarkerRgb.
inline constexpr std::array<std::uint8_t, 3> kMarkerRgb{0, 220, 0};
inline constexpr std::array<std::uint8_t, 3> kIdpRgb{255, 40, 40};

// A rectangle of pixels in image coordinates: columns [x, x + width), rows
// [y, y + height), row 0 at the top (hal::FrameBuffer's order).
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

// At most this many regions per frame: the tracker searches at most two windows.
inline constexpr int kMaxRenderRegions = 2;

struct RenderOptions {
  bool draw_grid = true;  // darker lines every 2 nodes, to show the deformation
  // IDPs drawn as red rings: for frames shown to people only, never for the tracker.
  bool draw_idps = false;
  std::array<Pixel, rt::kTtps> idps{};
  // Region-of-interest rendering (a real camera's analogue is a sensor AOI):
  // with region_count > 0, only regions[0, region_count) are drawn and written
  // into the caller's buffer; every other byte of it is left as it was (stale
  // from an earlier frame, or whatever the caller put there). Inside a region
  // the pixels are byte-identical to a whole-frame render of the same state
  // (tests/unit/sim/test_render_roi.cpp). Each rect is clipped to the image;
  // one with nothing left (outside the image, width or height <= 0) is skipped.
  // region_count 0 (the default): the whole frame. Outside [0, 2]: render()
  // fails with kInvalidArgument and writes nothing.
  std::array<PixelRect, kMaxRenderRegions> regions{};
  int region_count = 0;
  // In a region pass, send only the primitives that can reach the region
  // (sim/src/region_cull.hpp): the same pixels, less work. false: send them
  // all (the reference tests/unit/sim/test_render_cull.cpp compares against).
  bool cull_regions = true;
  // Called on the rendering thread once the pixels of opt.regions[k] are in
  // the caller's buffer, for k = 0, 1, ... region_count - 1 in order (a
  // region left empty by clipping at once, in its turn); for a whole frame
  // once, with k = 0, when it is all there. Regions are drawn and read back
  // one at a time, so a reader (the tracker, hal_sim::SimCamera's render
  // thread) can start on region 0 while region 1 is drawn. Must not block or
  // call the renderer. Null: nobody is told.
  void (*region_ready)(void* context, int k) noexcept = nullptr;
  void* region_ready_context = nullptr;
};

// Asks llvmpipe to rasterise on the calling thread (LP_NUM_THREADS=0) unless
// the user has set LP_NUM_THREADS. For region frames (two ~110 px windows) the
// hand-off to its worker threads costs more than the split saves: training
// runs measured 3-5 % faster under load, and with LP_NUM_THREADS=2 a c1
// training took 1.20x as long even on an idle 2-core machine
// (docs/simulation.md, "Training speed"). Mesa reads the variable
// once, when the process's first OSMesa context is made, so call this before
// the first Renderer; later calls change nothing. Returns true when it set the
// variable. Not thread-safe (setenv): call from main() before threads start.
bool prefer_inline_rasteriser() noexcept;

// Where the instruments stand in a frame: each grasper's position and the
// surface's rest height under its jaw (Tissue::grasper_positions and the rest
// z of its grasped node). Two poses are the same when every bit is.
struct InstrumentPose {
  std::array<hal::Vec2, rt::kGraspers> xy{};
  std::array<double, rt::kGraspers> surface_z{};
  bool same_as(const InstrumentPose& o) const noexcept;
};

// The off-screen renderer. OSMesa (Mesa's software GL, no display, no GPU)
// draws into the caller's RGB buffer: the shaded tissue surface (normals from
// the deformed mesh), the TTP markers as green discs that deform with the
// tissue, and the graspers as grey instruments (a jaw head of
// workspace.grasper_radius_m from just above the surface to the grasper plane,
// then a shaft leaning out to -x for grasper 0 and +x for grasper 1) that
// occlude what lies under them.
//
// Threads: an OSMesa context is current on one thread at a time; render()
// makes it current on the calling thread, so a Renderer may move between
// threads but must not be used by two at once. Not real-time: Mesa may
// allocate on first use; steady-state frames allocate nothing on our side.
class Renderer {
 public:
  explicit Renderer(const Scene& scene);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // False when the OSMesa context could not be created (render() then fails).
  bool ok() const noexcept;
  const PinholeCamera& camera() const noexcept { return camera_; }

  // Draws the tissue's current state into `out` (width/height set by the call),
  // the whole frame or only opt.regions (see RenderOptions).
  // ok: a frame (or its regions) is in out. error(kInvalidArgument): out.capacity
  // is too small for the whole frame (also with regions), the tissue is not the
  // scene's grid, or opt.region_count is outside [0, kMaxRenderRegions]; out is
  // untouched. error(kNotConfigured): no context. error(kIoError): OSMesa
  // refused the buffer.
  rt::Status render(const Tissue& tissue, hal::FrameBuffer& out,
                    const RenderOptions& opt = {}) noexcept;
  // The pose of `tissue`'s instruments. Real-time safe: yes (no GL).
  InstrumentPose instrument_pose(const Tissue& tissue) const noexcept;
  // Draws the instruments' part of a region frame now: each region of opt is
  // cleared and the graspers at `pose` drawn into it, and rasterised
  // (glFlush). The next render() with the same regions, cull_regions and
  // draw_idps whose tissue has this very pose then draws only the tissue and
  // the markers over it; any other next call draws everything itself. Either
  // way the bytes are the same: a region frame always draws the instruments
  // before the tissue, and since no instrument fragment lies at the depth of
  // a tissue, marker or grid-line fragment at the same pixel (the jaws end
  // kJawBottom_m above the surface; depth ties would be 1000x finer), the
  // order picks no different winner than a whole frame's tissue-first order
  // (tests/unit/sim/test_render_cull.cpp holds both). This lets a caller draw
  // the instruments while the plant settles with the graspers at rest
  // (hal_sim::SimCamera's render thread). ok: drawn. error(kInvalidArgument):
  // region_count outside [1, kMaxRenderRegions] (nothing drawn). As render()
  // for kNotConfigured and kIoError. Not real-time (GL).
  rt::Status prepare_regions(const InstrumentPose& pose, const RenderOptions& opt) noexcept;
  // Unbinds the context from the calling thread if it is current there, so
  // that another thread may render next. Not real-time.
  void release_thread() noexcept;

  // After a render() of `tissue` into `frame`: TTP t is visible when its
  // centre and four points at 0.7 of its radius project inside the image onto
  // marker-coloured pixels (so a grasper or the border hiding part of it, or a
  // TTP off-screen, makes it not visible).
  bool ttp_visible(const Tissue& tissue, const hal::FrameBuffer& frame, int t) const noexcept;

  // The true pixel position of TTP t: the projection of the marker's centre.
  Pixel ttp_pixel(const Tissue& tissue, int t) const noexcept;

 private:
  struct Gl;
  void load_tissue(const Tissue& tissue) noexcept;
  // region: the pass's region (scissor on), nullptr for the whole frame.
  void draw_scene(const Tissue& tissue, const RenderOptions& opt, const PixelRect* region) noexcept;
  // The arrays load_tissue() filled; in a region pass only what can reach it.
  void draw_tissue(const RenderOptions& opt, const PixelRect* region) noexcept;
  // In a region pass (region not null) a marker that cannot reach it is left out.
  void draw_markers(const Tissue& tissue, const PixelRect* region) noexcept;
  void load_graspers(const InstrumentPose& pose) noexcept;  // instruments_, once per frame
  rt::Status make_current() noexcept;
  // Clips opt's regions to the image into out; returns how many are left.
  // index (if not null): out[k] is opt.regions[(*index)[k]].
  int clip_regions(const RenderOptions& opt, std::array<PixelRect, kMaxRenderRegions>& out,
                   std::array<int, kMaxRenderRegions>* index = nullptr) const noexcept;
  // The scissored instrument passes of a region frame (clear, graspers).
  void draw_instrument_passes(const std::array<PixelRect, kMaxRenderRegions>& regions, int n,
                              const RenderOptions& opt) noexcept;
  // The pass state (clear when asked, depth, matrices, light) of draw_scene.
  void begin_pass(bool clear) noexcept;
  void rasterise() noexcept;
  // Reads region r back from GL and packs it into out (RGB, top row first).
  void read_back(const PixelRect& r, hal::FrameBuffer& out) noexcept;
  void draw_graspers(const PixelRect* region) noexcept;
  void draw_idps(const RenderOptions& opt) noexcept;

  Scene scene_;
  PinholeCamera camera_;
  std::unique_ptr<Gl> gl_;
  std::vector<float> vertex_, normal_;
  std::vector<double> pos_x_, pos_y_, pos_z_;  // load_tissue()'s node positions
  std::vector<std::uint32_t> triangles_, grid_lines_;
  // A region pass's share of them, and the vertices' pixels it is chosen by.
  std::vector<std::uint32_t> pass_triangles_, pass_lines_;
  std::vector<detail::ScreenPoint> screen_;
  std::vector<detail::CellBox> cells_;  // screen boxes of the mesh's cells (region culling)
  std::vector<detail::CylinderMesh> instruments_;  // jaw and shaft per grasper
  // OSMesa's colour buffer (its copy of the frame when glFinish is called),
  // and where render() reads the regions back to, in GL's row order.
  std::vector<std::uint8_t> rgba_;
  // What prepare_regions() drew, valid until the next render or prepare.
  struct Prepared {
    bool valid = false;
    InstrumentPose pose{};
    std::array<PixelRect, kMaxRenderRegions> regions{};
    int region_count = 0;
    bool cull_regions = true;
    bool draw_idps = false;
  } prepared_;
};

}  // namespace tissueq::sim
