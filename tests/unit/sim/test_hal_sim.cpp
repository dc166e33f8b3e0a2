// The sim backend under the lockstep executor: the arm moves the graspers, the
// plant advances by the executor's period, the camera renders, errors as values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "alloc_guard.hpp"
#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/hal_sim/sim_arm.hpp"
#include "tissueq/hal_sim/sim_camera.hpp"
#include "tissueq/sim/desired.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::hal_sim {
namespace {

sim::Scene c1() {
  return system::load_scene(std::string(TISSUEQ_SCENES_DIR) + "/c1.yaml");
}

// Moves grasper 0 by +dx in x at cycle 10 and holds.
class PullTask final : public rt::CycleTask {
 public:
  PullTask(SimArm& arm, double dx) : arm_(arm), dx_(dx) {}
  rt::CycleOutcome cycle(const rt::CycleContext& ctx) noexcept override {
    hal::ArmState s;
    if (!arm_.read(s).is_ok()) return rt::CycleOutcome::kDeactivate;
    if (ctx.index == 0) home_ = s.position_m;
    hal::ArmCommand c;
    c.position_m = home_;
    if (ctx.index >= 10) c.position_m[0].x += dx_;
    last_ = arm_.write(c);
    return last_.is_ok() ? rt::CycleOutcome::kContinue : rt::CycleOutcome::kDeactivate;
  }
  rt::Status last_;

