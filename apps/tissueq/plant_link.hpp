#pragma once
// The simulated plant under the realtime executor: the plant is stepped in
// wall time in its own thread ("tq-plant", not real-time), and everything the
// real-time cycle ("tq-rt") exchanges with it goes through wait-free
// LatestMailboxes, so nothing the RT thread touches is shared unsynchronised:
//
//   arm sim:  SimLinkArm (RT) --ArmCommand--> plant thread --ArmState--> SimLinkArm
//   arm can:  ArmStateTap(CanArm) (RT) --ArmState--> plant thread: the plant's
//             graspers follow the drives' actual positions (a sim plant
//             watching the real arm)
//   camera:   PlantCamera (vision thread) copies the plant's tissue under a
//             mutex shared only with the plant thread (both non-real-time),
//             renders the copy and hands it to the tracker.
//
// Episode resets: the cycle calls request_reset() (one atomic); the plant
// thread resets at its next step; PlantCamera never delivers a frame of the
// tissue from before the newest requested reset.
//
// The plant's clock: the plant keeps its own time on the CLOCK_MONOTONIC line
// (the wall time its state stands for) and frames are stamped with it. On a
// machine too slow to step the tissue in real time (qemu TCG: about 30 times)
// the plant falls behind, and the controller, which waits for a frame taken
// after its settle time, waits for the plant to have simulated that settling.
// While the tissue is at rest (no grasper change, kinetic energy below that of
// every node moving at 10 um/s) nothing changes with time, so the plant's
// clock jumps to the wall clock: the lag never grows past one move and settle.
// On a fast machine the plant keeps up and never jumps.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

#include "tissueq/hal/arm.hpp"
#include "tissueq/hal/camera.hpp"
#include "tissueq/hal_sim/sim_arm.hpp"
#include "tissueq/hal_sim/sim_plant.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/rt/mailbox.hpp"
#include "tissueq/sim/camera.hpp"
#include "tissueq/sim/scene.hpp"

namespace tissueq::cli {

// Who moves the plant's graspers.
enum class GrasperSource : std::uint8_t {
  kCommands,  // the controller's setpoints (arm sim); the plant reports ArmStates
  kArmState,  // the measured positions of a real arm (arm can)
};

struct PlantStats {
  std::uint64_t steps = 0;      // plant thread iterations
  std::uint64_t resets = 0;     // episode resets done
  std::uint64_t rejected = 0;   // commands the sim arm refused (workspace, NaN)
  std::int64_t max_lag_ns = 0;  // most the plant's clock fell behind the wall clock
  std::int64_t skipped_ns = 0;  // wall time skipped while the tissue was at rest
  bool failed = false;          // the plant's state became non-finite
};

class PlantThread {
 public:
  // Builds the plant of a validated scene (allocates). `max_catch_up_ns`: the
  // most plant time one iteration advances (it holds the plant's lock); a plant
  // further behind runs the next iteration at once.
  PlantThread(const sim::Scene& scene, GrasperSource source,
              std::int64_t max_catch_up_ns = 20'000'000);
  ~PlantThread();  // stops the thread
  PlantThread(const PlantThread&) = delete;
  PlantThread& operator=(const PlantThread&) = delete;

  void start();  // not real-time; starts "tq-plant"
  void stop();   // joins; idempotent

  // RT side, wait-free. arm sim: SimLinkArm publishes commands and takes states.
  rt::LatestMailbox<hal::ArmCommand>& commands() noexcept { return commands_; }
  rt::LatestMailbox<hal::ArmState>& plant_states() noexcept { return plant_states_; }
  // RT side, wait-free. arm can: the tap publishes the CAN arm's states here.
  rt::LatestMailbox<hal::ArmState>& arm_states() noexcept { return arm_states_; }
  // RT side, wait-free: reset the plant to rest at its next step.
  void request_reset() noexcept { reset_requested_.fetch_add(1, std::memory_order_acq_rel); }

  // Vision side (PlantCamera): copies the tissue under the plant's lock;
  // stamp_ns = the plant's clock (see top). false (out untouched) while a
  // requested reset is not done yet. Not real-time.
  bool snapshot(sim::Tissue& out, std::int64_t& stamp_ns, std::uint64_t& epoch);
  std::uint64_t requested_epoch() const noexcept {
    return reset_requested_.load(std::memory_order_acquire);
  }

  const sim::Scene& scene() const noexcept { return plant_.scene(); }
  // Home (rest) positions of the graspers.
  std::array<hal::Vec2, rt::kGraspers> home() const noexcept;
  PlantStats stats() const;
  // One plant iteration at wall time now_ns (the thread's body; public for tests
  // that step it by hand while the thread is not running).
  void step_once(std::int64_t now_ns);

 private:
  void run();
  bool behind(std::int64_t now_ns) const;

