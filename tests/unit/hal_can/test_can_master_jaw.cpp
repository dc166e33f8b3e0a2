// CanMaster over eight in-process drives: two RCM instruments with a jaw axis
// each (yaw, pitch, insertion, jaw). The jaws close on their ramp before
// kRunning, hold through a fault's safe stop and the shutdown (never quick-
// stopped, never disabled), and open only at a clean end with open_at_end;
// the cycle with jaws (running and fail-safe) allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "alloc_guard.hpp"
#include "jaw_rig.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace kin = tissueq::kinematics;
namespace rt = tissueq::rt;
using tissueq::hal_can::CanArmConfig;
using tissueq::hal_can::CanMaster;
using tissueq::hal_can::JawPhase;
using tissueq::hal_can::JawRamp;
using tissueq::hal_can::test::jaw_rig;
using tissueq::hal_can::test::kInsertion0;
using tissueq::hal_can::test::kClosed;
using tissueq::hal_can::test::kOpen;
using tissueq::hal_can::test::make_rcm_jaws;
using tissueq::hal_can::test::Rig;
using Phase = CanMaster::Phase;

namespace {

std::int32_t rad_counts(double v) {
  return static_cast<std::int32_t>(std::lround(v * 1e5));
}

void expect_jaws_hold_closed(const Rig& r, const char* when) {
  for (std::size_t a : {3u, 7u}) {
    EXPECT_EQ(r.drives[a].state(), fi::DriveState::kOperationEnabled) << when << " axis " << a;
    EXPECT_NEAR(r.drives[a].position(), rad_counts(kClosed), 100) << when << " axis " << a;
  }
}

// Started, closed, a few cycles holding.
struct Running {
  Rig r = jaw_rig();
  hal::ArmState st;
  explicit Running(bool open_at_end = false) {
    r.cfg.jaw.open_at_end = open_at_end;
    EXPECT_EQ(r.startup(), Phase::kRunning) << r.m.failure_text();
    r.feed();  // the TPDOs answering the close's last SYNC
    EXPECT_TRUE(r.first(st));
    for (int i = 0; i < 20; ++i) EXPECT_TRUE(r.cycle(r.hold(st), st)) << i;
  }
};

}  // namespace

TEST(JawRamp, StepsAtMostMaxStepAndIsReachedWithinTheTolerance) {
  JawRamp j;
  EXPECT_EQ(j.phase(), JawPhase::kAbsent);
  j.start(1000);
  EXPECT_EQ(j.phase(), JawPhase::kIdle);
  EXPECT_EQ(j.step(1000, 300, 5), 1000);  // idle: holds
  j.move_to(100, true);
  EXPECT_EQ(j.step(1000, 300, 5), 700);
  EXPECT_EQ(j.step(800, 300, 5), 400);
  EXPECT_EQ(j.step(500, 300, 5), 100);
  EXPECT_EQ(j.phase(), JawPhase::kClosing);  // at the goal, the drive not yet
  EXPECT_EQ(j.step(106, 300, 5), 100);
  EXPECT_EQ(j.phase(), JawPhase::kClosing);
  EXPECT_EQ(j.step(104, 300, 5), 100);
  EXPECT_EQ(j.phase(), JawPhase::kClosed);
  EXPECT_EQ(j.reached_cycles(), 5u);
  EXPECT_EQ(j.close_cycles(), 5u);
  EXPECT_TRUE(j.closed_reached());
  EXPECT_EQ(j.step(0, 300, 5), 100);  // closed: holds, whatever the drive says
  j.move_to(400, false);
  EXPECT_EQ(j.step(100, 1000, 5), 400);
  EXPECT_EQ(j.step(400, 1000, 5), 400);
  EXPECT_EQ(j.phase(), JawPhase::kOpen);
  EXPECT_EQ(j.reached_cycles(), 2u);
  EXPECT_EQ(j.close_cycles(), 5u);
  EXPECT_TRUE(j.closed_reached());
  EXPECT_STREQ(tissueq::hal_can::to_string(JawPhase::kOpen), "open");
}

