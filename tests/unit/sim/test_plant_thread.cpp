// The threaded sim plant of `tissueq run` (hal_sim::PlantThread, the SimArm
// over its ThreadedPlantPort, hal::ArmStateTap): setpoints and samples pass
// through the mailboxes, resets are seen by the camera side only once done,
// the CAN arm's states move the plant's graspers, and the RT-side calls
// allocate nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "alloc_guard.hpp"
#include "tissueq/hal/arm_state_tap.hpp"
#include "tissueq/hal_sim/plant_thread.hpp"
#include "tissueq/hal_sim/sim_arm.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace hal = tissueq::hal;
namespace rt = tissueq::rt;
using tissueq::hal::ArmStateTap;
using tissueq::hal_sim::GrasperSource;
using tissueq::hal_sim::PlantThread;
using tissueq::hal_sim::SimArm;
using tissueq::hal_sim::ThreadedPlantPort;

namespace {

tissueq::sim::Scene c1() {
  return tissueq::system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/c1.yaml");
}

std::int64_t now_ns() {
  return rt::MonotonicClock{}.now_ns();
}

// A stand-in for the CAN arm: reports the positions it is given.
class FakeArm final : public hal::Arm {
 public:
  rt::Status enable() noexcept override { return rt::Status::ok(); }
  rt::Status disable() noexcept override { return rt::Status::ok(); }
  rt::Status quick_stop() noexcept override { return rt::Status::ok(); }
  rt::Status read(hal::ArmState& out) noexcept override {
    out = state;
    return status;
  }
  rt::Status write(const hal::ArmCommand&) noexcept override { return rt::Status::ok(); }
  hal::ArmState state;
  rt::Status status = rt::Status::ok();
};

}  // namespace

TEST(PlantThread, CommandsReachThePlantAndStatesComeBack) {
  PlantThread plant(c1(), GrasperSource::kCommands);
  ThreadedPlantPort port(plant);
  SimArm arm(port);
  hal::ArmState st;
  // Before enable the constructor's first state is there; axes not enabled.
  EXPECT_TRUE(arm.read(st).is_ok());
  EXPECT_FALSE(st.axes[0].enabled);
  EXPECT_NEAR(st.position_m[0].x, 0.036, 1e-12);  // grasped node (9, 12) at 4 mm
  EXPECT_NEAR(st.position_m[1].x, 0.060, 1e-12);
  hal::ArmCommand cmd;
  EXPECT_EQ(arm.write(cmd).reason, rt::Reason::kNotEnabled);
  ASSERT_TRUE(arm.enable().is_ok());
  cmd.position_m = {hal::Vec2{0.037, 0.047}, hal::Vec2{0.059, 0.049}};
  ASSERT_TRUE(arm.write(cmd).is_ok());
  // Nothing new until the plant thread has stepped: the same state, not fresh.
  EXPECT_TRUE(arm.read(st).is_ok());
  EXPECT_FALSE(st.axes[0].feedback_fresh);
  EXPECT_NEAR(st.position_m[0].x, 0.036, 1e-12);
  plant.step_once(now_ns());
  EXPECT_TRUE(arm.read(st).is_ok());
  EXPECT_TRUE(st.axes[0].feedback_fresh);
  EXPECT_TRUE(st.axes[3].enabled);
  EXPECT_EQ(st.position_m[0], (hal::Vec2{0.037, 0.047}));
  EXPECT_EQ(st.position_m[1], (hal::Vec2{0.059, 0.049}));
  EXPECT_EQ(plant.stats().steps, 1u);
}

TEST(PlantThread, TheArmRefusesBadSetpointsAndHoldsAfterAQuickStop) {
  PlantThread plant(c1(), GrasperSource::kCommands);
  ThreadedPlantPort port(plant);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  hal::ArmCommand cmd;
  cmd.position_m = {hal::Vec2{0.036, 0.048}, hal::Vec2{NAN, 0.048}};
  EXPECT_EQ(arm.write(cmd).reason, rt::Reason::kInvalidArgument);
  cmd.position_m[1] = {5.0, 0.048};  // far outside the workspace
  EXPECT_EQ(arm.write(cmd).reason, rt::Reason::kOutOfRange);
  plant.step_once(now_ns());
  hal::ArmState st;
  EXPECT_TRUE(arm.read(st).is_ok());
  EXPECT_NEAR(st.position_m[1].x, 0.060, 1e-12);  // nothing reached the plant
  // After a quick stop nothing more is sent: the graspers hold.
  ASSERT_TRUE(arm.quick_stop().is_ok());
  cmd.position_m = {hal::Vec2{0.037, 0.048}, hal::Vec2{0.060, 0.048}};
  EXPECT_EQ(arm.write(cmd).reason, rt::Reason::kNotEnabled);
}

