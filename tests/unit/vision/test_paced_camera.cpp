// hal_video::PacedCamera: recorded media paced at fps in wall time and
// restamped with CLOCK_MONOTONIC; the inner camera's errors pass unchanged.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "tissueq/hal/video/paced_camera.hpp"
#include "tissueq/rt/clock.hpp"

namespace tissueq::hal::video {
namespace {

// Frames stamped on a recording's own time line (7, 8, ...); an error on request.
class RecordedCamera final : public Camera {
 public:
  int width() const noexcept override { return 4; }
  int height() const noexcept override { return 2; }
  rt::Status grab(FrameBuffer& buf, FrameInfo& info) noexcept override {
    if (fail) return rt::Status::error(rt::Reason::kEndOfStream);
    buf.width = 4;
    buf.height = 2;
    info.stamp_ns = 7 + static_cast<std::int64_t>(sequence_);
    info.sequence = ++sequence_;
    return rt::Status::ok();
  }
  bool fail = false;

 private:
  std::uint64_t sequence_ = 0;
};

TEST(PacedCamera, PacesAtFpsAndRestampsWithTheMonotonicClock) {
  auto inner = std::make_unique<RecordedCamera>();
  RecordedCamera* rec = inner.get();
  PacedCamera cam(std::move(inner), 100.0);  // 10 ms a frame
  EXPECT_EQ(cam.width(), 4);
  EXPECT_EQ(cam.height(), 2);
  std::vector<std::uint8_t> px(4 * 2 * 3);
  FrameBuffer fb{px.data(), 0, 0, px.size()};
  FrameInfo info;
  const rt::MonotonicClock clock;
  const std::int64_t t0 = clock.now_ns();
  std::int64_t last = t0;
  for (std::uint64_t i = 1; i <= 5; ++i) {
    ASSERT_TRUE(cam.grab(fb, info).is_ok());
    EXPECT_EQ(info.sequence, i);     // the inner camera's
    EXPECT_GE(info.stamp_ns, last);  // CLOCK_MONOTONIC, not the recording's 7 + i
    last = info.stamp_ns;
  }
  EXPECT_LE(last, clock.now_ns());
  // The first frame at once, then one every 10 ms: at least 40 ms for five.
  EXPECT_GE(last - t0, 40'000'000);
  rec->fail = true;
  info.stamp_ns = -1;
  EXPECT_EQ(cam.grab(fb, info), rt::Status::error(rt::Reason::kEndOfStream));
  EXPECT_EQ(info.stamp_ns, -1);  // not restamped
}

TEST(PacedCamera, AStallRestartsThePacingInsteadOfBursting) {
  PacedCamera cam(std::make_unique<RecordedCamera>(), 50.0);  // 20 ms a frame
  std::vector<std::uint8_t> px(4 * 2 * 3);
  FrameBuffer fb{px.data(), 0, 0, px.size()};
  FrameInfo info;
  rt::MonotonicClock clock;
  ASSERT_TRUE(cam.grab(fb, info).is_ok());
  (void)clock.sleep_until(clock.now_ns() + 100'000'000);  // the consumer stalls 100 ms
  const std::int64_t t1 = clock.now_ns();
  ASSERT_TRUE(cam.grab(fb, info).is_ok());  // at once
  ASSERT_TRUE(cam.grab(fb, info).is_ok());  // then one period later, not at once
  EXPECT_GE(info.stamp_ns - t1, 20'000'000);
}

}  // namespace
}  // namespace tissueq::hal::video