TEST(CanMasterJaw, EightDrivesStartAndTheJawsCloseBeforeRunning) {
  Rig r = jaw_rig();
  ASSERT_EQ(r.startup(), Phase::kRunning) << r.m.failure_text();
  ASSERT_EQ(r.m.n_axes(), 8u);
  for (int g = 0; g < 2; ++g) {
    const JawRamp& j = r.m.jaw(g);
    EXPECT_EQ(j.phase(), JawPhase::kClosed) << g;
    EXPECT_TRUE(j.closed_reached());
    // 0.55 rad at 1 rad/s: 184 SYNCs of ramp (300 counts each), then the
    // drive's lag behind its target.
    EXPECT_GE(j.reached_cycles(), 184u) << g;
    EXPECT_LE(j.reached_cycles(), 190u) << g;
    std::printf("jaw %d closed in %u SYNCs (%.0f ms)\n", g + 1, j.reached_cycles(),
                j.reached_cycles() * r.cfg.period_us * 1e-3);
    EXPECT_NEAR(r.m.jaw_position(g), kClosed, 0.001) << g;
  }
  expect_jaws_hold_closed(r, "after start-up");
  // The positioning drives held their enable positions meanwhile.
  EXPECT_EQ(r.drives[0].position(), 50000);
  EXPECT_EQ(r.drives[6].position(), kInsertion0);
  hal::ArmState st;
  r.feed();  // the TPDOs answering the close's last SYNC
  ASSERT_TRUE(r.first(st));
  EXPECT_EQ(st.axis_count, 8);
  EXPECT_NEAR(st.joints[3], kClosed, 0.001);
  // Running: the tips move, the jaws hold, nothing is allocated.
  hal::ArmCommand sp = r.hold(st);
  tissueq::test::AllocGuard guard;
  for (int i = 0; i < 100; ++i) {
    sp.position_m[0].x += 2e-5;
    rt::Status w;
    ASSERT_TRUE(r.cycle(sp, st, &w).is_ok()) << i;
    ASSERT_TRUE(w.is_ok()) << i;
  }
  EXPECT_EQ(guard.count(), 0u);
  expect_jaws_hold_closed(r, "running");
}

TEST(CanMasterJaw, AFaultStopHoldsTheJawsThroughTheShutdownAndNeverOpensThem) {
  Running run(/*open_at_end=*/true);
  Rig& r = run.r;
  fi::Outbox emcy;
  r.drives[1].raise_fault(0x5530, emcy);  // grasper 1's pitch drive faults
  for (std::size_t i = 0; i < emcy.size(); ++i) r.bus.deliver(emcy[i], &r.drives[1]);
  tissueq::test::AllocGuard guard;
  hal::ArmState st;
  fi::Outbox tx;
  r.bus.tick(r.cfg.period_us);
  r.feed();
  ASSERT_TRUE(r.m.read_cycle(r.bus.now_us, st, tx).is_fail_safe());
  // The stop: quick stop to the six positioning drives, enable operation at
  // the closed target to the two jaws.
  for (std::size_t a = 0; a < 8; ++a) {
    fi::CspCommand c;
    ASSERT_EQ(fi::decode_rpdo1(tx[a], c), fi::Result::kOk);
    const bool jaw = a == 3 || a == 7;
    EXPECT_EQ(c.controlword, jaw ? fi::controlword::kEnableOperation : fi::controlword::kQuickStop)
        << a;
    if (jaw) {
      EXPECT_EQ(c.target_position, rad_counts(kClosed)) << a;
    }
  }
  r.send(tx);
  for (int i = 0; i < 200; ++i) (void)r.cycle(r.hold(st), st);  // fail-safe cycles
  EXPECT_EQ(guard.count(), 0u);
  expect_jaws_hold_closed(r, "fail-safe");
  EXPECT_EQ(r.drives[0].state(), fi::DriveState::kSwitchOnDisabled);  // the quick stop ended
  ASSERT_EQ(r.shutdown(), Phase::kOff) << r.m.failure_text();
  EXPECT_FALSE(r.m.jaw_open_commanded());  // open_at_end, but a fault stop
  EXPECT_EQ(r.m.jaw(0).phase(), JawPhase::kClosed);
  expect_jaws_hold_closed(r, "after shutdown");
  EXPECT_EQ(r.drives[3].nmt_state(), fi::NmtState::kPreOperational);
  EXPECT_EQ(r.drives[3].od().get(0x1016, 1), 0u);  // no heartbeat event once we are gone
  EXPECT_EQ(r.drives[4].state(), fi::DriveState::kSwitchOnDisabled);
  // Well after the master fell silent: still holding.
  for (int i = 0; i < 100; ++i) {
    r.bus.tick(10000);
    r.feed();
  }
  expect_jaws_hold_closed(r, "1 s after shutdown");
}