  hal_sim::SimPlant plant_;
  rt::MonotonicClock clock_;
  hal_sim::SimArm sim_arm_;
  GrasperSource source_;
  std::int64_t max_catch_up_ns_;
  std::int64_t period_ns_;
  std::int64_t plant_clock_ns_ = 0;  // 0: not started
  double rest_energy_j_ = 0.0;
  mutable std::mutex mu_;  // plant state: plant thread vs snapshot() (both non-RT)
  PlantStats stats_;       // under mu_
  std::uint64_t reset_done_ = 0;
  std::atomic<std::uint64_t> reset_requested_{0};
  rt::LatestMailbox<hal::ArmCommand> commands_;
  rt::LatestMailbox<hal::ArmState> plant_states_;
  rt::LatestMailbox<hal::ArmState> arm_states_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// hal::Arm for the RT thread over the plant thread (arm sim). Real-time safe.
class SimLinkArm final : public hal::Arm {
 public:
  // `stale_ns`: no plant state for this long makes read() error(kMissingFeedback).
  explicit SimLinkArm(PlantThread& plant, std::int64_t stale_ns = 100'000'000) noexcept;
  // ok; the plant's graspers are ideal servos (no start-up).
  rt::Status enable() noexcept override;
  rt::Status disable() noexcept override;
  // ok: nothing more is sent, so the graspers hold where they are.
  rt::Status quick_stop() noexcept override;
  // ok: the plant's newest state (feedback_fresh when it arrived this cycle).
  // error(kNotEnabled): no state yet. error(kMissingFeedback): none for stale_ns.
  // fail_safe(kDeviceFault): the plant failed (its axes report fault).
  rt::Status read(hal::ArmState& out) noexcept override;
  // ok: published to the plant. error(kNotEnabled | kInvalidArgument (non-finite)
  // | kOutOfRange (outside the scene's workspace)): nothing sent.
  rt::Status write(const hal::ArmCommand& cmd) noexcept override;

 private:
  PlantThread& plant_;
  rt::MonotonicClock clock_;
  std::int64_t stale_ns_;
  hal::ArmState last_{};
  bool have_state_ = false;
  bool enabled_ = false;
  bool quick_stopped_ = false;
};

// Decorator: forwards every call to `inner` and publishes each ArmState read()
// fills (whatever its status) to `out` (arm can: to the plant). Real-time safe
// as the inner arm is; not thread-safe beyond that (one thread owns it).
class ArmStateTap final : public hal::Arm {
 public:
  ArmStateTap(hal::Arm& inner, rt::LatestMailbox<hal::ArmState>* out) noexcept
      : inner_(inner), out_(out) {}
  rt::Status enable() noexcept override { return inner_.enable(); }
  rt::Status disable() noexcept override { return inner_.disable(); }
  rt::Status quick_stop() noexcept override { return inner_.quick_stop(); }
  rt::Status read(hal::ArmState& out) noexcept override;
  rt::Status write(const hal::ArmCommand& cmd) noexcept override { return inner_.write(cmd); }
  // The state the last read() filled (for the cycle's own use, e.g. the episode start).
  const hal::ArmState& last() const noexcept { return last_; }
  bool has_state() const noexcept { return has_state_; }

 private:
  hal::Arm& inner_;
  rt::LatestMailbox<hal::ArmState>* out_;
  hal::ArmState last_{};
  bool has_state_ = false;
};

// hal::Camera rendering the plant at `fps` in wall time (vision thread only;
// it lowers that thread's priority to nice 10 from its second grab on, the
// first being the warm-up in the main thread).
// Frames are stamped with the snapshot's CLOCK_MONOTONIC time; a frame whose
// snapshot predates the newest requested reset is discarded, never delivered.
class PlantCamera final : public hal::Camera {
 public:
  // Creates the OSMesa context (not real-time); throws std::runtime_error if it cannot.
  PlantCamera(PlantThread& plant, double fps);
  int width() const noexcept override { return renderer_.camera().width(); }
  int height() const noexcept override { return renderer_.camera().height(); }
  // ok: a frame; error(kTimeout): no snapshot within 200 ms (plant resetting);
  // errors of sim::Renderer::render otherwise.
  rt::Status grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept override;
  const sim::Renderer& renderer() const noexcept { return renderer_; }

 private:
  PlantThread& plant_;
  std::int64_t frame_ns_;
  std::int64_t next_ns_ = 0;
  rt::MonotonicClock clock_;
  sim::Tissue snapshot_;
  sim::Renderer renderer_;
  std::uint64_t sequence_ = 0;
  bool lowered_ = false;
};

// hal::Camera decorator for recorded media (video file, image folder): paces
// the frames at `fps` in wall time and restamps them with CLOCK_MONOTONIC, the
// clock the cycle compares frame times with. Not real-time.
class PacedCamera final : public hal::Camera {
 public:
  PacedCamera(std::unique_ptr<hal::Camera> inner, double fps);
  int width() const noexcept override { return inner_->width(); }
  int height() const noexcept override { return inner_->height(); }
  rt::Status grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept override;

 private:
  std::unique_ptr<hal::Camera> inner_;
  std::int64_t frame_ns_;
  std::int64_t next_ns_ = 0;
  rt::MonotonicClock clock_;
};

}  // namespace tissueq::cli
