// CanMaster start-up, motion, quick stop and shutdown against in-process drives.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "alloc_guard.hpp"
#include "rig.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace rt = tissueq::rt;
using tissueq::hal_can::CanMaster;
using tissueq::hal_can::test::Rig;
using Phase = CanMaster::Phase;

TEST(CanMaster, StartupConfiguresEveryDriveAndEnablesWithoutAJump) {
  Rig r;
  ASSERT_EQ(r.startup(), Phase::kRunning) << r.m.failure_text();
  for (std::size_t a = 0; a < 4; ++a) {
    const fi::Drive& d = r.drives[a];
    EXPECT_EQ(d.state(), fi::DriveState::kOperationEnabled) << a;
    EXPECT_EQ(d.nmt_state(), fi::NmtState::kOperational) << a;
    EXPECT_EQ(d.od().get(0x1017, 0), 20u);
    EXPECT_EQ(d.od().get(0x6061, 0), 8u);
    EXPECT_EQ(d.od().get(0x1800, 2), 1u);
    EXPECT_EQ(d.od().get(0x6065, 0), 2000u);
    // +-0.05 m at 1e6 counts/m, sign +1, offset 0.
    EXPECT_EQ(static_cast<std::int32_t>(d.od().get(0x607D, 1)), -50000);
    EXPECT_EQ(static_cast<std::int32_t>(d.od().get(0x607D, 2)), 50000);
    // 2000 us = 200 x 10^-5 s.
    EXPECT_EQ(d.od().get(0x60C2, 1), 200u);
    EXPECT_EQ(static_cast<std::int8_t>(d.od().get(0x60C2, 2)), -5);
    EXPECT_EQ(r.m.identity(a).device_type & 0xFFFFu, 0x0192u);
    EXPECT_EQ(r.m.identity(a).product_code, 0x54510402u);
    EXPECT_EQ(r.m.identity(a).revision, 0x00010000u);
  }
  // Nothing moved while enabling: the targets were the actual positions.
  EXPECT_EQ(r.drives[0].position(), 1000);
  EXPECT_EQ(r.drives[1].position(), -2000);
  EXPECT_EQ(r.drives[2].position(), 3000);
  EXPECT_EQ(r.drives[3].position(), 0);
  hal::ArmState st;
  rt::Status w;
  // The first cycle commands where the master last saw the axes.
  ASSERT_TRUE(r.first(st));
  EXPECT_DOUBLE_EQ(st.position_m[0].x, 0.001);
  EXPECT_DOUBLE_EQ(st.position_m[0].y, -0.002);
  EXPECT_DOUBLE_EQ(st.position_m[1].x, 0.003);
  EXPECT_DOUBLE_EQ(st.position_m[1].y, 0.0);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(r.cycle(r.hold(st), st, &w), rt::Status::ok()) << i;
    EXPECT_TRUE(w);
  }
  EXPECT_EQ(r.drives[1].position(), -2000);
  ASSERT_EQ(st.axis_count, 4);
  for (int a = 0; a < st.axis_count; ++a) {
    const hal::AxisState& ax = st.axes[static_cast<std::size_t>(a)];
    EXPECT_TRUE(ax.enabled);
    EXPECT_TRUE(ax.feedback_fresh);
    EXPECT_FALSE(ax.fault);
  }
}

TEST(CanMaster, CspMotionReachesTheCommandedCartesianPoint) {
  Rig r({0, 0, 0, 0});
  r.cfg.axes[3].sign = -1;  // grasper 2 y runs against its drive
  r.cfg.axes[3].offset_counts = 500;
  ASSERT_EQ(r.startup(), Phase::kRunning) << r.m.failure_text();
  hal::ArmState st;
  ASSERT_TRUE(r.first(st));
  EXPECT_DOUBLE_EQ(st.position_m[1].y, 0.0005);  // -(0 - 500) / 1e6
  hal::ArmCommand goal;
  goal.position_m = {hal::Vec2{0.002, -0.001}, hal::Vec2{0.0015, 0.003}};
  // Ramp the setpoint at 0.05 m/s (100 counts per 2 ms cycle), well inside the
  // drives' 200000 counts/s.
  hal::ArmCommand sp;
  sp.position_m = st.position_m;
  auto toward = [](double& v, double g) {
    v += std::abs(g - v) < 1e-4 ? g - v : (g > v ? 1e-4 : -1e-4);
  };
  for (int i = 0; i < 200; ++i) {
    for (int g = 0; g < 2; ++g) {
      toward(sp.position_m[g].x, goal.position_m[g].x);
      toward(sp.position_m[g].y, goal.position_m[g].y);
    }
    ASSERT_FALSE(r.cycle(sp, st).is_fail_safe()) << i << " " << rt::to_string(r.m.fault().reason);
  }
  EXPECT_EQ(r.drives[0].position(), 2000);
  EXPECT_EQ(r.drives[1].position(), -1000);
  EXPECT_EQ(r.drives[2].position(), 1500);
  EXPECT_EQ(r.drives[3].position(), 500 - 3000);
  EXPECT_NEAR(st.position_m[1].y, 0.003, 1e-9);
  EXPECT_NEAR(st.position_m[0].x, 0.002, 1e-9);
}

TEST(CanMaster, OutOfTravelSetpointIsRefusedAndNothingSent) {
  Rig r;
  ASSERT_EQ(r.startup(), Phase::kRunning);
  hal::ArmCommand c;
  c.position_m[1].x = 0.06;
  fi::Outbox o;
  EXPECT_EQ(r.m.write_cycle(c, o), rt::Status::error(rt::Reason::kOutOfRange));
  EXPECT_EQ(o.size(), 0u);
}

