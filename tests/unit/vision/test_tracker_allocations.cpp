// "Buffers allocated once per resolution": after the first frame the tracker
// must not allocate anything the bare OpenCV calls it wraps do not allocate
// themselves on the same frames. alloc_guard counts new/malloc and
// posix_memalign, where OpenCV's cv::Mat storage comes from (the image buffers
// are exactly what would show up there if they were reallocated).
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <opencv2/core/utility.hpp>

#include "alloc_guard.hpp"
#include "tissueq/vision/bare_pipeline.hpp"
#include "tissueq/vision/synthetic_frames.hpp"
#include "tissueq/vision/ttp_tracker.hpp"
#include "vision_test_util.hpp"

using namespace tissueq;
using namespace tissueq::vision;
using namespace tissueq::rt;

namespace {

struct Counts {
  std::uint64_t heap = 0;
};

template <typename F>
Counts count(F&& f) {
  test::alloc_guard_arm();
  f();
  Counts c;
  c.heap = test::alloc_guard_disarm();
  return c;
}

}  // namespace

TEST(TtpTrackerAllocations, SteadyStateAllocatesNoMoreThanTheBareOpenCvCalls) {
  // OpenCV's calls on one thread: with its thread pool, how a whole frame's
  // rows are split among the workers (and so how many per-chunk buffers a
  // call allocates) depends on the scheduling, and a loaded machine made the
  // bare calls' count differ from the tracker's by 8 of 767 (make test's ASan
  // run, 2026-12-24). On one thread both sides allocate the same way.
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  struct Restore {
    int n;
    ~Restore() { cv::setNumThreads(n); }
  } restore{threads};
  for (const SearchMode mode : {SearchMode::kGated, SearchMode::kFullFrame}) {
    TrackerConfig cfg;
    cfg.search = mode;
    TtpTracker tracker(cfg);
    BarePipeline bare;
    cv::Mat rgb;
    const cv::Mat* mask = nullptr;
    const void* mask_data = nullptr;
    Counts ours{}, base{};
    for (int k = 0; k < 60; ++k) {
      draw_synthetic(test::path_frame(k), rgb);
      hal::FrameBuffer fb{rgb.ptr<std::uint8_t>(), rgb.cols, rgb.rows, rgb.total() * 3};
      hal::FrameInfo info{k, static_cast<std::uint64_t>(k) + 1};
      rt::Observation o;
      std::array<SearchRect, 2> rects{};
      const int n = k == 0 ? 1 : tracker.plan_search(rects);
      if (k == 0) rects[0] = {0, 0, rgb.cols, rgb.rows};
      const Counts b = count([&] { bare.run(rgb, cfg, rects.data(), n); });
      const Counts c = count([&] { ASSERT_TRUE(tracker.track(fb, info, o).is_ok()); });
      ASSERT_TRUE(o.all_valid()) << k;
      if (k == 0) {
        mask = tracker.mask();
        ASSERT_NE(mask, nullptr);
        mask_data = mask->data;
        continue;  // the first frame allocates the buffers
      }
      EXPECT_EQ(tracker.mask()->data, mask_data) << "buffers are not reallocated";
      ours.heap += c.heap;
      base.heap += b.heap;
    }
    std::printf(
        "[figures] %s: allocations per frame over 59 frames: ours %.2f, bare OpenCV calls %.2f\n",
        mode == SearchMode::kGated ? "gated" : "full frame", ours.heap / 59.0, base.heap / 59.0);
    // findContours' output vectors (one std::vector<cv::Point> per contour) grow
    // on slightly different frames in the two runs, so single frames differ by
    // one either way; one allocation of our own per frame would add 59.
    EXPECT_LE(ours.heap, base.heap + base.heap / 100) << "the tracker adds allocations of its own";
  }
}

TEST(TtpTrackerAllocations, TheCounterSeesAnAllocation) {
  const Counts c = count([] {
    cv::Mat m(100, 100, CV_8UC1);
    m.setTo(1);
  });
  EXPECT_GE(c.heap, 1u) << "the guard must see a cv::Mat allocation (posix_memalign)";
}
