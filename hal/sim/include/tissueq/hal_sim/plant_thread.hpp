#pragma once
// The simulated plant under the realtime executor: the plant is stepped in
// wall time in its own thread ("tq-plant", not real-time), and everything the
// real-time cycle ("tq-rt") exchanges with it goes through wait-free
// LatestMailboxes, so nothing the RT thread touches is shared unsynchronised:
//
//   arm sim:  SimArm over ThreadedPlantPort (RT) --grasper setpoints--> plant
//             thread --PlantSample--> SimArm
//   arm can:  hal::ArmStateTap(CanArm) (RT) --ArmState--> plant thread: the
//             plant's graspers follow the drives' actual positions (a sim
//             plant watching the real arm)
//   camera:   PlantCamera (plant_camera.hpp, vision thread) copies the plant's
//             tissue under a mutex shared only with the plant thread (both
//             non-real-time), renders the copy and hands it to the tracker.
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
//
// Bounded: the tissue is sized at construction; no call allocates after it.
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>

#include "tissueq/hal/types.hpp"
#include "tissueq/hal_sim/plant_port.hpp"
#include "tissueq/hal_sim/sim_plant.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/rt/mailbox.hpp"
#include "tissueq/sim/scene.hpp"
#include "tissueq/sim/tissue.hpp"

namespace tissueq::hal_sim {

// Who moves the plant's graspers.
enum class GrasperSource : std::uint8_t {
  kCommands,  // the sim arm's setpoints (arm sim); the plant publishes samples
  kArmState,  // the measured positions of a real arm (arm can), from arm_states()
};

struct PlantStats {
  std::uint64_t steps = 0;        // plant thread iterations
  std::uint64_t resets = 0;       // episode resets done
  std::uint64_t rejected = 0;     // setpoints that reached the plant after it failed (dropped)
  std::int64_t max_lag_ns = 0;    // most the plant's clock fell behind the wall clock
  std::int64_t skipped_ns = 0;    // wall time skipped while the tissue was at rest
  std::int64_t simulated_ns = 0;  // plant time advanced by stepping (skips not counted)
  bool failed = false;            // the plant's state became non-finite (sticky)
};

class PlantThread {
 public:
  // Builds the plant of a validated scene at rest (allocates; not real-time)
  // and publishes its first sample. `max_catch_up_ns`: the most plant time one
  // iteration advances (it holds the plant's lock); a plant further behind
  // runs the next iteration at once.
  PlantThread(const sim::Scene& scene, GrasperSource source,
              std::int64_t max_catch_up_ns = 20'000'000);
  ~PlantThread();  // stops the thread
  PlantThread(const PlantThread&) = delete;
  PlantThread& operator=(const PlantThread&) = delete;

  void start();  // not real-time; starts "tq-plant" (nice 10); no-op if running
  void stop();   // not real-time; joins; idempotent

  // RT side, wait-free, one writer: arm can, hal::ArmStateTap publishes the
  // real arm's states here (GrasperSource::kArmState).
  rt::LatestMailbox<hal::ArmState>& arm_states() noexcept { return arm_states_; }
  // RT side, wait-free: reset the plant to rest at its next step.
  void request_reset() noexcept { reset_requested_.fetch_add(1, std::memory_order_acq_rel); }
  // RT side, wait-free: whether the plant's state is non-finite (until a reset).
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }

  // Vision side (PlantCamera): copies the tissue under the plant's lock (no
  // allocation: `out` is a tissue of the same scene); stamp_ns = the plant's
  // clock (see top), epoch = the resets done. false (out untouched) while a
  // requested reset is not done yet. Not real-time.
  bool snapshot(sim::Tissue& out, std::int64_t& stamp_ns, std::uint64_t& epoch);
  std::uint64_t requested_epoch() const noexcept {
    return reset_requested_.load(std::memory_order_acquire);
  }

  // Constant after construction: safe from any thread.
  const sim::Scene& scene() const noexcept { return plant_.scene(); }
  // Home (rest) positions of the graspers.
  std::array<hal::Vec2, rt::kGraspers> home() const noexcept;
  PlantStats stats() const;  // not real-time (takes the plant's lock)
  // One plant iteration at wall time now_ns (the thread's body; public for
  // tests that step it by hand while the thread is not running): a requested
  // reset, the newest setpoint (or arm state), the plant advanced toward
  // now_ns, the sample published (kCommands). Not real-time.
  void step_once(std::int64_t now_ns);

 private:
  friend class ThreadedPlantPort;
  void run();
  bool behind(std::int64_t now_ns) const;
  void publish_sample();

  hal_sim::SimPlant plant_;
  rt::MonotonicClock clock_;
  GrasperSource source_;
  std::int64_t max_catch_up_ns_;
  std::int64_t period_ns_;
  std::int64_t plant_clock_ns_ = 0;  // 0: not started
  double rest_energy_j_ = 0.0;
  mutable std::mutex mu_;  // plant state: plant thread vs snapshot() (both non-RT)
  PlantStats stats_;       // under mu_
  std::uint64_t reset_done_ = 0;
  std::atomic<std::uint64_t> reset_requested_{0};
  std::atomic<bool> failed_{false};
  rt::LatestMailbox<hal::ArmCommand> setpoints_;  // ThreadedPlantPort -> plant
  rt::LatestMailbox<PlantSample> samples_;        // plant -> ThreadedPlantPort
  rt::LatestMailbox<hal::ArmState> arm_states_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The plant thread as a SimArm's port (arm sim). Every method is real-time
// safe and wait-free (mailboxes and atomics; the scene is constant). One
// thread, the cycle's, uses the port.
class ThreadedPlantPort final : public PlantPort {
 public:
  explicit ThreadedPlantPort(PlantThread& plant) noexcept : plant_(plant) {}
  // true: the plant thread published a sample since the last call.
  bool sample(PlantSample& out) noexcept override { return plant_.samples_.take(out); }
  // Published; the plant thread applies the newest at its next step.
  void move_graspers(const std::array<hal::Vec2, rt::kGraspers>& p) noexcept override {
    hal::ArmCommand c;
    c.position_m = p;
    plant_.setpoints_.publish(c);
  }
  bool failed() const noexcept override { return plant_.failed(); }
  // CLOCK_MONOTONIC, the line the plant thread stamps its samples on.
  std::int64_t now_ns() const noexcept override { return clock_.now_ns(); }
  const sim::WorkspaceSpec& workspace() const noexcept override { return plant_.scene().workspace; }

 private:
  PlantThread& plant_;
  rt::MonotonicClock clock_;
};

}  // namespace tissueq::hal_sim
