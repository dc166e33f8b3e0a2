#include "kinematics_reader.hpp"

#include <cmath>
#include <cstdio>

namespace tissueq::system::detail {

namespace {
constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

std::string limits_error(const kinematics::RcmLimits& l) {
  if (!(l.yaw_min_rad < l.yaw_max_rad)) return "yaw_deg: expected [min, max] with min < max";
  if (!(l.pitch_min_rad < l.pitch_max_rad)) return "pitch_deg: expected [min, max] with min < max";
  if (l.yaw_min_rad < -3.14159265358979323846 || l.yaw_max_rad > 3.14159265358979323846)
    return "yaw_deg: outside [-180, 180] deg";
  if (!(l.pitch_min_rad > -kRadPerDeg * 90) || !(l.pitch_max_rad < kRadPerDeg * 90))
    return "pitch_deg: must lie inside (-90, 90) deg (at +-90 the yaw is undefined)";
  if (!(l.insertion_min_m < l.insertion_max_m))
    return "insertion_m: expected [min, max] with min < max";
  if (!(l.near_port_m > 0.0) || l.near_port_m > l.insertion_min_m)
    return "near_port_m: expected 0 < near_port_m <= the insertion minimum";
  return "rates must be > 0";
}
}  // namespace

void read_instrument(const YamlReader& r, const YAML::Node& n, const std::string& field,
                     bool check_plane, kinematics::GrasperKinematics& g) {
  kinematics::RcmLimits& l = g.instrument.limits;
  const YAML::Node port = r.child(n, "port_m", field + ".port_m", true);
  const auto p = r.numbers<3>(port, field + ".port_m");
  g.instrument.port_m = kinematics::Vec3{p[0], p[1], p[2]};
  r.with(n, "plane_z_m", field + ".plane_z_m",
         [&](const YAML::Node& v, const std::string& f) { g.plane_z_m = r.number(v, f); });
  auto pair = [&](const char* key, double scale, double& lo, double& hi) {
    r.with(n, key, field + "." + key, [&](const YAML::Node& v, const std::string& f) {
      const auto a = r.numbers<2>(v, f);
      lo = a[0] * scale;
      hi = a[1] * scale;
    });
  };
  pair("yaw_deg", kRadPerDeg, l.yaw_min_rad, l.yaw_max_rad);
  pair("pitch_deg", kRadPerDeg, l.pitch_min_rad, l.pitch_max_rad);
  pair("insertion_m", 1.0, l.insertion_min_m, l.insertion_max_m);
  pair("max_rate_deg_s", kRadPerDeg, l.max_yaw_rate_rad_s, l.max_pitch_rate_rad_s);
  r.with(n, "near_port_m", field + ".near_port_m",
         [&](const YAML::Node& v, const std::string& f) { l.near_port_m = r.number(v, f); });
  r.with(n, "max_insertion_m_s", field + ".max_insertion_m_s",
         [&](const YAML::Node& v, const std::string& f) {
           l.max_insertion_rate_m_s = r.number(v, f);
         });
  r.with(n, "jaw", field + ".jaw",
         [&](const YAML::Node& v, const std::string& f) { g.jaw = r.boolean(v, f); });
  if (!kinematics::valid(l)) r.fail(n, field, limits_error(l));
  if (check_plane && !(g.instrument.port_m.z - g.plane_z_m > l.near_port_m))
    r.fail(port, field + ".port_m",
           "the port must be above its plane (plane_z_m) by more than near_port_m");
}

void read_kinematics(const YamlReader& r, const YAML::Node& n, const std::string& field,
                     kinematics::ArmKinematicsConfig& out) {
  if (!n.IsMap()) r.fail(n, field, "expected a map {type, instruments}");
  r.only_keys(n, field, {"type", "instruments"});
  const YAML::Node t = r.child(n, "type", field + ".type", true);
  const std::string type = r.text(t, field + ".type");
  if (type == "cartesian") {
    out = kinematics::ArmKinematicsConfig{};
    if (n["instruments"].IsDefined())
      r.fail(n["instruments"], field + ".instruments", "only for type rcm");
    return;
  }
  if (type != "rcm") r.fail(t, field + ".type", "expected cartesian or rcm, got '" + type + "'");
  out.mode = kinematics::Mode::kRcm;
  const YAML::Node list = r.child(n, "instruments", field + ".instruments", true);
  if (!list.IsSequence() || list.size() != static_cast<std::size_t>(rt::kGraspers))
    r.fail(list, field + ".instruments", "expected a list of 2 instruments (grasper 1, grasper 2)");
  for (std::size_t g = 0; g < list.size(); ++g) {
    const std::string f = YamlReader::indexed(field + ".instruments", g);
    r.record(f, list[g]);
    if (!list[g].IsMap()) r.fail(list[g], f, "expected a map {port_m, plane_z_m, ...}");
    r.only_keys(list[g], f,
                {"port_m", "plane_z_m", "yaw_deg", "pitch_deg", "insertion_m", "near_port_m",
                 "max_rate_deg_s", "max_insertion_m_s", "jaw"});
    read_instrument(r, list[g], f, true, out.graspers[g]);
  }
}

void read_jaw(const YamlReader& r, const YAML::Node& arm, hal_can::CanArmConfig& c) {
  kinematics::ArmKinematics kin;
  (void)kin.configure(c.kinematics);
  const YAML::Node n = arm["jaw"];
  const bool jaws = kin.jaw_axis(0) >= 0 || kin.jaw_axis(1) >= 0;
  if (!jaws) {
    if (n.IsDefined())
      r.fail(n, "arm.jaw", "only with a jaw axis (arm.kinematics.instruments[].jaw: true)");
    return;
  }
  if (!n.IsDefined())
    r.fail(arm, "arm.jaw",
           "required with a jaw axis: {closed, open, speed, tolerance, close_timeout_s, "
           "open_at_end}");
  if (!n.IsMap()) r.fail(n, "arm.jaw", "expected a map {closed, open, speed, ...}");
  r.only_keys(n, "arm.jaw",
              {"closed", "open", "speed", "tolerance", "close_timeout_s", "open_at_end"});
  hal_can::JawConfig& j = c.jaw;
  auto position = [&](const char* key, double& dst) {
    const std::string f = std::string("arm.jaw.") + key;
    const YAML::Node v = r.child(n, key, f, true);
    dst = r.number(v, f);
    for (int g = 0; g < rt::kGraspers; ++g) {
      const int a = kin.jaw_axis(g);
      if (a < 0) continue;
      const hal_can::AxisConfig& ax = c.axes[static_cast<std::size_t>(a)];
      if (dst < ax.min_m || dst > ax.max_m) {
        char travel[96];
        std::snprintf(travel, sizeof travel, "[%g, %g]", ax.min_m, ax.max_m);
        r.fail(v, f,
               v.Scalar() + " outside arm.axes[" + std::to_string(a) + "]'s travel " + travel +
                   " (its min_m, max_m)");
      }
    }
  };
  position("closed", j.closed);
  position("open", j.open);
  auto positive = [&](const char* key, double hi, double& dst) {
    r.with(n, key, std::string("arm.jaw.") + key, [&](const YAML::Node& v, const std::string& f) {
      dst = r.number(v, f);
      if (!(dst > 0.0) || dst > hi)
        r.fail(
            v, f,
            "expected > 0 and <= " + std::to_string(static_cast<long>(hi)) + ", got " + v.Scalar());
    });
  };
  positive("speed", 1e6, j.speed);
  positive("tolerance", 1e6, j.tolerance);
  double timeout_s = static_cast<double>(j.close_timeout_us) * 1e-6;
  positive("close_timeout_s", 600, timeout_s);
  j.close_timeout_us = static_cast<std::uint32_t>(timeout_s * 1e6);
  r.with(n, "open_at_end", "arm.jaw.open_at_end",
         [&](const YAML::Node& v, const std::string& f) { j.open_at_end = r.boolean(v, f); });
}

}  // namespace tissueq::system::detail
