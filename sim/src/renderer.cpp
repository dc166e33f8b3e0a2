// OSMesa off-screen rendering of the tissue, the TTP markers and the graspers.
#define GL_GLEXT_PROTOTYPES 1  // glFenceSync and glClientWaitSync (GL 3.2, libOSMesa has them)
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "cylinder_mesh.hpp"
#include "region_cull.hpp"
#include "rgba_pack.hpp"
#include "tissueq/sim/camera.hpp"

namespace tissueq::sim {

struct Renderer::Gl {
  OSMesaContext ctx = nullptr;
};

namespace {

constexpr int kFanSegments = 32;
constexpr double kMarkerLift_m = 3e-5;  // above the surface, against z-fighting
constexpr double kJawBottom_m = 3e-4;   // jaw head's lowest point above the surface
constexpr double kShaftLength_m = 0.12;
constexpr double kNear_m = 0.01, kFar_m = 2.0;  // the GL depth range

// Unit normal from the differences b - a (along i) and d - c (along j); up
// where they are degenerate.
inline Vec3 normal_from(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) noexcept {
  const Vec3 dx{b.x - a.x, b.y - a.y, b.z - a.z}, dy{d.x - c.x, d.y - c.y, d.z - c.z};
  const Vec3 n{dx.y * dy.z - dx.z * dy.y, dx.z * dy.x - dx.x * dy.z, dx.x * dy.y - dx.y * dy.x};
  const double l = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  if (l < 1e-30) return {0, 0, 1};
  return {n.x / l, n.y / l, n.z / l};
}

// Unit top-surface normal at node (i, j) from central differences of the
// deformed mesh (one-sided at the border).
Vec3 surface_normal(const Tissue& t, int i, int j) {
  const int i0 = i > 0 ? i - 1 : i, i1 = i < t.nx() - 1 ? i + 1 : i;
  const int j0 = j > 0 ? j - 1 : j, j1 = j < t.ny() - 1 ? j + 1 : j;
  return normal_from(t.position(t.node_index(i0, j)), t.position(t.node_index(i1, j)),
                     t.position(t.node_index(i, j0)), t.position(t.node_index(i, j1)));
}

// Clips r to the w x h image; false when nothing is left. 64-bit sums: a
// caller's rect near INT_MAX must not wrap into the image.
bool clip_to_image(const PixelRect& r, int w, int h, PixelRect& out) noexcept {
  if (r.width <= 0 || r.height <= 0) return false;
  const long long x0 = std::max<long long>(r.x, 0), y0 = std::max<long long>(r.y, 0);
  const long long x1 = std::min<long long>(static_cast<long long>(r.x) + r.width, w);
  const long long y1 = std::min<long long>(static_cast<long long>(r.y) + r.height, h);
  if (x1 <= x0 || y1 <= y0) return false;
  out = {static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0),
         static_cast<int>(y1 - y0)};
  return true;
}

}  // namespace

bool prefer_inline_rasteriser() noexcept {
  if (std::getenv("LP_NUM_THREADS") != nullptr) return false;  // the user's choice wins
  return ::setenv("LP_NUM_THREADS", "0", 0) == 0;
}

