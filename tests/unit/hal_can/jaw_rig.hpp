#pragma once
// Eight in-process drives: two RCM instruments (yaw, pitch, insertion, jaw;
// nodes 1-4 and 5-8), the jaws booting 0.6 rad open and closing to 0.05 rad
// at 1 rad/s on a 3 ms SYNC (test_can_master_jaw, test_jaw_report).
#include <cmath>

#include "rig.hpp"

namespace tissueq::hal_can::test {

namespace kin = tissueq::kinematics;

constexpr double kCountsPerRad = 1.0e5;
constexpr double kCountsPerM = 1.0e6;
inline const kin::Vec3 kPorts[2] = {{-0.01, 0.05, 0.062}, {0.106, 0.05, 0.062}};
inline const std::int32_t kInsertion0 =
    static_cast<std::int32_t>(std::lround(0.06 / std::cos(0.5) * 1e6));
constexpr std::int32_t kJawBoot = 60000;  // the emulated jaws boot 0.6 rad open
constexpr double kClosed = 0.05;          // rad
constexpr double kOpen = 0.5;

inline void make_rcm_jaws(CanArmConfig& c) {
  c.kinematics.mode = kin::Mode::kRcm;
  for (int g = 0; g < 2; ++g) {
    auto& k = c.kinematics.graspers[static_cast<std::size_t>(g)];
    k.instrument.port_m = kPorts[g];
    k.plane_z_m = 0.002;
    k.jaw = true;
    for (int j = 0; j < 4; ++j) {
      auto& a = c.axes[static_cast<std::size_t>(4 * g + j)];
      a.counts_per_m = j == 2 ? kCountsPerM : kCountsPerRad;
      a.min_m = j == 2 ? 0.02 : (j == 3 ? 0.0 : -1.0);
      a.max_m = j == 2 ? 0.2 : 1.0;
    }
  }
  c.jaw.closed = kClosed;
  c.jaw.open = kOpen;
  c.jaw.speed = 1.0;  // rad/s: 300 counts per 3 ms SYNC
  c.jaw.tolerance = 0.001;
  c.jaw.close_timeout_us = 2000000;
  c.period_us = 3000;  // eight CSP axes need >= 2733 us at 1 Mbit/s
}

inline Rig jaw_rig() {
  Rig r({50000, 0, kInsertion0, kJawBoot, -50000, 0, kInsertion0, kJawBoot}, {});
  make_rcm_jaws(r.cfg);
  return r;
}

}  // namespace tissueq::hal_can::test
