// CanMaster over six in-process drives with RCM kinematics (two instruments of
// yaw, pitch, insertion): start-up of every node, the grasper positions turned
// into joint counts by the kinematics layer and the joints' feedback back into
// tip positions, refusals near the port and beyond a joint limit (nothing
// sent), the bus-load rule for six axes, and an allocation-free cycle.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "rig.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace kin = tissueq::kinematics;
namespace rt = tissueq::rt;
using tissueq::hal_can::CanArmConfig;
using tissueq::hal_can::CanMaster;
using tissueq::hal_can::test::Rig;
using Phase = CanMaster::Phase;

namespace {

constexpr double kCountsPerRad = 1.0e5;
constexpr double kCountsPerM = 1.0e6;
constexpr double kPlaneZ = 0.002;
const kin::Vec3 kPorts[2] = {{-0.01, 0.05, 0.062}, {0.106, 0.05, 0.062}};

// yaw +-0.5 rad, pitch 0, the tip on the plane: insertion 0.06 / cos(0.5).
const std::int32_t kInsertion0 = static_cast<std::int32_t>(std::lround(0.06 / std::cos(0.5) * 1e6));

void make_rcm(CanArmConfig& c) {
  c.kinematics.mode = kin::Mode::kRcm;
  for (int g = 0; g < 2; ++g) {
    c.kinematics.graspers[static_cast<std::size_t>(g)].instrument.port_m = kPorts[g];
    c.kinematics.graspers[static_cast<std::size_t>(g)].plane_z_m = kPlaneZ;
    for (int j = 0; j < 3; ++j) {
      auto& a = c.axes[static_cast<std::size_t>(3 * g + j)];
      a.counts_per_m = j < 2 ? kCountsPerRad : kCountsPerM;
      a.min_m = j < 2 ? -1.0 : 0.02;
      a.max_m = j < 2 ? 1.0 : 0.2;
    }
  }
  c.period_us = 2500;  // six CSP axes do not fit 2 ms at 1 Mbit/s
}

Rig rcm_rig() {
  Rig r({50000, 0, kInsertion0, -50000, 0, kInsertion0}, {});
  make_rcm(r.cfg);
  return r;
}

std::int32_t counts(double v, double per) {
  return static_cast<std::int32_t>(std::round(v * per));
}

}  // namespace

TEST(CanMasterRcm, SixDrivesStartAndTheTipsMoveThroughTheKinematics) {
  Rig r = rcm_rig();
  ASSERT_EQ(r.startup(), Phase::kRunning) << r.m.failure_text();
  ASSERT_EQ(r.m.n_axes(), 6u);
  for (std::size_t a = 0; a < 6; ++a) {
    EXPECT_EQ(r.drives[a].state(), fi::DriveState::kOperationEnabled) << a;
    EXPECT_EQ(r.drives[a].od().get(0x60C2, 1), 250u) << a;  // 2500 us
  }
  EXPECT_EQ(static_cast<std::int32_t>(r.drives[0].od().get(0x607D, 2)), 100000);  // 1 rad
  EXPECT_EQ(static_cast<std::int32_t>(r.drives[2].od().get(0x607D, 1)), 20000);   // 2 cm
  hal::ArmState st;
  ASSERT_TRUE(r.first(st));
  EXPECT_EQ(st.axis_count, 6);
  ASSERT_TRUE(st.has_joints);
  EXPECT_DOUBLE_EQ(st.joints[0], 0.5);
  const double d0 = kInsertion0 / kCountsPerM;
  EXPECT_NEAR(st.position_m[0].x, kPorts[0].x + d0 * std::sin(0.5), 1e-12);
  EXPECT_NEAR(st.position_m[1].x, kPorts[1].x - d0 * std::sin(0.5), 1e-12);
  EXPECT_NEAR(st.position_m[0].y, 0.05, 1e-12);
  // Ramp both tips (0.1 mm per cycle) to a goal off the start in x and y.
  hal::ArmCommand goal;
  goal.position_m = {hal::Vec2{st.position_m[0].x + 0.005, 0.053},
                     hal::Vec2{st.position_m[1].x - 0.004, 0.046}};
  hal::ArmCommand sp;
  sp.position_m = st.position_m;
  auto toward = [](double& v, double g) {
    v += std::abs(g - v) < 1e-4 ? g - v : (g > v ? 1e-4 : -1e-4);
  };
  tissueq::test::AllocGuard guard;
  for (int i = 0; i < 150; ++i) {
    for (int g = 0; g < 2; ++g) {
      toward(sp.position_m[g].x, goal.position_m[g].x);
      toward(sp.position_m[g].y, goal.position_m[g].y);
    }
    rt::Status w;
    ASSERT_TRUE(r.cycle(sp, st, &w).is_ok()) << i << " " << rt::to_string(r.m.fault().reason);
    ASSERT_TRUE(w.is_ok()) << i << " " << rt::to_string(w.reason);
  }
  EXPECT_EQ(guard.count(), 0u);
  for (int g = 0; g < 2; ++g) {
    kin::RcmInstrument in;
    in.port_m = kPorts[g];
    kin::RcmJoints q;
    const auto& p = goal.position_m[static_cast<std::size_t>(g)];
    ASSERT_EQ(kin::rcm_inverse(in, kin::Vec3{p.x, p.y, kPlaneZ}, q), kin::Refusal::kNone);
    EXPECT_EQ(r.drives[3 * g].position(), counts(q.yaw_rad, kCountsPerRad)) << g;
    EXPECT_EQ(r.drives[3 * g + 1].position(), counts(q.pitch_rad, kCountsPerRad)) << g;
    EXPECT_EQ(r.drives[3 * g + 2].position(), counts(q.insertion_m, kCountsPerM)) << g;
    // Feedback: the drives' counts through FK, within the counts' resolution
    // (1e-5 rad at 7 cm: under a micrometre).
    EXPECT_NEAR(st.position_m[static_cast<std::size_t>(g)].x, p.x, 2e-6) << g;
    EXPECT_NEAR(st.position_m[static_cast<std::size_t>(g)].y, p.y, 2e-6) << g;
  }
}

