#pragma once
// Camera -> TtpTracker -> LatestMailbox<Observation>: the vision side of the
// hand-off to the real-time cycle. step() does one frame (used inline, in
// lockstep simulation, and by tests); start() runs step() in a thread named
// "tq-vision" until stop() or the end of the stream. Not real-time; the cycle
// only ever touches the mailbox (wait-free).
//
// Every step publishes exactly one Observation:
//  - a frame was grabbed: the tracker's Observation (stamp and sequence of the
//    frame; frame_error kNone, or kInvalidArgument for an unusable frame);
//  - the camera gave none: the last good frame's stamp and sequence with both
//    TTPs kNoFrame and frame_error = the camera's reason (kTimeout, kIoError,
//    kEndOfStream, ...), so the cycle's age check sees the staleness and knows why.
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "tissueq/hal/camera.hpp"
#include "tissueq/rt/mailbox.hpp"
#include "tissueq/rt/observation.hpp"
#include "tissueq/vision/ttp_tracker.hpp"

namespace tissueq::vision {

struct VisionLoopConfig {
  // Pause after a failed grab before trying again (a device that stopped).
  std::int64_t retry_sleep_ns = 10'000'000;
};

struct VisionStats {
  std::uint64_t frames = 0;          // frames grabbed
  std::uint64_t tracker_errors = 0;  // frames the tracker refused
  std::uint64_t camera_errors = 0;   // grabs that gave no frame
  rt::Reason last_error = rt::Reason::kNone;
  bool ended = false;  // the stream reported kEndOfStream
};

class VisionLoop {
 public:
  // The camera, tracker and mailbox must outlive the loop.
  VisionLoop(hal::Camera& camera, TtpTracker& tracker, rt::LatestMailbox<rt::Observation>& mailbox,
             const VisionLoopConfig& cfg = {});
  ~VisionLoop();  // stops the thread if running
  VisionLoop(const VisionLoop&) = delete;
  VisionLoop& operator=(const VisionLoop&) = delete;

  // One grab + track + publish. Returns the grab's status if it failed, else
  // the tracker's. The frame buffer is sized for the camera on the first call.
  // Not real-time safe; call from one thread only (not while start()ed).
  rt::Status step();

  // Runs step() in a new thread until stop() or kEndOfStream.
  // ok, or error(kNotEnabled) when already running. Not real-time safe.
  rt::Status start();
  // Asks the thread to finish and joins it (returns after the current grab,
  // which the camera bounds by its own timeout). Idempotent.
  void stop();
  bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  // Counters, readable from any thread.
  VisionStats stats() const noexcept;
  // The Observation last published (read it only while the thread is not running).
  const rt::Observation& last_published() const noexcept { return last_; }

 private:
  void publish_error(rt::Reason why);
  void run();

  hal::Camera& camera_;
  TtpTracker& tracker_;
  rt::LatestMailbox<rt::Observation>& mailbox_;
  VisionLoopConfig cfg_;
  std::vector<std::uint8_t> pixels_;
  rt::Observation last_{};
  std::int64_t last_good_stamp_ = 0;
  std::uint64_t last_good_sequence_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> frames_{0}, tracker_errors_{0}, camera_errors_{0};
  std::atomic<std::uint16_t> last_error_{0};
  std::atomic<bool> ended_{false};
};

}  // namespace tissueq::vision