 private:
  SimArm& arm_;
  double dx_;
  std::array<hal::Vec2, 2> home_{};
};

TEST(HalSim, LockstepPullMovesTheTissue) {
  SimPlant plant(c1());
  rt::SimClock clock;
  DirectPlantPort port(plant, clock);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  PullTask task(arm, 0.002);
  control::LockstepExecutor ex(clock, &plant, 1'000'000);
  const auto r = ex.run(task, 1000);
  EXPECT_TRUE(r.status.is_ok());
  EXPECT_EQ(r.cycles, 1000u);
  EXPECT_EQ(plant.tissue().steps(), 1000u);
  EXPECT_EQ(plant.sim_time_ns(), 1'000'000'000);
  const double moved =
      plant.tissue().tgp_position(0).x - plant.tissue().rest_position(plant.tissue().tgp_node(0)).x;
  EXPECT_GT(moved, 0.001);  // follows the grasper ...
  EXPECT_LT(moved, 0.002);  // ... short of it (the grasper spring)
  hal::ArmState s;
  ASSERT_TRUE(arm.read(s).is_ok());
  EXPECT_NEAR(s.position_m[0].x, plant.tissue().grasper_home(0).x + 0.002, 1e-12);
  EXPECT_EQ(s.stamp_ns, clock.now_ns());
  EXPECT_TRUE(s.axes[0].enabled && s.axes[0].feedback_fresh);
}

TEST(HalSim, PeriodsThatAreNotAStepCarryTheRemainder) {
  SimPlant plant(c1());
  ASSERT_TRUE(plant.advance(2'500'000).is_ok());  // 2 steps, 0.5 ms carried
  EXPECT_EQ(plant.tissue().steps(), 2u);
  ASSERT_TRUE(plant.advance(500'000).is_ok());  // completes the third
  EXPECT_EQ(plant.tissue().steps(), 3u);
  EXPECT_EQ(plant.advance(-1), rt::Status::error(rt::Reason::kInvalidArgument));
}

TEST(HalSim, ArmErrors) {
  SimPlant plant(c1());
  rt::SimClock clock;
  DirectPlantPort port(plant, clock);
  SimArm arm(port);
  hal::ArmCommand c;
  c.position_m = plant.tissue().grasper_positions();
  EXPECT_EQ(arm.write(c), rt::Status::error(rt::Reason::kNotEnabled));
  ASSERT_TRUE(arm.enable().is_ok());
  EXPECT_TRUE(arm.write(c).is_ok());
  hal::ArmCommand out = c;
  out.position_m[1].x = 0.2;  // outside the 96 mm sheet's workspace
  EXPECT_EQ(arm.write(out), rt::Status::error(rt::Reason::kOutOfRange));
  EXPECT_EQ(plant.tissue().grasper_positions()[1].x, c.position_m[1].x);  // nothing done
  hal::ArmCommand nan = c;
  nan.position_m[0].y = std::nan("");
  EXPECT_EQ(arm.write(nan), rt::Status::error(rt::Reason::kInvalidArgument));
  EXPECT_TRUE(arm.quick_stop().is_ok());
  EXPECT_TRUE(arm.disable().is_ok());
  EXPECT_EQ(arm.write(c), rt::Status::error(rt::Reason::kNotEnabled));
}

TEST(HalSim, QuickStopHoldsUntilTheNextEnable) {
  SimPlant plant(c1());
  rt::SimClock clock;
  DirectPlantPort port(plant, clock);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  hal::ArmCommand c;
  c.position_m = plant.tissue().grasper_positions();
  ASSERT_TRUE(arm.quick_stop().is_ok());
  hal::ArmCommand moved = c;
  moved.position_m[0].x += 0.001;
  EXPECT_EQ(arm.write(moved), rt::Status::error(rt::Reason::kNotEnabled));
  EXPECT_EQ(plant.tissue().grasper_positions()[0].x, c.position_m[0].x);  // held
  hal::ArmState s;
  EXPECT_TRUE(arm.read(s).is_ok());  // feedback goes on
  EXPECT_TRUE(s.axes[0].feedback_fresh);
  ASSERT_TRUE(arm.enable().is_ok());
  EXPECT_TRUE(arm.write(moved).is_ok());
  EXPECT_EQ(plant.tissue().grasper_positions()[0].x, moved.position_m[0].x);
}

TEST(HalSim, ABlownUpPlantFailsSafe) {
  sim::Scene s = c1();
  s.tissue.stiffness_n_per_m = 5000;  // far past the stability bound (not validated here)
  SimPlant plant(s);
  rt::SimClock clock;
  DirectPlantPort port(plant, clock);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  hal::ArmCommand c;
  c.position_m = plant.tissue().grasper_positions();
  c.position_m[0].x += 0.005;
  ASSERT_TRUE(arm.write(c).is_ok());
  rt::Status st;
  for (int i = 0; i < 5000 && st.is_ok(); ++i) st = plant.advance(1'000'000);
  EXPECT_EQ(st, rt::Status::fail_safe(rt::Reason::kOutOfRange));
  hal::ArmState a;
  EXPECT_EQ(arm.read(a), rt::Status::fail_safe(rt::Reason::kDeviceFault));
  EXPECT_TRUE(a.axes[0].fault);
  EXPECT_FALSE(a.axes[0].enabled);
  EXPECT_EQ(arm.write(c), rt::Status::fail_safe(rt::Reason::kDeviceFault));
  plant.reset();
  EXPECT_TRUE(plant.advance(1'000'000).is_ok());
}

TEST(HalSim, CameraRendersThePlant) {
  SimPlant plant(c1());
  rt::SimClock clock;
  clock.set(42);
  SimCamera cam(plant, clock);
  EXPECT_EQ(cam.width(), 640);
  EXPECT_EQ(cam.height(), 480);
  std::vector<std::uint8_t> px(640 * 480 * 3);
  hal::FrameBuffer fb{px.data(), 0, 0, px.size()};
  hal::FrameInfo info;
  ASSERT_TRUE(cam.grab(fb, info).is_ok());
  EXPECT_EQ(fb.width, 640);
  EXPECT_EQ(info.sequence, 1u);
  EXPECT_EQ(info.stamp_ns, 42);
  EXPECT_TRUE(cam.renderer().ttp_visible(plant.tissue(), fb, 0));
  ASSERT_TRUE(cam.grab(fb, info).is_ok());
  EXPECT_EQ(info.sequence, 2u);
  hal::FrameBuffer small{px.data(), 0, 0, 10};
  EXPECT_EQ(cam.grab(small, info), rt::Status::error(rt::Reason::kInvalidArgument));
}

TEST(HalSim, CameraGrabsRegionsOnly) {
  SimPlant plant(c1());
  rt::SimClock clock;
  SimCamera cam(plant, clock);
  std::vector<std::uint8_t> whole(640 * 480 * 3), part(640 * 480 * 3, 7);
  hal::FrameBuffer fw{whole.data(), 0, 0, whole.size()}, fp{part.data(), 0, 0, part.size()};
  hal::FrameInfo info;
  ASSERT_TRUE(cam.grab(fw, info).is_ok());
  // A 40 x 30 window at (100, 200): those bytes as in the whole frame, the
  // rest as they were; a frame like any other (sequence 2).
  ASSERT_TRUE(cam.grab_regions(fp, info, {{{100, 200, 40, 30}, {}}}, 1).is_ok());
  EXPECT_EQ(info.sequence, 2u);
  EXPECT_EQ(fp.width, 640);
  int inside_wrong = 0, outside_written = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u)
      for (int c = 0; c < 3; ++c) {
        const std::size_t i =
            3 * (static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)) +
            static_cast<std::size_t>(c);
        const bool in = u >= 100 && u < 140 && v >= 200 && v < 230;
        if (in && part[i] != whole[i]) ++inside_wrong;
        if (!in && part[i] != 7) ++outside_written;
      }
  EXPECT_EQ(inside_wrong, 0);
  EXPECT_EQ(outside_written, 0);
  // A bad count: refused, nothing counted.
  EXPECT_EQ(cam.grab_regions(fp, info, {}, 3), rt::Status::error(rt::Reason::kInvalidArgument));
  ASSERT_TRUE(cam.grab_regions(fp, info, {}, 0).is_ok());
  EXPECT_EQ(info.sequence, 3u);
  EXPECT_EQ(part, whole);  // count 0: the whole frame
}

TEST(HalSim, CyclePathDoesNotAllocate) {
  SimPlant plant(c1());
  rt::SimClock clock;
  DirectPlantPort port(plant, clock);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  hal::ArmCommand c;
  c.position_m = plant.tissue().grasper_positions();
  (void)plant.advance(1'000'000);
  test::AllocGuard g;
  for (int i = 0; i < 500; ++i) {
    hal::ArmState s;
    (void)arm.read(s);
    c.position_m[0].x += 1e-6;
    (void)arm.write(c);
    (void)plant.advance(1'000'000);
  }
  EXPECT_EQ(g.count(), 0u);
}

}  // namespace
}  // namespace tissueq::hal_sim

