#pragma once
// The wiring of one closed-loop run on the simulated plant (PX4 style: the
// algorithm classes know nothing of this file). It owns the plant, its HAL
// backends, the tracker and the mailbox, and plays the controller's
// surroundings under the lockstep executor:
//   EpisodeHooks   begin_episode() resets the plant; request_observation()
//                  marks that a frame is wanted
//   SimulatedTime  advance() renders and tracks the wanted frame (before the
//                  plant moves on, so the frame shows the settled tissue),
//                  publishes the Observation, then steps the plant
// Without a frame sink (training), only the tracker's next search windows
// (TtpTracker::plan_search, grown by the blur's reach) are rendered: the
// tracker reads nothing else, so its Observations are the same as with whole
// frames (docs/simulation.md, "Region-of-interest rendering").
// Not real-time itself (rendering allocates nothing per frame but OSMesa and
// OpenCV are not bounded); the controller's cycle it serves is.
#include <chrono>
#include <functional>
#include <memory>
#include <vector>

#include "tissueq/control/controller.hpp"
#include "tissueq/hal_sim/plant_port.hpp"
#include "tissueq/hal_sim/sim_arm.hpp"
#include "tissueq/hal_sim/sim_camera.hpp"
#include "tissueq/hal_sim/sim_plant.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/rt/mailbox.hpp"
#include "tissueq/sim/scene.hpp"
#include "tissueq/system/checkpoint.hpp"
#include "tissueq/system/scene_setup.hpp"
#include "tissueq/vision/ttp_tracker.hpp"

namespace tissueq::system {

// Wall time (steady_clock) of the parts of a training action since the
// session was built: rendering the wanted frame (grab), tracking it, and
// everything between one tracked frame and the next wanted one (the plant's
// steps and the controller's cycles). Three clock reads per frame, none per
// plant step: a clock read costs ~0.7 us on this VM, 200 of them per action
// cost 10 % of the run. For `tissueq train`'s summary.json and
// docs/simulation.md ("Training speed"); it shapes nothing.
// Wall time of a run's loop by phase (steady_clock, three reads a frame).
struct PhaseTimes {
  double grab_s = 0.0;     // waiting for the frame's pixels (the render thread draws them)
  double track_s = 0.0;    // the tracker's own time, those waits left out
  double between_s = 0.0;  // from one tracked frame to the next one wanted: plant and controller
};

// A frame the tracker saw, for people: called after each tracked frame.
using FrameSink = std::function<void(const hal::FrameBuffer& frame, const rt::Observation& obs)>;
// Called after every plant advance, `framed` when a frame was taken at the
// start of that advance (before the plant stepped), for measuring tools
// (`tissueq bench settle`); shapes nothing.
using StepObserver = std::function<void(bool framed)>;

class SimSession final : public control::EpisodeHooks, public rt::SimulatedTime {
 public:
  // Builds everything for `scene` (allocates, creates the OSMesa context).
  // Throws std::runtime_error naming the scene file when the renderer or the
  // tracker cannot start.
  explicit SimSession(const sim::Scene& scene, const SessionTuning& tuning = {});

  rt::Status begin_episode(int episode, control::GrasperTargets& start) noexcept override;
  void request_observation(std::int64_t not_before_ns) noexcept override;
  // Hands the move's target to the camera's render thread (a lock, no wait):
  // fine under the lockstep executor this session is for, not in an RT cycle.
  void motion_target(const control::GrasperTargets& target) noexcept override;
  rt::Status advance(std::int64_t dt_ns) noexcept override;

  // A sink sees whole frames: with one set, every frame is rendered whole.
  void set_frame_sink(FrameSink sink) { sink_ = std::move(sink); }
  void set_step_observer(StepObserver observer) { observer_ = std::move(observer); }

  rt::SimClock& clock() noexcept { return clock_; }
  hal::Arm& arm() noexcept { return arm_; }
  rt::LatestMailbox<rt::Observation>& mailbox() noexcept { return mailbox_; }
  const sim::Scene& scene() const noexcept { return scene_; }
  const hal_sim::SimPlant& plant() const noexcept { return plant_; }
  const hal_sim::SimCamera& camera() const noexcept { return camera_; }
  const std::array<sim::Pixel, rt::kTtps>& idps() const noexcept { return geo_.idps; }
  const SceneGeometry& geometry() const noexcept { return geo_; }
  // Ground truth the learner never sees: the IDP distance of the TTP markers'
  // true projections now (the tracked error is what the controller judged
  // by; a partly hidden marker biases it). Not real-time (renderer query).
  double true_error_px() const;
  std::uint64_t frames() const noexcept { return frames_; }
  std::uint64_t tracker_errors() const noexcept { return tracker_errors_; }
  // Frames rendered as regions (the rest were whole).
  std::uint64_t region_frames() const noexcept { return region_frames_; }
  std::array<hal::Vec2, rt::kGraspers> home() const noexcept { return geo_.rest; }
  const PhaseTimes& phase_times() const noexcept { return times_; }
  // The three counters above together (a checkpoint's), and back (a resume).
  SessionCounters counters() const noexcept { return {frames_, region_frames_, tracker_errors_}; }
  void restore_counters(const SessionCounters& c) noexcept {
    frames_ = c.frames;
    region_frames_ = c.region_frames;
    tracker_errors_ = c.tracker_errors;
  }

  // The controller's configuration and safety limits for this scene at the
  // plant's step (scene_setup.hpp, with this session's tuning).
  control::ControllerConfig controller_config(bool train) const;
  control::SafetyLimits safety_limits() const;

 private:
  // The tracker's gate: each search window is read once the camera has drawn
  // it (hal_sim::SimCamera::await_region); waited_s sums the waits of a frame.
  struct Gate final : vision::RectGate {
    hal_sim::SimCamera* camera = nullptr;
    double waited_s = 0.0;
    bool await_rect(int k) noexcept override;
  };

  void prepare_next_frame() noexcept;
  void prepare_frame_at(const std::array<hal::Vec2, rt::kGraspers>& xy) noexcept;

  sim::Scene scene_;
  SessionTuning tuning_;
  rt::SimClock clock_;
  hal_sim::SimPlant plant_;
  hal_sim::DirectPlantPort port_;
  hal_sim::SimArm arm_;
  hal_sim::SimCamera camera_;
  std::unique_ptr<vision::TtpTracker> tracker_;  // made once the TTPs are seen
  Gate gate_;
  rt::LatestMailbox<rt::Observation> mailbox_;
  SceneGeometry geo_;
  std::vector<std::uint8_t> pixels_;
  hal::FrameBuffer frame_;
  FrameSink sink_;
  StepObserver observer_;
  bool pending_ = false;
  // The graspers after the last step, and where the render thread was last
  // asked to draw them for the coming frame (prepare_next_frame).
  std::array<hal::Vec2, rt::kGraspers> held_xy_{};
  std::array<hal::Vec2, rt::kGraspers> prepared_xy_{};
  bool prepared_ = false;
  // Steps the graspers have not moved in. The shaped move of an action may
  // pause for one step near its end (seen on c1: still at step 40, a last
  // correction at 41, still from 42), so a pose counts as held after two.
  int held_steps_ = 0;
  static constexpr int kHeldSteps = 2;
  std::uint64_t frames_ = 0;
  std::uint64_t tracker_errors_ = 0;
  std::uint64_t region_frames_ = 0;
  PhaseTimes times_;
  std::chrono::steady_clock::time_point tracked_ = std::chrono::steady_clock::now();
};

}  // namespace tissueq::system