TEST(CanMasterRcm, RefusesAPoseNearThePortOrBeyondAJointLimitAndSendsNothing) {
  Rig r = rcm_rig();
  ASSERT_EQ(r.startup(), Phase::kRunning) << r.m.failure_text();
  hal::ArmState st;
  ASSERT_TRUE(r.first(st));
  hal::ArmCommand c = r.hold(st);
  c.position_m[1] = {kPorts[1].x - 0.2, 0.05};  // yaw -73 deg: beyond -1 rad
  fi::Outbox o;
  EXPECT_EQ(r.m.write_cycle(c, o), rt::Status::error(rt::Reason::kJointLimit));
  EXPECT_EQ(o.size(), 0u);
  EXPECT_EQ(r.m.last_refusal().grasper, 1);
  EXPECT_EQ(r.m.last_refusal().refusal, kin::Refusal::kYawLimit);
  // Near the port: a plane that passes 5 mm under it (the kinematics refuse).
  Rig near = rcm_rig();
  near.cfg.kinematics.graspers[0].plane_z_m = kPorts[0].z - 0.005;
  EXPECT_FALSE(near.m.configure(near.cfg));
  // Within the joint limits but outside the axis travel: the axis refuses.
  Rig tight = rcm_rig();
  tight.cfg.axes[2].max_m = 0.07;
  ASSERT_EQ(tight.startup(), Phase::kRunning) << tight.m.failure_text();
  ASSERT_TRUE(tight.first(st));
  c = tight.hold(st);
  c.position_m[0].x += 0.02;  // insertion 7.6 cm
  o.clear();
  EXPECT_EQ(tight.m.write_cycle(c, o), rt::Status::error(rt::Reason::kOutOfRange));
  EXPECT_EQ(o.size(), 0u);
}

TEST(CanMasterRcm, SixAxesNeedAPeriodTheBusCarriesAndTheirKinematics) {
  CanArmConfig c;
  c.axis_count = 6;
  make_rcm(c);
  EXPECT_TRUE(tissueq::hal_can::validate(c));
  EXPECT_EQ(tissueq::hal_can::min_period_us(c), 2070u);  // 1435 bits + the 10 ms heartbeat
  c.period_us = 2000;
  EXPECT_FALSE(tissueq::hal_can::validate(c));
  c.period_us = 2070;
  EXPECT_TRUE(tissueq::hal_can::validate(c));
  c.period_us = 2069;
  EXPECT_FALSE(tissueq::hal_can::validate(c));
  c.period_us = 2500;
  c.kinematics.mode = kin::Mode::kCartesian;  // 4 axes, but 6 configured
  EXPECT_FALSE(tissueq::hal_can::validate(c));
  make_rcm(c);
  c.axes[5].node = 1;  // repeated among the six
  EXPECT_FALSE(tissueq::hal_can::validate(c));
  c.axes[5].node = 6;
  c.axes[6].node = 1;  // a node beyond axis_count is not looked at
  EXPECT_TRUE(tissueq::hal_can::validate(c));
  // With jaws: 8 axes, 2733 us.
  c.axis_count = 8;
  c.kinematics.graspers[0].jaw = c.kinematics.graspers[1].jaw = true;
  c.axes[6].node = 7;
  c.period_us = 2733;
  EXPECT_TRUE(tissueq::hal_can::validate(c));
  EXPECT_EQ(tissueq::hal_can::min_period_us(c), 2733u);
}