Renderer::Renderer(const Scene& scene)
    : scene_(scene), camera_(scene.camera), gl_(std::make_unique<Gl>()) {
  // RGBA: Mesa's gallium OSMesa does not pack 3-byte RGB correctly; frames are
  // drawn into rgba_ and packed into the caller's RGB buffer.
  gl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  rgba_.assign(static_cast<std::size_t>(scene.camera.resolution[0]) *
                   static_cast<std::size_t>(scene.camera.resolution[1]) * 4U,
               0);
  const int nx = scene.tissue.nodes[0], ny = scene.tissue.nodes[1];
  vertex_.assign(static_cast<std::size_t>(3 * nx * ny), 0.0F);
  pos_x_.assign(static_cast<std::size_t>(nx * ny), 0.0);
  pos_y_.assign(static_cast<std::size_t>(nx * ny), 0.0);
  pos_z_.assign(static_cast<std::size_t>(nx * ny), 0.0);
  normal_.assign(static_cast<std::size_t>(3 * nx * ny), 0.0F);
  auto idx = [nx](int i, int j) { return static_cast<std::uint32_t>(i + nx * j); };
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const std::uint32_t q[6] = {idx(i, j), idx(i + 1, j),     idx(i + 1, j + 1),
                                  idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)};
      triangles_.insert(triangles_.end(), q, q + 6);
    }
  for (int j = 0; j < ny; j += 2)
    for (int i = 0; i + 1 < nx; ++i)
      grid_lines_.insert(grid_lines_.end(), {idx(i, j), idx(i + 1, j)});
  for (int i = 0; i < nx; i += 2)
    for (int j = 0; j + 1 < ny; ++j)
      grid_lines_.insert(grid_lines_.end(), {idx(i, j), idx(i, j + 1)});
  screen_.resize(static_cast<std::size_t>(nx * ny));
  cells_.resize(static_cast<std::size_t>(std::max(nx - 1, 0) * std::max(ny - 1, 0)));
  pass_triangles_.reserve(triangles_.size());
  pass_lines_.reserve(grid_lines_.size());
  instruments_.resize(2 * rt::kGraspers);
}