TEST(PlantThread, StaleStatesAreMissingFeedback) {
  PlantThread plant(c1(), GrasperSource::kCommands);
  ThreadedPlantPort port(plant);
  SimArm arm(port, 2'000'000);  // 2 ms
  ASSERT_TRUE(arm.enable().is_ok());
  plant.step_once(now_ns());
  hal::ArmState st;
  EXPECT_TRUE(arm.read(st).is_ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(arm.read(st).reason, rt::Reason::kMissingFeedback);
  plant.step_once(now_ns());
  EXPECT_TRUE(arm.read(st).is_ok());
}

TEST(PlantThread, ResetIsSeenByTheCameraOnlyOnceDone) {
  PlantThread plant(c1(), GrasperSource::kCommands);
  ThreadedPlantPort port(plant);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  hal::ArmCommand cmd;
  cmd.position_m = {hal::Vec2{0.040, 0.048}, hal::Vec2{0.060, 0.048}};
  ASSERT_TRUE(arm.write(cmd).is_ok());
  plant.step_once(now_ns());
  tissueq::sim::Tissue snap(plant.scene());
  std::int64_t stamp = 0;
  std::uint64_t epoch = 99;
  ASSERT_TRUE(plant.snapshot(snap, stamp, epoch));
  EXPECT_EQ(epoch, 0u);
  EXPECT_EQ(snap.grasper_positions()[0].x, 0.040);
  plant.request_reset();
  EXPECT_FALSE(plant.snapshot(snap, stamp, epoch));  // the old episode's tissue
  plant.step_once(now_ns());
  ASSERT_TRUE(plant.snapshot(snap, stamp, epoch));
  EXPECT_EQ(epoch, 1u);
  EXPECT_NEAR(snap.grasper_positions()[0].x, 0.036, 1e-12);
  EXPECT_EQ(plant.stats().resets, 1u);
}

TEST(PlantThread, TheCanArmsStatesMoveTheGraspers) {
  PlantThread plant(c1(), GrasperSource::kArmState);
  FakeArm can;
  can.state.position_m = {hal::Vec2{0.0365, 0.0475}, hal::Vec2{0.0602, 0.0481}};
  ArmStateTap tap(can, &plant.arm_states());
  hal::ArmState st;
  can.status = rt::Status::error(rt::Reason::kMissingFeedback);
  EXPECT_EQ(tap.read(st).reason, rt::Reason::kMissingFeedback);  // passed through
  EXPECT_TRUE(tap.has_state());
  EXPECT_EQ(tap.last().position_m[0].x, 0.0365);
  plant.step_once(now_ns());
  tissueq::sim::Tissue snap(plant.scene());
  std::int64_t stamp = 0;
  std::uint64_t epoch = 0;
  ASSERT_TRUE(plant.snapshot(snap, stamp, epoch));
  EXPECT_EQ(snap.grasper_positions()[0], (hal::Vec2{0.0365, 0.0475}));
  EXPECT_EQ(snap.grasper_positions()[1], (hal::Vec2{0.0602, 0.0481}));
}

TEST(PlantThread, TheRtSideAllocatesNothing) {
  PlantThread plant(c1(), GrasperSource::kCommands);
  ThreadedPlantPort port(plant);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  plant.start();
  FakeArm can;
  ArmStateTap tap(can, &plant.arm_states());
  hal::ArmState st;
  hal::ArmCommand cmd;
  cmd.position_m = {hal::Vec2{0.036, 0.048}, hal::Vec2{0.060, 0.048}};
  std::uint64_t fresh = 0;
  {
    tissueq::test::AllocGuard g;
    for (int i = 0; i < 200; ++i) {
      cmd.position_m[0].x = 0.036 + 1e-6 * i;
      (void)arm.write(cmd);
      if (arm.read(st).is_ok() && st.axes[0].feedback_fresh) ++fresh;
      (void)tap.read(st);
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    EXPECT_EQ(g.count(), 0u);
  }
  // The last command reaches the plant thread: polled for up to 2 s, since the
  // plant may step slower than the 500 us between commands (under ASan it was
  // 14 commands behind when 500 us were all it got).
  const double last = 0.036 + 1e-6 * 199;
  bool reached = false;
  for (int k = 0; k < 4000 && !reached; ++k) {
    reached = arm.read(st).is_ok() && std::fabs(st.position_m[0].x - last) <= 1e-12;
    if (!reached) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  plant.stop();
  EXPECT_GT(fresh, 0u);
  EXPECT_GT(plant.stats().steps, 0u);
  EXPECT_TRUE(reached) << st.position_m[0].x;
}

TEST(PlantThread, ThePlantClockLagsWhileMovingAndJumpsAtRest) {
  PlantThread plant(c1(), GrasperSource::kCommands);
  ThreadedPlantPort port(plant);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  tissueq::sim::Tissue snap(plant.scene());
  std::int64_t stamp = 0;
  std::uint64_t epoch = 0;
  const std::int64_t t0 = 1'000'000'000;
  plant.step_once(t0);  // first step: the clock starts at t0 (one period stepped)
  ASSERT_TRUE(plant.snapshot(snap, stamp, epoch));
  EXPECT_EQ(stamp, t0);
  // A grasper moves, then 100 ms of wall time pass in one go: the plant
  // advances at most 20 ms per step, so its frames are stamped behind.
  hal::ArmCommand cmd;
  cmd.position_m = {hal::Vec2{0.038, 0.048}, hal::Vec2{0.060, 0.048}};
  ASSERT_TRUE(arm.write(cmd).is_ok());
  plant.step_once(t0 + 100'000'000);
  ASSERT_TRUE(plant.snapshot(snap, stamp, epoch));
  EXPECT_EQ(stamp, t0 + 20'000'000);
  plant.step_once(t0 + 100'000'000);  // still moving: another 20 ms
  ASSERT_TRUE(plant.snapshot(snap, stamp, epoch));
  EXPECT_EQ(stamp, t0 + 40'000'000);
  EXPECT_EQ(plant.stats().skipped_ns, 0);
  // Settle (2 s of plant time), then a long gap: at rest the clock jumps.
  for (int i = 0; i < 100; ++i) plant.step_once(t0 + 100'000'000 + 20'000'000LL * (i + 1));
  ASSERT_TRUE(plant.snapshot(snap, stamp, epoch));
  const std::int64_t settled = stamp;
  plant.step_once(settled + 5'000'000'000LL);
  ASSERT_TRUE(plant.snapshot(snap, stamp, epoch));
  EXPECT_EQ(stamp, settled + 5'000'000'000LL);
  EXPECT_GE(plant.stats().skipped_ns, 5'000'000'000LL);
  EXPECT_GE(plant.stats().max_lag_ns, 5'000'000'000LL);
}

TEST(PlantThread, AFailedPlantFailsTheArmSafeUntilReset) {
  tissueq::sim::Scene s = c1();
  s.tissue.stiffness_n_per_m = 5000;  // far past the stability bound (not validated here)
  PlantThread plant(s, GrasperSource::kCommands);
  ThreadedPlantPort port(plant);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  hal::ArmCommand cmd;
  cmd.position_m = {hal::Vec2{0.041, 0.048}, hal::Vec2{0.060, 0.048}};
  ASSERT_TRUE(arm.write(cmd).is_ok());
  const std::int64_t t0 = 1'000'000'000;
  for (int i = 1; i <= 500 && !plant.failed(); ++i) plant.step_once(t0 + 20'000'000LL * i);
  ASSERT_TRUE(plant.failed());
  EXPECT_TRUE(plant.stats().failed);
  hal::ArmState st;
  EXPECT_EQ(arm.read(st), rt::Status::fail_safe(rt::Reason::kDeviceFault));
  EXPECT_TRUE(st.axes[0].fault);
  EXPECT_FALSE(st.axes[0].enabled);
  EXPECT_EQ(arm.write(cmd), rt::Status::fail_safe(rt::Reason::kDeviceFault));  // nothing sent
  plant.request_reset();
  plant.step_once(t0 + 20'000'000LL * 501);
  EXPECT_FALSE(plant.failed());
  EXPECT_TRUE(plant.stats().failed);  // the statistic stays
  EXPECT_TRUE(arm.read(st).is_ok());
  EXPECT_FALSE(st.axes[0].fault);
  EXPECT_EQ(plant.stats().rejected, 0u);
}

TEST(PlantThread, SteppingAndSnapshotsAllocateNothing) {
  PlantThread plant(c1(), GrasperSource::kCommands);
  ThreadedPlantPort port(plant);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  tissueq::sim::Tissue snap(plant.scene());
  std::int64_t stamp = 0;
  std::uint64_t epoch = 0;
  hal::ArmCommand cmd;
  cmd.position_m = {hal::Vec2{0.036, 0.048}, hal::Vec2{0.060, 0.048}};
  const std::int64_t t0 = 1'000'000'000;
  plant.step_once(t0);
  ASSERT_TRUE(plant.snapshot(snap, stamp, epoch));
  tissueq::test::AllocGuard g;
  for (int i = 1; i <= 50; ++i) {
    cmd.position_m[0].x = 0.036 + 1e-5 * i;
    (void)arm.write(cmd);
    if (i == 25) plant.request_reset();
    plant.step_once(t0 + 1'000'000LL * i);
    (void)plant.snapshot(snap, stamp, epoch);
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_EQ(epoch, 1u);
}

TEST(PlantThread, TheTapKeepsTheLastStateWithoutAMailbox) {
  FakeArm can;
  can.state.position_m = {hal::Vec2{0.03, 0.04}, hal::Vec2{0.05, 0.06}};
  ArmStateTap tap(can, nullptr);
  EXPECT_FALSE(tap.has_state());
  hal::ArmState st;
  EXPECT_TRUE(tap.read(st).is_ok());
  EXPECT_TRUE(tap.has_state());
  EXPECT_EQ(tap.last().position_m[1], (hal::Vec2{0.05, 0.06}));
  can.status = rt::Status::fail_safe(rt::Reason::kHeartbeatLost);
  EXPECT_EQ(tap.read(st), rt::Status::fail_safe(rt::Reason::kHeartbeatLost));
}
