#pragma once
// How the simulated arm (sim_arm.hpp) reaches its plant. The arm's logic
// (enable / quick stop state, the checks on a command, stale-feedback and
// plant-failure detection) is the same for every plant; what differs is where
// the plant is and on which time line its feedback is stamped. Two ports:
//   DirectPlantPort    (here)              the plant on the caller's thread,
//                      stamped with the caller's clock (the lockstep
//                      executor's SimClock): `tissueq train` / `test`
//   ThreadedPlantPort  (plant_thread.hpp)  the plant stepped in its own thread
//                      behind wait-free mailboxes, stamped on CLOCK_MONOTONIC:
//                      `tissueq run` with arm sim
// (ros2_control's model: one SystemInterface per backend, what it talks to
// behind it.) Every method of a port is real-time safe: bounded, no
// allocation, no lock, no exception.
#include <array>
#include <cstdint>

#include "tissueq/hal/types.hpp"
#include "tissueq/hal_sim/sim_plant.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/sim/scene.hpp"

namespace tissueq::hal_sim {

// One measurement of the plant: where its graspers are, when, and whether its
// state had failed (non-finite) then. Trivially copyable (mailbox payload).
struct PlantSample {
  std::array<hal::Vec2, rt::kGraspers> grasper_m{};
  std::int64_t stamp_ns = 0;  // on the port's time line (now_ns())
  bool failed = false;
};

class PlantPort {
 public:
  virtual ~PlantPort() = default;
  // The newest sample into `out`. true: a sample the arm has not been given
  // before (its feedback is fresh); false: none new since the last call, out
  // untouched. Real-time safe: yes.
  virtual bool sample(PlantSample& out) noexcept = 0;
  // Puts the plant's graspers at `p` (the arm has checked it: finite, inside
  // workspace()). Real-time safe: yes.
  virtual void move_graspers(const std::array<hal::Vec2, rt::kGraspers>& p) noexcept = 0;
  // Whether the plant has failed now (as far as the port knows). Real-time safe: yes.
  virtual bool failed() const noexcept = 0;
  // Now on the time line samples are stamped on. Real-time safe: yes.
  virtual std::int64_t now_ns() const noexcept = 0;
  // The box the graspers may be commanded in (the scene's; constant).
  virtual const sim::WorkspaceSpec& workspace() const noexcept = 0;
};

// The plant itself, on the caller's thread: every sample is fresh and stamped
// with `clock`'s now; a move is applied at once. `plant` and `clock` must
// outlive the port; the plant is shared without locks (sim_plant.hpp).
class DirectPlantPort final : public PlantPort {
 public:
  DirectPlantPort(SimPlant& plant, const rt::Clock& clock) noexcept
      : plant_(plant), clock_(clock) {}

  // Always true: the plant's grasper positions and failure now.
  bool sample(PlantSample& out) noexcept override {
    out.grasper_m = plant_.tissue().grasper_positions();
    out.stamp_ns = clock_.now_ns();
    out.failed = plant_.failed();
    return true;
  }
  void move_graspers(const std::array<hal::Vec2, rt::kGraspers>& p) noexcept override {
    plant_.tissue().set_grasper_positions(p);
  }
  bool failed() const noexcept override { return plant_.failed(); }
  std::int64_t now_ns() const noexcept override { return clock_.now_ns(); }
  const sim::WorkspaceSpec& workspace() const noexcept override { return plant_.scene().workspace; }

 private:
  SimPlant& plant_;
  const rt::Clock& clock_;
};

}  // namespace tissueq::hal_sim