namespace tissueq::hal_sim {
namespace {

// Driving the plant through the arm with the desired offsets (ramp, hold, as
// drive_to_goal does) under the lockstep executor lands the TTPs on the IDPs.
class GoalTask final : public rt::CycleTask {
 public:
  GoalTask(SimArm& arm, const sim::Scene& s) : arm_(arm), s_(s) {}
  rt::CycleOutcome cycle(const rt::CycleContext& ctx) noexcept override {
    hal::ArmState st;
    if (!arm_.read(st).is_ok()) return rt::CycleOutcome::kDeactivate;
    if (ctx.index == 0) home_ = st.position_m;
    const double ramp = sim::kIdpRamp_s / s_.tissue.time_step_s;
    // drive_to_goal's step s (1-based) sees fraction min(1, s/ramp); cycle i runs before step i+1.
    const double a = std::min(1.0, static_cast<double>(ctx.index + 1) / ramp);
    hal::ArmCommand c;
    for (std::size_t g = 0; g < 2; ++g)
      c.position_m[g] = {home_[g].x + a * s_.desired.from_grasper_offsets_m[g][0],
                         home_[g].y + a * s_.desired.from_grasper_offsets_m[g][1]};
    return arm_.write(c).is_ok() ? rt::CycleOutcome::kContinue : rt::CycleOutcome::kDeactivate;
  }

 private:
  SimArm& arm_;
  const sim::Scene& s_;
  std::array<hal::Vec2, 2> home_{};
};

TEST(HalSim, DrivingTheArmToTheOffsetsReachesTheIdps) {
  const sim::Scene s = c1();
  SimPlant plant(s);
  rt::SimClock clock;
  DirectPlantPort port(plant, clock);
  SimArm arm(port);
  ASSERT_TRUE(arm.enable().is_ok());
  GoalTask task(arm, s);
  control::LockstepExecutor ex(clock, &plant, 1'000'000);
  const auto steps =
      static_cast<std::uint64_t>(std::lround((sim::kIdpRamp_s + s.desired.settle_s) / 0.001));
  ASSERT_TRUE(ex.run(task, steps).status.is_ok());
  const auto idp = sim::desired_pixels(s);
  const sim::PinholeCamera cam(s.camera);
  for (int t = 0; t < 2; ++t) {
    const sim::Pixel p = cam.project(plant.tissue().ttp_position(t));
    EXPECT_NEAR(p.u, idp[static_cast<std::size_t>(t)].u, 1e-3);
    EXPECT_NEAR(p.v, idp[static_cast<std::size_t>(t)].v, 1e-3);
  }
}

TEST(HalSim, DesiredPixelsAsGiven) {
  sim::Scene s = c1();
  s.desired.from_offsets = false;
  s.desired.pixels = {{{300, 200}, {340, 260}}};
  const auto idp = sim::desired_pixels(s);
  EXPECT_EQ(idp[1].u, 340);
  EXPECT_EQ(idp[1].v, 260);
}

}  // namespace
}  // namespace tissueq::hal_sim