Renderer::~Renderer() {
  if (gl_ && gl_->ctx != nullptr) {
    // Unbind first: a later renderer's context could reuse this address, and
    // render() skips MakeCurrent for a context that looks current.
    if (OSMesaGetCurrentContext() == gl_->ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(gl_->ctx);
  }
}

bool Renderer::ok() const noexcept {
  return gl_ && gl_->ctx != nullptr;
}

bool InstrumentPose::same_as(const InstrumentPose& o) const noexcept {
  return std::memcmp(xy.data(), o.xy.data(), sizeof(xy)) == 0 &&
         std::memcmp(surface_z.data(), o.surface_z.data(), sizeof(surface_z)) == 0;
}

InstrumentPose Renderer::instrument_pose(const Tissue& t) const noexcept {
  InstrumentPose p;
  p.xy = t.grasper_positions();
  for (int g = 0; g < rt::kGraspers; ++g)
    p.surface_z[static_cast<std::size_t>(g)] = t.rest_position(t.tgp_node(g)).z;
  return p;
}

rt::Status Renderer::make_current() noexcept {
  if (!ok()) return rt::Status::error(rt::Reason::kNotConfigured);
  // Already current on this thread (always bound to rgba_ by this code):
  // skip the call, ~18 us a frame measured in training. The current context
  // is per thread, so a renderer moved to another thread, or another
  // renderer's context made current here, still goes through MakeCurrent.
  if (OSMesaGetCurrentContext() != gl_->ctx) {
    if (!OSMesaMakeCurrent(gl_->ctx, rgba_.data(), GL_UNSIGNED_BYTE, camera_.width(),
                           camera_.height()))
      return rt::Status::error(rt::Reason::kIoError);
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 at the top, as hal::FrameBuffer
  }
  return rt::Status::ok();
}

void Renderer::release_thread() noexcept {
  if (ok() && OSMesaGetCurrentContext() == gl_->ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
}

int Renderer::clip_regions(const RenderOptions& opt, std::array<PixelRect, kMaxRenderRegions>& out,
                           std::array<int, kMaxRenderRegions>* index) const noexcept {
  int n = 0;
  for (int k = 0; k < opt.region_count; ++k) {
    if (!clip_to_image(opt.regions[static_cast<std::size_t>(k)], camera_.width(), camera_.height(),
                       out[static_cast<std::size_t>(n)]))
      continue;
    if (index != nullptr) (*index)[static_cast<std::size_t>(n)] = k;
    ++n;
  }
  return n;
}

// Rasterises what was drawn, now. Not glFlush: Mesa's glFlush and glFinish
// also copy the whole colour buffer into rgba_ (OSMesa's front-buffer flush,
// 1.2 MB at 640x480); a fence waited on with GL_SYNC_FLUSH_COMMANDS_BIT
// flushes llvmpipe's scene alone (measured: the prepare 0.31 instead of
// 0.34 ms of thread CPU time on c1).
void Renderer::rasterise() noexcept {
  GLsync fence = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  if (fence == nullptr) {
    glFinish();
    return;
  }
  (void)glClientWaitSync(fence, GL_SYNC_FLUSH_COMMANDS_BIT, GL_TIMEOUT_IGNORED);
  glDeleteSync(fence);
}

rt::Status Renderer::prepare_regions(const InstrumentPose& pose,
                                     const RenderOptions& opt) noexcept {
  prepared_.valid = false;
  if (opt.region_count < 1 || opt.region_count > kMaxRenderRegions)
    return rt::Status::error(rt::Reason::kInvalidArgument);
  if (const rt::Status st = make_current(); !st.is_ok()) return st;
  std::array<PixelRect, kMaxRenderRegions> regions{};
  const int n = clip_regions(opt, regions);
  load_graspers(pose);
  if (n > 0) {
    glViewport(0, 0, camera_.width(), camera_.height());
    draw_instrument_passes(regions, n, opt);
    rasterise();
  }
  prepared_ = {true, pose, opt.regions, opt.region_count, opt.cull_regions, opt.draw_idps};
  return rt::Status::ok();
}

void Renderer::draw_instrument_passes(const std::array<PixelRect, kMaxRenderRegions>& regions,
                                      int n, const RenderOptions& opt) noexcept {
  const int h = camera_.height();
  for (detail::CylinderMesh& m : instruments_) detail::project_cylinder(camera_, kNear_m, m);
  glEnable(GL_SCISSOR_TEST);
  for (int k = 0; k < n; ++k) {
    const PixelRect& r = regions[static_cast<std::size_t>(k)];
    glScissor(r.x, h - (r.y + r.height), r.width, r.height);
    begin_pass(true);
    draw_graspers(opt.cull_regions ? &r : nullptr);
  }
  glDisable(GL_SCISSOR_TEST);
}

rt::Status Renderer::render(const Tissue& tissue, hal::FrameBuffer& out,
                            const RenderOptions& opt) noexcept {
  const Prepared prepared = prepared_;
  prepared_.valid = false;
  if (!ok()) return rt::Status::error(rt::Reason::kNotConfigured);
  const int w = camera_.width(), h = camera_.height();
  if (out.data == nullptr ||
      out.capacity < static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3U)
    return rt::Status::error(rt::Reason::kInvalidArgument);
  if (tissue.nx() != scene_.tissue.nodes[0] || tissue.ny() != scene_.tissue.nodes[1])
    return rt::Status::error(rt::Reason::kInvalidArgument);
  if (opt.region_count < 0 || opt.region_count > kMaxRenderRegions)
    return rt::Status::error(rt::Reason::kInvalidArgument);
  if (const rt::Status st = make_current(); !st.is_ok()) return st;
  out.width = w;
  out.height = h;
  const InstrumentPose pose = instrument_pose(tissue);
  const bool reuse =
      prepared.valid && opt.region_count > 0 && prepared.pose.same_as(pose) &&
      prepared.region_count == opt.region_count &&
      std::memcmp(prepared.regions.data(), opt.regions.data(), sizeof(opt.regions)) == 0 &&
      prepared.cull_regions == opt.cull_regions && prepared.draw_idps == opt.draw_idps;
  load_tissue(tissue);
  if (!reuse) load_graspers(pose);
  glViewport(0, 0, w, h);

  // Regions left empty by clipping are "ready" at once, in their turn.
  std::array<PixelRect, kMaxRenderRegions> regions{};
  std::array<int, kMaxRenderRegions> index{};  // regions[k] is opt.regions[index[k]]
  const int n = clip_regions(opt, regions, &index);
  int announced = 0;  // regions of opt reported to opt.region_ready so far
  auto ready_up_to = [&](int k) {
    for (; announced <= k; ++announced)
      if (opt.region_ready != nullptr) opt.region_ready(opt.region_ready_context, announced);
  };
  if (opt.region_count == 0) {
    draw_scene(tissue, opt, nullptr);
    read_back({0, 0, w, h}, out);
    ready_up_to(0);
    return rt::Status::ok();
  }
  // A region frame: the instruments first (prepare_regions() may have drawn
  // them already), then per region the tissue and the markers, read back as
  // soon as they are drawn. The scissor limits the clear and every fragment
  // to the region; the rasteriser computes each pixel from the primitive's
  // plane equations alone, so a pixel inside comes out as in the whole
  // frame. GL's window y is up. One pass per region, not one over their
  // bounding box: measured 2x cheaper on c1 (docs/simulation.md), as the box
  // of two windows far apart is mostly tissue no one looks at. Each pass
  // sends only the tissue's triangles and grid lines that can reach its
  // region (region_cull.hpp).
  if (n > 0) {
    if (!reuse) draw_instrument_passes(regions, n, opt);
    detail::project_points(camera_, kNear_m, vertex_.data(), tissue.nx() * tissue.ny(),
                           screen_.data());
    detail::cell_boxes(screen_, tissue.nx(), tissue.ny(), cells_);
  }
  for (int k = 0; k < n; ++k) {
    const PixelRect& r = regions[static_cast<std::size_t>(k)];
    glEnable(GL_SCISSOR_TEST);
    glScissor(r.x, h - (r.y + r.height), r.width, r.height);
    begin_pass(false);
    draw_tissue(opt, opt.cull_regions ? &r : nullptr);
    draw_markers(tissue, opt.cull_regions ? &r : nullptr);
    if (opt.draw_idps) draw_idps(opt);
    glDisable(GL_SCISSOR_TEST);
    read_back(r, out);
    ready_up_to(index[static_cast<std::size_t>(k)]);
  }
  ready_up_to(opt.region_count - 1);
  return rt::Status::ok();
}

// The rows of r are read back (glReadPixels, RGBA: Mesa's memcpy path; it
// waits for the rasteriser) into rgba_ in GL's order, bottom row first, and
// packed into the caller's RGB buffer top row first. Not glFinish: that
// copies the whole colour buffer (1.2 MB at 640x480) for every frame, also
// when only two windows were drawn (docs/simulation.md, "Training speed").
void Renderer::read_back(const PixelRect& r, hal::FrameBuffer& out) noexcept {
  const int w = camera_.width(), h = camera_.height();
  const auto uw = static_cast<std::size_t>(w);
  glPixelStorei(GL_PACK_ROW_LENGTH, w);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const int gy = h - (r.y + r.height);
  glReadPixels(
      r.x, gy, r.width, r.height, GL_RGBA, GL_UNSIGNED_BYTE,
      rgba_.data() + 4 * (static_cast<std::size_t>(gy) * uw + static_cast<std::size_t>(r.x)));
  for (int y = r.y; y < r.y + r.height; ++y) {
    const auto x = static_cast<std::size_t>(r.x);
    const std::uint8_t* __restrict src =
        rgba_.data() + 4 * (static_cast<std::size_t>(h - 1 - y) * uw + x);
    std::uint8_t* __restrict dst = out.data + 3 * (static_cast<std::size_t>(y) * uw + x);
    detail::pack_rgba_row(src, dst, r.width);
  }
}

// One pass over the whole scene: clear, then draw, the tissue first.
void Renderer::draw_scene(const Tissue& tissue, const RenderOptions& opt,
                          const PixelRect* region) noexcept {
  begin_pass(true);
  draw_tissue(opt, region);
  draw_markers(tissue, region);
  draw_graspers(region);
  if (opt.draw_idps) draw_idps(opt);
}

// A pass's state: clear (inside the scissor when it is on) if asked, the
// depth test, the camera's matrices and the light. Everything it sets is set
// again on the next pass (draw_idps changes the matrices).
void Renderer::begin_pass(bool clear) noexcept {
  if (clear) {
    glClearColor(0.12F, 0.10F, 0.10F, 1.0F);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  glEnable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  const auto proj = camera_.gl_projection(kNear_m, kFar_m);
  glLoadMatrixd(proj.data());
  glMatrixMode(GL_MODELVIEW);
  const auto view = camera_.gl_view();
  glLoadMatrixd(view.data());
  // A light above and in front of the tissue, fixed in the world.
  const GLfloat light_pos[4] = {0.3F, -0.4F, 1.0F, 0.0F};
  const GLfloat ambient[4] = {0.35F, 0.35F, 0.35F, 1.0F};
  const GLfloat diffuse[4] = {0.75F, 0.75F, 0.75F, 1.0F};
  glLightfv(GL_LIGHT0, GL_POSITION, light_pos);
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glShadeModel(GL_SMOOTH);
}

// The deformed mesh's vertices and normals, once per frame (a frame drawn in
// two regions draws the same arrays twice). The normals are surface_normal()'s
// (normal_from() on the same doubles), over arrays of positions rather than
// four Tissue::position() calls per node.
void Renderer::load_tissue(const Tissue& t) noexcept {
  const int nx = t.nx(), ny = t.ny();
  double* __restrict px = pos_x_.data();
  double* __restrict py = pos_y_.data();
  double* __restrict pz = pos_z_.data();
  t.positions(nx * ny, px, py, pz);
  float* __restrict vertex = vertex_.data();
  float* __restrict normal = normal_.data();
  // Node m's normal from its neighbours a, b (along i) and c, d (along j).
  const auto one = [&](int m, int a, int b, int c, int d) {
    const Vec3 n = normal_from({px[a], py[a], pz[a]}, {px[b], py[b], pz[b]}, {px[c], py[c], pz[c]},
                               {px[d], py[d], pz[d]});
    const auto k = static_cast<std::size_t>(3 * m);
    vertex[k] = static_cast<float>(px[m]);
    vertex[k + 1] = static_cast<float>(py[m]);
    vertex[k + 2] = static_cast<float>(pz[m]);
    normal[k] = static_cast<float>(n.x);
    normal[k + 1] = static_cast<float>(n.y);
    normal[k + 2] = static_cast<float>(n.z);
  };
  for (int j = 0; j < ny; ++j) {
    const int row = nx * j;
    const int up = nx * (j > 0 ? j - 1 : j), down = nx * (j < ny - 1 ? j + 1 : j);
    one(row, row, row + (nx > 1 ? 1 : 0), up, down);
    for (int i = 1; i < nx - 1; ++i) one(row + i, row + i - 1, row + i + 1, up + i, down + i);
    if (nx > 1) one(row + nx - 1, row + nx - 2, row + nx - 1, up + nx - 1, down + nx - 1);
  }
}

void Renderer::draw_tissue(const RenderOptions& opt, const PixelRect* region) noexcept {
  const std::vector<std::uint32_t>* tris = &triangles_;
  const std::vector<std::uint32_t>* lines = &grid_lines_;
  if (region != nullptr) {
    detail::cull_cells_to_region(triangles_, cells_, screen_, *region, pass_triangles_);
    tris = &pass_triangles_;
    if (opt.draw_grid) detail::cull_to_region(grid_lines_, 2, screen_, *region, pass_lines_);
    lines = &pass_lines_;
  }
  glEnable(GL_LIGHTING);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, vertex_.data());
  glNormalPointer(GL_FLOAT, 0, normal_.data());
  glColor3f(0.86F, 0.52F, 0.50F);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0F, 1.0F);  // grid lines and markers win depth ties
  if (!tris->empty())
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(tris->size()), GL_UNSIGNED_INT, tris->data());
  glDisable(GL_POLYGON_OFFSET_FILL);
  if (opt.draw_grid && !lines->empty()) {
    // Lines test depth (hidden behind folds) but do not write it: the markers
    // drawn next always cover them.
    glColor3f(0.66F, 0.38F, 0.38F);
    glDepthMask(GL_FALSE);
    glDrawElements(GL_LINES, static_cast<GLsizei>(lines->size()), GL_UNSIGNED_INT, lines->data());
    glDepthMask(GL_TRUE);
  }
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

void Renderer::draw_markers(const Tissue& t, const PixelRect* region) noexcept {
  glDisable(GL_LIGHTING);
  glColor3ub(kMarkerRgb[0], kMarkerRgb[1], kMarkerRgb[2]);
  for (int k = 0; k < rt::kTtps; ++k) {
    const double r = scene_.targets[static_cast<std::size_t>(k)].radius_m;
    const Vec3 c = t.ttp_position(k);
    const Vec3 n = surface_normal(t, t.ttp_node(k) % t.nx(), t.ttp_node(k) / t.nx() % t.ny());
    // A rigid disc (the paper's highlighted TTP node: a bead on the tissue,
    // not paint), lying in the surface's tangent plane at the TTP. Its image
    // changes with the view, not with the strain around it, so the tracker's
    // area check answers "is it covered?" rather than "is the tissue stretched?".
    Vec3 e1{1.0 - n.x * n.x, -n.x * n.y, -n.x * n.z};  // x projected on the tangent plane
    const double l1 = std::sqrt(e1.x * e1.x + e1.y * e1.y + e1.z * e1.z);
    e1 = {e1.x / l1, e1.y / l1, e1.z / l1};
    const Vec3 e2{n.y * e1.z - n.z * e1.y, n.z * e1.x - n.x * e1.z, n.x * e1.y - n.y * e1.x};
    // The fan: its centre, then the rim from angle 0 around to 2 pi again.
    std::array<Vec3, kFanSegments + 2> fan{};
    fan[0] = {c.x + kMarkerLift_m * n.x, c.y + kMarkerLift_m * n.y, c.z + kMarkerLift_m * n.z};
    for (int s = 0; s <= kFanSegments; ++s) {
      const double th = 2 * M_PI * s / kFanSegments;
      const double a = r * std::cos(th);
      const double b = r * std::sin(th);
      fan[static_cast<std::size_t>(s + 1)] = {c.x + a * e1.x + b * e2.x + kMarkerLift_m * n.x,
                                              c.y + a * e1.y + b * e2.y + kMarkerLift_m * n.y,
                                              c.z + a * e1.z + b * e2.z + kMarkerLift_m * n.z};
    }
    if (region != nullptr) {  // a region pass: a disc that cannot reach it is left out
      std::array<detail::ScreenPoint, kFanSegments + 2> px{};
      for (std::size_t i = 0; i < fan.size(); ++i)
        px[i] = detail::project_point(camera_, kNear_m, fan[i]);
      if (!detail::RegionTest(*region).box_may_reach(px.data(), static_cast<int>(px.size())))
        continue;
    }
    glBegin(GL_TRIANGLE_FAN);
    for (const Vec3& v : fan) glVertex3d(v.x, v.y, v.z);
    glEnd();
  }
}

// The jaw head (down to just above the tissue) and the shaft of each grasper,
// jaw and shaft of grasper g at 2g and 2g + 1.
void Renderer::load_graspers(const InstrumentPose& pose) noexcept {
  const double r = scene_.workspace.grasper_radius_m;
  const double hgt = scene_.workspace.grasper_height_m;
  for (int g = 0; g < rt::kGraspers; ++g) {
    const hal::Vec2 p = pose.xy[static_cast<std::size_t>(g)];
    const double top = pose.surface_z[static_cast<std::size_t>(g)];  // the surface's rest height
    const Vec3 a{p.x, p.y, top + kJawBottom_m}, b{p.x, p.y, top + hgt};
    detail::build_cylinder(a, b, r, instruments_[static_cast<std::size_t>(2 * g)]);
    // The shaft leans toward its entry port (scene: shaft_azimuth_deg/lean_deg),
    // or passes through the port itself (scene: port_m).
    const GrasperSpec& gs = scene_.graspers[static_cast<std::size_t>(g)];
    Vec3 c{};
    if (gs.has_port) {
      const Vec3 q = gs.instrument.port_m;
      const double len = std::sqrt((q.x - b.x) * (q.x - b.x) + (q.y - b.y) * (q.y - b.y) +
                                   (q.z - b.z) * (q.z - b.z));
      const double s = std::fmax(kShaftLength_m, 1.2 * len) / len;  // on through the port
      c = Vec3{b.x + s * (q.x - b.x), b.y + s * (q.y - b.y), b.z + s * (q.z - b.z)};
    } else {
      const double az = shaft_azimuth_deg(gs, g) * M_PI / 180.0;
      const double lean = gs.shaft_lean_deg * M_PI / 180.0;
      const double run = kShaftLength_m * std::sin(lean);
      c = Vec3{b.x + run * std::cos(az), b.y + run * std::sin(az),
               b.z + kShaftLength_m * std::cos(lean)};
    }
    detail::build_cylinder(b, c, 0.7 * r, instruments_[static_cast<std::size_t>(2 * g + 1)]);
  }
}

// The colours as they always were: the first jaw light grey, everything after
// it in the shafts' grey (the colour is set once before the first jaw only).
void Renderer::draw_graspers(const PixelRect* region) noexcept {
  glEnable(GL_LIGHTING);
  glColor3f(0.62F, 0.63F, 0.66F);
  for (int g = 0; g < rt::kGraspers; ++g) {
    detail::draw_cylinder(instruments_[static_cast<std::size_t>(2 * g)], region);
    glColor3f(0.50F, 0.51F, 0.54F);
    detail::draw_cylinder(instruments_[static_cast<std::size_t>(2 * g + 1)], region);
  }
}

void Renderer::draw_idps(const RenderOptions& opt) noexcept {
  const int w = camera_.width(), h = camera_.height();
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, w, h, 0, -1, 1);  // window coordinates, y down
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glColor3ub(kIdpRgb[0], kIdpRgb[1], kIdpRgb[2]);
  glLineWidth(2.0F);
  for (const Pixel& p : opt.idps) {
    const double x = p.u + 0.5, y = p.v + 0.5;
    glBegin(GL_LINE_LOOP);
    for (int s = 0; s < kFanSegments; ++s) {
      const double th = 2 * M_PI * s / kFanSegments;
      glVertex2d(x + 8 * std::cos(th), y + 8 * std::sin(th));
    }
    glEnd();
    glBegin(GL_LINES);
    glVertex2d(x - 4, y);
    glVertex2d(x + 4, y);
    glVertex2d(x, y - 4);
    glVertex2d(x, y + 4);
    glEnd();
  }
  glLineWidth(1.0F);
  glEnable(GL_DEPTH_TEST);
}

