#include "tissueq/kinematics/arm_kinematics.hpp"

#include <cmath>
#include <cstdio>

namespace tissueq::kinematics {

namespace {
std::size_t at(int i) noexcept {
  return static_cast<std::size_t>(i);
}
}  // namespace

const char* to_string(AxisRole r) noexcept {
  switch (r) {
    case AxisRole::kX:
      return "x";
    case AxisRole::kY:
      return "y";
    case AxisRole::kYaw:
      return "yaw";
    case AxisRole::kPitch:
      return "pitch";
    case AxisRole::kInsertion:
      return "insertion";
    case AxisRole::kJaw:
      return "jaw";
  }
  return "unknown";
}

void describe(const Refused& r, char* buf, std::size_t n) noexcept {
  if (buf == nullptr || n == 0) return;
  if (!r) {
    buf[0] = '\0';
    return;
  }
  std::snprintf(buf, n, "grasper %d: %s", r.grasper + 1, to_string(r.refusal));
}

ArmKinematics::ArmKinematics() noexcept {
  (void)configure(ArmKinematicsConfig{});
}

rt::Status ArmKinematics::configure(const ArmKinematicsConfig& cfg) noexcept {
  if (cfg.mode == Mode::kRcm) {
    for (const GrasperKinematics& g : cfg.graspers) {
      if (!valid(g.instrument.limits) || !std::isfinite(g.plane_z_m) ||
          !std::isfinite(g.instrument.port_m.x) || !std::isfinite(g.instrument.port_m.y) ||
          !(g.instrument.port_m.z - g.plane_z_m > g.instrument.limits.near_port_m))
        return rt::Status::error(rt::Reason::kInvalidArgument);
    }
  }
  cfg_ = cfg;
  int n = 0;
  for (int g = 0; g < rt::kGraspers; ++g) {
    first_[at(g)] = n;
    if (cfg.mode == Mode::kCartesian) {
      role_[at(n++)] = AxisRole::kX;
      role_[at(n++)] = AxisRole::kY;
      continue;
    }
    role_[at(n++)] = AxisRole::kYaw;
    role_[at(n++)] = AxisRole::kPitch;
    role_[at(n++)] = AxisRole::kInsertion;
    if (cfg.graspers[at(g)].jaw) role_[at(n++)] = AxisRole::kJaw;
  }
  axes_ = n;
  return rt::Status::ok();
}

int ArmKinematics::jaw_axis(int grasper) const noexcept {
  if (cfg_.mode != Mode::kRcm || !cfg_.graspers[at(grasper)].jaw) return -1;
  return first_[at(grasper)] + 3;
}

RcmJoints ArmKinematics::rcm_joints(const Joints& q, int grasper) const noexcept {
  const std::size_t i = at(first_[at(grasper)]);
  return RcmJoints{q.q[i], q.q[i + 1], q.q[i + 2]};
}

Refused ArmKinematics::inverse(const std::array<rt::Vec2, rt::kGraspers>& tips,
                               Joints& q) const noexcept {
  if (cfg_.mode == Mode::kCartesian) {
    for (int g = 0; g < rt::kGraspers; ++g) {
      q.q[at(2 * g)] = tips[at(g)].x;
      q.q[at(2 * g + 1)] = tips[at(g)].y;
    }
    return Refused{};
  }
  std::array<RcmJoints, rt::kGraspers> j{};
  for (int g = 0; g < rt::kGraspers; ++g) {
    const GrasperKinematics& gk = cfg_.graspers[at(g)];
    const Vec3 t{tips[at(g)].x, tips[at(g)].y, gk.plane_z_m};
    const Refusal r = rcm_inverse(gk.instrument, t, j[at(g)]);
    if (r != Refusal::kNone) return Refused{r, g};
  }
  for (int g = 0; g < rt::kGraspers; ++g) {
    const std::size_t i = at(first_[at(g)]);
    q.q[i] = j[at(g)].yaw_rad;
    q.q[i + 1] = j[at(g)].pitch_rad;
    q.q[i + 2] = j[at(g)].insertion_m;
  }
  return Refused{};
}

Vec3 ArmKinematics::tip(const Joints& q, int grasper) const noexcept {
  if (cfg_.mode == Mode::kCartesian)
    return Vec3{q.q[at(2 * grasper)], q.q[at(2 * grasper + 1)], 0.0};
  return rcm_forward(cfg_.graspers[at(grasper)].instrument.port_m, rcm_joints(q, grasper));
}

void ArmKinematics::forward(const Joints& q,
                            std::array<rt::Vec2, rt::kGraspers>& tips) const noexcept {
  for (int g = 0; g < rt::kGraspers; ++g) {
    const Vec3 t = tip(q, g);
    tips[at(g)] = rt::Vec2{t.x, t.y};
  }
}

Refused ArmKinematics::check(const Joints& q) const noexcept {
  for (int g = 0; g < rt::kGraspers; ++g) {
    Refusal r = Refusal::kNone;
    if (cfg_.mode == Mode::kCartesian) {
      const Vec3 t = tip(q, g);
      if (!std::isfinite(t.x) || !std::isfinite(t.y)) r = Refusal::kNotFinite;
    } else {
      r = rcm_check(cfg_.graspers[at(g)].instrument.limits, rcm_joints(q, g));
    }
    if (r != Refusal::kNone) return Refused{r, g};
  }
  return Refused{};
}

Refused ArmKinematics::reaches(int grasper, rt::Vec2 lo, rt::Vec2 hi,
                               rt::Vec2& where) const noexcept {
  if (cfg_.mode == Mode::kCartesian) return Refused{};
  constexpr int kGrid = 33;
  const GrasperKinematics& gk = cfg_.graspers[at(grasper)];
  std::array<double, kGrid + 1> xs{}, ys{};
  for (int i = 0; i < kGrid; ++i) {
    xs[at(i)] = lo.x + (hi.x - lo.x) * i / (kGrid - 1);
    ys[at(i)] = lo.y + (hi.y - lo.y) * i / (kGrid - 1);
  }
  xs[kGrid] = std::fmin(std::fmax(gk.instrument.port_m.x, lo.x), hi.x);
  ys[kGrid] = std::fmin(std::fmax(gk.instrument.port_m.y, lo.y), hi.y);
  for (double x : xs) {
    for (double y : ys) {
      RcmJoints q{};
      const Refusal r = rcm_inverse(gk.instrument, Vec3{x, y, gk.plane_z_m}, q);
      if (r != Refusal::kNone) {
        where = rt::Vec2{x, y};
        return Refused{r, grasper};
      }
    }
  }
  return Refused{};
}

Refused ArmKinematics::check_rate(const Joints& from, const Joints& to,
                                  double dt_s) const noexcept {
  if (cfg_.mode == Mode::kCartesian) return Refused{};
  for (int g = 0; g < rt::kGraspers; ++g) {
    const Refusal r = rcm_check_rate(cfg_.graspers[at(g)].instrument.limits, rcm_joints(from, g),
                                     rcm_joints(to, g), dt_s);
    if (r != Refusal::kNone) return Refused{r, g};
  }
  return Refused{};
}

}  // namespace tissueq::kinematics