TEST(CanMasterJaw, ACleanRunWithOpenAtEndOpensTheJawsThenShutsThemDown) {
  Running run(/*open_at_end=*/true);
  Rig& r = run.r;
  ASSERT_EQ(r.shutdown(), Phase::kOff) << r.m.failure_text();
  EXPECT_TRUE(r.m.jaw_open_commanded());
  for (int g = 0; g < 2; ++g) {
    EXPECT_EQ(r.m.jaw(g).phase(), JawPhase::kOpen) << g;
    EXPECT_TRUE(r.m.jaw(g).closed_reached()) << g;
    EXPECT_NEAR(r.m.jaw_position(g), kOpen, 0.001) << g;
  }
  for (std::size_t a = 0; a < 8; ++a)
    EXPECT_EQ(r.drives[a].state(), fi::DriveState::kSwitchOnDisabled) << a;
  EXPECT_NEAR(r.drives[3].position(), rad_counts(kOpen), 100);
}

TEST(CanMasterJaw, WithoutOpenAtEndTheJawsStayClosedAfterACleanRun) {
  Running run(/*open_at_end=*/false);
  Rig& r = run.r;
  ASSERT_EQ(r.shutdown(), Phase::kOff) << r.m.failure_text();
  EXPECT_FALSE(r.m.jaw_open_commanded());
  expect_jaws_hold_closed(r, "after shutdown");
  EXPECT_EQ(r.drives[0].state(), fi::DriveState::kSwitchOnDisabled);
}

TEST(CanMasterJaw, ACloseThatTakesTooLongFailsTheStartUpNamingTheJaw) {
  Rig r = jaw_rig();
  r.cfg.jaw.speed = 0.01;  // 55 s for 0.55 rad
  r.cfg.jaw.close_timeout_us = 300000;
  ASSERT_EQ(r.startup(), Phase::kFailed);
  EXPECT_EQ(r.m.failure_reason(), rt::Reason::kTimeout);
  EXPECT_NE(std::strstr(r.m.failure_text(), "jaw close: arm.jaw.closed not reached"), nullptr)
      << r.m.failure_text();
  EXPECT_NE(std::strstr(r.m.failure_text(), "drive 4"), nullptr) << r.m.failure_text();
  EXPECT_EQ(r.m.jaw(0).phase(), JawPhase::kClosing);
}

TEST(CanMasterJaw, ValidateRefusesJawSettingsOutsideTheJawTravel) {
  CanArmConfig c;
  c.axis_count = 8;
  for (std::size_t a = 0; a < 8; ++a) c.axes[a].node = static_cast<std::uint8_t>(a + 1);
  make_rcm_jaws(c);
  EXPECT_TRUE(tissueq::hal_can::validate(c));
  auto refused = [&](auto&& change) {
    CanArmConfig b = c;
    change(b);
    return !tissueq::hal_can::validate(b);
  };
  EXPECT_TRUE(refused([](CanArmConfig& b) { b.jaw.closed = -0.1; }));  // below min_m 0
  EXPECT_TRUE(refused([](CanArmConfig& b) { b.jaw.open = 1.5; }));
  EXPECT_TRUE(refused([](CanArmConfig& b) { b.jaw.speed = 0.0; }));
  EXPECT_TRUE(refused([](CanArmConfig& b) { b.jaw.tolerance = NAN; }));
  EXPECT_TRUE(refused([](CanArmConfig& b) { b.jaw.close_timeout_us = 0; }));
  // Without jaw axes the jaw settings are not looked at.
  CanArmConfig six = c;
  six.axis_count = 6;
  six.kinematics.graspers[0].jaw = six.kinematics.graspers[1].jaw = false;
  six.jaw.speed = 0.0;
  EXPECT_TRUE(tissueq::hal_can::validate(six));
}