TEST(CanMaster, CycleCallsBeforeStartupAreRefused) {
  Rig r;
  ASSERT_TRUE(r.m.configure(r.cfg));
  hal::ArmState st;
  fi::Outbox o;
  EXPECT_EQ(r.m.read_cycle(0, st, o), rt::Status::error(rt::Reason::kNotEnabled));
  EXPECT_EQ(r.m.write_cycle({}, o), rt::Status::error(rt::Reason::kNotEnabled));
  EXPECT_EQ(o.size(), 0u);
}

TEST(CanMaster, SteadyCyclesDoNotAllocate) {
  Rig r;
  ASSERT_EQ(r.startup(), Phase::kRunning);
  hal::ArmState st;
  ASSERT_TRUE(r.first(st));
  const hal::ArmCommand c = r.hold(st);
  tissueq::test::AllocGuard g;
  int ok = 0;
  for (int i = 0; i < 300; ++i) ok += r.cycle(c, st).is_ok() ? 1 : 0;
  EXPECT_EQ(g.count(), 0u);
  EXPECT_EQ(ok, 300);
}

TEST(CanMaster, QuickStopStopsEveryAxisAndHolds) {
  Rig r;
  ASSERT_EQ(r.startup(), Phase::kRunning);
  hal::ArmState st;
  ASSERT_TRUE(r.first(st));
  fi::Outbox o;
  EXPECT_TRUE(r.m.quick_stop(o));
  ASSERT_EQ(o.size(), 5u);  // four RPDO1 then SYNC
  for (std::size_t i = 0; i < 4; ++i) {
    fi::CspCommand c;
    ASSERT_EQ(fi::decode_rpdo1(o[i], c), fi::Result::kOk);
    EXPECT_EQ(c.controlword, fi::controlword::kQuickStop);
  }
  EXPECT_EQ(o[4].id, 0x080u);
  r.send(o);
  EXPECT_EQ(r.m.phase(), Phase::kFailSafe);
  rt::Status w;
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(r.cycle(r.hold(st), st, &w).is_fail_safe());
    EXPECT_EQ(w, rt::Status::fail_safe(rt::Reason::kFaultLatched));
  }
  for (const fi::Drive& d : r.drives) {
    EXPECT_NE(d.state(), fi::DriveState::kOperationEnabled);
    EXPECT_EQ(d.velocity(), 0.0);
  }
}

TEST(CanMaster, ShutdownDisablesAndReturnsToPreOperational) {
  Rig r;
  ASSERT_EQ(r.startup(), Phase::kRunning);
  hal::ArmState st;
  ASSERT_TRUE(r.first(st));
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(r.cycle(r.hold(st), st));
  ASSERT_EQ(r.shutdown(), Phase::kOff) << r.m.failure_text();
  for (const fi::Drive& d : r.drives) {
    EXPECT_EQ(d.state(), fi::DriveState::kSwitchOnDisabled);
    EXPECT_EQ(d.nmt_state(), fi::NmtState::kPreOperational);
  }
}

TEST(CanMaster, AFaultedDriveGetsOneResetAtStartup) {
  Rig r;
  fi::Outbox o;
  ASSERT_TRUE(r.m.configure(r.cfg));
  r.power_on();
  r.drives[1].raise_fault(0x5530, o);
  r.bus.rx.clear();
  r.m.begin_startup(r.bus.now_us);
  ASSERT_EQ(r.run(20000, Phase::kRunning), Phase::kRunning) << r.m.failure_text();
  EXPECT_EQ(r.drives[1].state(), fi::DriveState::kOperationEnabled);
  hal::ArmState st;
  fi::Outbox tx;
  EXPECT_TRUE(r.m.read_cycle(r.bus.now_us, st, tx));  // the start-up EMCY is not a fault now
}

TEST(CanMaster, ADriveThatStaysInFaultFailsStartupNamingIt) {
  Rig r;
  ASSERT_TRUE(r.m.configure(r.cfg));
  r.power_on();
  r.m.begin_startup(r.bus.now_us);
  int resets_seen = 0;
  r.each_period = [&] {
    fi::Drive& d = r.drives[2];
    if (d.nmt_state() == fi::NmtState::kOperational && d.state() != fi::DriveState::kFault &&
        d.state() != fi::DriveState::kFaultReactionActive) {
      ++resets_seen;
      fi::Outbox o;
      d.raise_fault(0x2310, o);  // the cause persists: the fault comes straight back
      for (std::size_t i = 0; i < o.size(); ++i) r.bus.deliver(o[i], &d);
    }
  };
  ASSERT_EQ(r.run(20000, Phase::kRunning), Phase::kFailed);
  const std::string text = r.m.failure_text();
  EXPECT_NE(text.find("drive 3"), std::string::npos) << text;
  EXPECT_NE(text.find("fault"), std::string::npos) << text;
  EXPECT_NE(text.find("EMCY 0x2310"), std::string::npos) << text;
  EXPECT_EQ(r.m.failure_reason(), rt::Reason::kDeviceFault);
  EXPECT_EQ(resets_seen, 2);  // entering operation, then the one reset
}

TEST(CanMaster, SilentNodesGetAResetCommunicationThenStartupTimesOut) {
  Rig r;
  r.cfg.axes[3].node = 9;  // nobody is node 9
  ASSERT_TRUE(r.m.configure(r.cfg));
  r.power_on();
  r.m.begin_startup(r.bus.now_us);
  ASSERT_EQ(r.run(20000, Phase::kRunning), Phase::kFailed);
  EXPECT_EQ(r.m.failure_reason(), rt::Reason::kTimeout);
  EXPECT_NE(std::string(r.m.failure_text()).find("drive 9"), std::string::npos);
}
