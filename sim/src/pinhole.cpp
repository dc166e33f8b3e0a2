#include <cmath>

#include "tissueq/sim/camera.hpp"

namespace tissueq::sim {

namespace {
Vec3 sub(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
double dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3 unit(Vec3 a) {
  const double l = std::sqrt(dot(a, a));
  return {a.x / l, a.y / l, a.z / l};
}
Vec3 vec(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}
}  // namespace

PinholeCamera::PinholeCamera(const CameraSpec& c) noexcept
    : width_(c.resolution[0]),
      height_(c.resolution[1]),
      focal_px_(0.5 * c.resolution[1] / std::tan(0.5 * c.fov_y_deg * M_PI / 180.0)),
      eye_(vec(c.position_m)) {
  forward_ = unit(sub(vec(c.look_at_m), eye_));
  right_ = unit(cross(forward_, vec(c.up)));
  up_ = cross(right_, forward_);
}

std::array<double, 16> PinholeCamera::gl_view() const noexcept {
  const Vec3 r = right_, u = up_, f = forward_;
  // Rows: right, up, -forward; translation -R*eye. Column-major.
  return {r.x, u.x, -f.x, 0, r.y,           u.y,           -f.y,         0,
          r.z, u.z, -f.z, 0, -dot(r, eye_), -dot(u, eye_), dot(f, eye_), 1};
}

std::array<double, 16> PinholeCamera::gl_projection(double n, double f) const noexcept {
  // x_ndc = (2 fpx / W) x_c / z, y_ndc = (2 fpx / H) y_c / z with z = -z_eye:
  // window x = W/2 (1 + x_ndc) = W/2 + fpx x_c / z, as project().
  const double sx = 2.0 * focal_px_ / width_, sy = 2.0 * focal_px_ / height_;
  return {sx, 0, 0, 0, 0, sy, 0, 0, 0, 0, -(f + n) / (f - n), -1, 0, 0, -2.0 * f * n / (f - n), 0};
}

}  // namespace tissueq::sim
