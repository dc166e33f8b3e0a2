// VisionLoop: camera -> tracker -> mailbox, inline (step) and in its thread;
// a camera that stops delivering and a stream that ends are seen by the cycle
// as stale Observations with the reason.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include "tissueq/vision/synthetic_frames.hpp"
#include "tissueq/vision/vision_loop.hpp"

using namespace tissueq;
using namespace tissueq::vision;
using namespace tissueq::rt;

namespace {

// A camera playing a script: synthetic frames, with failures at chosen grabs.
class ScriptedCamera final : public hal::Camera {
 public:
  int frames = 5;      // frames before kEndOfStream
  int fail_from = -1;  // grabs from this index on fail with kIoError...
  int fail_count = 0;  // ...this many times
  int width() const noexcept override { return 640; }
  int height() const noexcept override { return 480; }
  rt::Status grab(hal::FrameBuffer& buf, hal::FrameInfo& info) noexcept override {
    const int k = calls_++;
    if (fail_from >= 0 && k >= fail_from && k < fail_from + fail_count)
      return rt::Status::error(rt::Reason::kIoError);
    if (delivered_ >= frames) return rt::Status::error(rt::Reason::kEndOfStream);
    SyntheticFrame f;
    f.ttp[0] = {200.0 + delivered_, 200.0, 8};
    f.ttp[1] = {400.0, 300.0 - delivered_, 8};
    draw_synthetic(f, img_);
    buf.width = 640;
    buf.height = 480;
    if (buf.capacity < buf.bytes()) return rt::Status::error(rt::Reason::kInvalidArgument);
    std::memcpy(buf.data, img_.data, buf.bytes());
    ++delivered_;
    info.sequence = static_cast<std::uint64_t>(delivered_);
    info.stamp_ns = delivered_ * 1'000'000LL;
    return rt::Status::ok();
  }

 private:
  int calls_ = 0;
  int delivered_ = 0;
  cv::Mat img_;
};

}  // namespace

TEST(VisionLoop, InlineStepsPublishFreshObservations) {
  ScriptedCamera cam;
  TtpTracker tracker;
  rt::LatestMailbox<rt::Observation> box;
  VisionLoop loop(cam, tracker, box);
  rt::Observation o;
  for (int k = 1; k <= 5; ++k) {
    ASSERT_TRUE(loop.step().is_ok()) << tracker.last_error();
    ASSERT_TRUE(box.take(o));
    EXPECT_EQ(o.sequence, static_cast<std::uint64_t>(k));
    EXPECT_TRUE(o.all_valid());
    EXPECT_NEAR(o.ttp[0].u, 200.0 + k - 1, 0.5);
    EXPECT_TRUE(o.fresh(k * 1'000'000LL, 0));
  }
  // The stream ends: one more Observation, stale (last frame's stamp), with why.
  EXPECT_EQ(loop.step().reason, rt::Reason::kEndOfStream);
  ASSERT_TRUE(box.take(o));
  EXPECT_EQ(o.frame_error, rt::Reason::kEndOfStream);
  EXPECT_EQ(o.sequence, 5u);
  EXPECT_EQ(o.ttp[0].why, rt::TtpInvalid::kNoFrame);
  EXPECT_FALSE(o.fresh(5'000'000LL + 20'000'000LL, 10'000'000LL)) << "20 ms old";
  EXPECT_TRUE(loop.stats().ended);
}

TEST(VisionLoop, ACameraThatStopsDeliveringIsSeenAsStaleWithTheReason) {
  ScriptedCamera cam;
  cam.frames = 4;
  cam.fail_from = 2;
  cam.fail_count = 3;
  TtpTracker tracker;
  rt::LatestMailbox<rt::Observation> box;
  VisionLoop loop(cam, tracker, box);
  rt::Observation o;
  ASSERT_TRUE(loop.step().is_ok());
  ASSERT_TRUE(loop.step().is_ok());
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(loop.step().reason, rt::Reason::kIoError);
    ASSERT_TRUE(box.take(o));
    EXPECT_EQ(o.frame_error, rt::Reason::kIoError);
    EXPECT_EQ(o.sequence, 2u) << "the sequence does not advance without a frame";
    EXPECT_FALSE(o.ttp[0].valid);
  }
  ASSERT_TRUE(loop.step().is_ok()) << "the camera came back";
  ASSERT_TRUE(box.take(o));
  EXPECT_EQ(o.sequence, 3u);
  EXPECT_TRUE(o.all_valid());
  EXPECT_EQ(loop.stats().camera_errors, 3u);
  EXPECT_EQ(loop.stats().frames, 3u);
}

TEST(VisionLoop, ThreadRunsToTheEndOfTheStream) {
  ScriptedCamera cam;
  cam.frames = 20;
  cam.fail_from = 5;
  cam.fail_count = 2;
  TtpTracker tracker;
  rt::LatestMailbox<rt::Observation> box;
  VisionLoopConfig cfg;
  cfg.retry_sleep_ns = 1'000'000;
  VisionLoop loop(cam, tracker, box, cfg);
  ASSERT_TRUE(loop.start().is_ok());
  EXPECT_EQ(loop.start().reason, rt::Reason::kNotEnabled) << "already running";
  std::uint64_t last_seq = 0;
  rt::Observation o;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (loop.running() && std::chrono::steady_clock::now() < deadline) {
    if (box.take(o)) {
      EXPECT_GE(o.sequence, last_seq) << "never goes back";
      last_seq = o.sequence;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  loop.stop();
  EXPECT_FALSE(loop.running());
  box.take(o);  // the newest, if not taken yet; box.last() is it either way
  EXPECT_EQ(box.last().frame_error, rt::Reason::kEndOfStream);
  EXPECT_EQ(box.last().sequence, 20u);
  const VisionStats s = loop.stats();
  EXPECT_TRUE(s.ended);
  EXPECT_EQ(s.frames, 20u);
  EXPECT_EQ(s.camera_errors, 3u) << "two failures and the end";
}

TEST(VisionLoop, StopEndsALiveStream) {
  ScriptedCamera cam;
  cam.frames = 1'000'000;
  TtpTracker tracker;
  rt::LatestMailbox<rt::Observation> box;
  VisionLoop loop(cam, tracker, box);
  ASSERT_TRUE(loop.start().is_ok());
  while (box.published() < 3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  loop.stop();
  EXPECT_FALSE(loop.running());
  EXPECT_FALSE(loop.stats().ended);
}