Pixel Renderer::ttp_pixel(const Tissue& t, int k) const noexcept {
  return camera_.project(t.ttp_position(k));
}

bool Renderer::ttp_visible(const Tissue& t, const hal::FrameBuffer& f, int k) const noexcept {
  if (f.data == nullptr || f.width != camera_.width() || f.height != camera_.height()) return false;
  const double r = 0.7 * scene_.targets[static_cast<std::size_t>(k)].radius_m;
  const Vec3 c0 = t.rest_position(t.ttp_node(k));
  const double du[5] = {0, r, -r, 0, 0}, dv[5] = {0, 0, 0, r, -r};
  for (int s = 0; s < 5; ++s) {
    const Vec3 p = s == 0 ? t.ttp_position(k) : t.surface_point(c0.x + du[s], c0.y + dv[s]);
    if (camera_.depth(p) <= 0) return false;
    const Pixel px = camera_.project(p);
    if (!camera_.in_image(px)) return false;
    const auto col = static_cast<std::size_t>(std::lround(px.u)),
               row = static_cast<std::size_t>(std::lround(px.v));
    const std::uint8_t* q = f.data + 3 * (row * static_cast<std::size_t>(f.width) + col);
    if (std::memcmp(q, kMarkerRgb.data(), 3) != 0) return false;
  }
  return true;
}

}  // namespace tissueq::sim
