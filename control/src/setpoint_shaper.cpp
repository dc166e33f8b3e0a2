#include "tissueq/control/setpoint_shaper.hpp"

#include <algorithm>
#include <cmath>

namespace tissueq::control {

namespace {

constexpr double kEps = 1e-12;

// One axis, one period: speed toward the target, never faster than the speed
// from which the axis can still stop on it, and changed by at most a*dt.
void step_axis(double& x, double& v, double target, const ShaperLimits& l) noexcept {
  const double dt = l.period_s;
  const double a = l.max_accel_m_s2;
  const double d = target - x;
  // Reachable exactly this period from rest-ish: land on the target.
  if (std::fabs(d) <= a * dt * dt && std::fabs(v) <= a * dt) {
    x = target;
    v = 0.0;
    return;
  }
  // Discrete stopping speed: the speed from which decelerating by a*dt each
  // period covers at most |d| (sum of a*dt*k*dt for k = 1..n).
  const double n = std::floor((-1.0 + std::sqrt(1.0 + 8.0 * std::fabs(d) / (a * dt * dt))) / 2.0);
  const double v_stop = std::max(a * dt * n, 0.0);
  const double v_want = std::copysign(std::min(l.max_speed_m_s, v_stop), d);
  v = std::clamp(v_want, v - a * dt, v + a * dt);
  v = std::clamp(v, -l.max_speed_m_s, l.max_speed_m_s);
  double nx = x + v * dt;
  // Never pass the target: land on it instead.
  if ((target - x) * (target - nx) < 0.0) {
    nx = target;
    v = 0.0;
  }
  x = nx;
}

}  // namespace

ShaperLimits limits_for_move(double step_m, double move_s, double period_s,
                             double margin) noexcept {
  ShaperLimits l;
  l.period_s = period_s;
  // Triangular profile over move_s: peak speed 2D/T, acceleration 4D/T^2.
  l.max_speed_m_s = margin * 2.0 * step_m / move_s;
  l.max_accel_m_s2 = margin * margin * 4.0 * step_m / (move_s * move_s);
  return l;
}

rt::Status SetpointShaper::configure(const ShaperLimits& l) noexcept {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(l.max_speed_m_s) || !positive(l.max_accel_m_s2) || !positive(l.period_s)) {
    return rt::Status::error(rt::Reason::kInvalidArgument);
  }
  lim_ = l;
  return rt::Status::ok();
}

void SetpointShaper::reset(const std::array<hal::Vec2, rt::kGraspers>& at) noexcept {
  pos_ = at;
  target_ = at;
  vel_ = {};
}

const std::array<hal::Vec2, rt::kGraspers>& SetpointShaper::step() noexcept {
  for (int k = 0; k < rt::kGraspers; ++k) {
    step_axis(pos_[k].x, vel_[k].x, target_[k].x, lim_);
    step_axis(pos_[k].y, vel_[k].y, target_[k].y, lim_);
  }
  return pos_;
}

bool SetpointShaper::settled() const noexcept {
  for (int k = 0; k < rt::kGraspers; ++k) {
    if (std::fabs(pos_[k].x - target_[k].x) > kEps || std::fabs(pos_[k].y - target_[k].y) > kEps ||
        vel_[k].x != 0.0 || vel_[k].y != 0.0) {
      return false;
    }
  }
  return true;
}

}  // namespace tissueq::control
