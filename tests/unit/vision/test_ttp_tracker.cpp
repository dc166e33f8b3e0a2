// The tracker on synthetic frames with known sub-pixel truth: accuracy (clean
// and noisy), occlusion by a grasper bar, crossing TTPs. The figures printed
// here are the ones docs/vision.md quotes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "tissueq/vision/synthetic_frames.hpp"
#include "tissueq/vision/ttp_tracker.hpp"
#include "vision_test_util.hpp"

using namespace tissueq;
using namespace tissueq::vision;
using namespace tissueq::rt;
using tissueq::test::error_px;
using tissueq::test::path_frame;
using tissueq::test::quantile;
using tissueq::test::track_mat;

namespace {

struct Accuracy {
  double median = 0, p99 = 0, max = 0;
  double valid_fraction = 0;
};

// Runs one tracker per centre method on the same frames.
std::array<Accuracy, 2> measure(int frames, bool noisy) {
  TrackerConfig mec_cfg;
  mec_cfg.centre = CentreMethod::kMinEnclosingCircle;
  TrackerConfig cen_cfg;
  cen_cfg.centre = CentreMethod::kCentroid;
  TtpTracker trackers[2] = {TtpTracker(mec_cfg), TtpTracker(cen_cfg)};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> gain(0.7, 1.3);
  std::vector<double> err[2];
  int valid[2] = {0, 0};
  cv::Mat rgb;
  for (int k = 0; k < frames; ++k) {
    SyntheticFrame f = path_frame(k);
    if (noisy) {
      f.noise_sigma = 10;
      f.optics_blur_sigma = 1.0;
      f.brightness = gain(rng);
      f.seed = static_cast<std::uint64_t>(k) + 1;
    }
    draw_synthetic(f, rgb);
    for (int m = 0; m < 2; ++m) {
      const rt::Observation o = track_mat(trackers[m], rgb, static_cast<std::uint64_t>(k) + 1);
      for (unsigned i = 0; i < 2; ++i) {
        if (!o.ttp[i].valid) continue;
        ++valid[m];
        err[m].push_back(error_px(o.ttp[i], f.ttp[i]));
      }
    }
  }
  std::array<Accuracy, 2> a;
  for (int m = 0; m < 2; ++m) {
    a[static_cast<unsigned>(m)] = {quantile(err[m], 0.5), quantile(err[m], 0.99),
                                   quantile(err[m], 1.0), valid[m] / (2.0 * frames)};
  }
  return a;
}

void print(const char* what, const Accuracy& a) {
  std::printf("[figures] %-28s median %.3f px  p99 %.3f px  max %.3f px  valid %.4f\n", what,
              a.median, a.p99, a.max, a.valid_fraction);
}

}  // namespace

TEST(TtpTrackerAccuracy, CleanFramesMeetTheGoals) {
  const auto [mec, cen] = measure(1000, false);
  print("clean, min enclosing circle", mec);
  print("clean, centroid", cen);
  EXPECT_LE(mec.median, 0.5);
  EXPECT_LE(mec.p99, 1.5);
  EXPECT_GE(mec.valid_fraction, 0.999);
  EXPECT_LE(cen.median, 0.5);
  EXPECT_LE(cen.p99, 1.5);
}

TEST(TtpTrackerAccuracy, NoiseBlurAndBrightnessStillWithinOnePixel) {
  const auto [mec, cen] = measure(300, true);
  print("noisy, min enclosing circle", mec);
  print("noisy, centroid", cen);
  EXPECT_LE(mec.median, 1.0);
  EXPECT_LE(cen.median, 1.0);
  EXPECT_GE(mec.valid_fraction, 0.999);
}

// A grey bar slides over TTP 1 from one side to the other; TTP 2 stays visible.
TEST(TtpTrackerOcclusion, MoreThanHalfCoveredIsInvalidFullyVisibleIsValid) {
  TtpTracker tracker;
  cv::Mat rgb;
  int covered_frames = 0, covered_invalid = 0, visible_frames = 0, visible_valid = 0;
  std::vector<double> partial_err;  // error of every frame where TTP 1 was valid
  std::uint64_t seq = 0;
  for (int pass = 0; pass < 6; ++pass) {
    for (int k = -40; k <= 40; ++k) {
      SyntheticFrame f;
      f.ttp[0] = {250.3 + 0.11 * pass, 200.6, 8.0 + 0.5 * pass};
      f.ttp[1] = {420.7, 300.2, 9.0};
      f.bars.push_back(
          {250.3 + 0.6 * k + 0.07 * pass, 200.0, 300.0, 14.0 + 2 * pass, 90.0 + 7.0 * pass});
      draw_synthetic(f, rgb);
      const rt::Observation o = track_mat(tracker, rgb, ++seq);
      const double c = covered_fraction(f.ttp[0], f.bars);
      if (c > 0.5) {
        ++covered_frames;
        if (!o.ttp[0].valid) ++covered_invalid;
        EXPECT_FALSE(o.ttp[0].valid) << "pass " << pass << " k " << k << " covered " << c;
      } else if (c == 0.0) {
        ++visible_frames;
        if (o.ttp[0].valid) ++visible_valid;
        EXPECT_TRUE(o.ttp[0].valid)
            << "pass " << pass << " k " << k << " " << rt::to_string(o.ttp[0].why);
      }
      EXPECT_TRUE(o.ttp[1].valid) << k;
      if (o.ttp[0].valid) {
        partial_err.push_back(error_px(o.ttp[0], f.ttp[0]));
        if (c == 0.0) {
          EXPECT_LT(partial_err.back(), 1.0) << k;
        }
      }
    }
  }
  std::printf(
      "[figures] occlusion: >half covered flagged invalid %d/%d, fully visible valid %d/%d\n",
      covered_invalid, covered_frames, visible_valid, visible_frames);
  std::printf(
      "[figures] occlusion: error of frames accepted as valid: median %.3f p99 %.3f max %.3f px\n",
      quantile(partial_err, 0.5), quantile(partial_err, 0.99), quantile(partial_err, 1.0));
  EXPECT_LT(quantile(partial_err, 1.0), 1.5) << "a partly covered TTP accepted as valid";
  EXPECT_GT(covered_frames, 50);
  EXPECT_GT(visible_frames, 50);
}

// Two TTPs crossing each other, once passing close (their blobs merge) and
// once with a vertical gap; identities must survive both.
TEST(TtpTrackerCrossing, IdentitiesSurviveACrossing) {
  for (const double gap : {4.0, 30.0}) {
    TtpTracker tracker;
    cv::Mat rgb;
    int merged = 0;
    for (int k = 0; k <= 80; ++k) {
      SyntheticFrame f;
      f.ttp[0] = {150.25 + 4.0 * k, 240.4, 8.0};
      f.ttp[1] = {470.6 - 4.0 * k, 240.4 + gap, 8.0};
      draw_synthetic(f, rgb);
      const rt::Observation o = track_mat(tracker, rgb, static_cast<std::uint64_t>(k) + 1);
      for (unsigned i = 0; i < 2; ++i) {
        if (o.ttp[i].valid) {
          EXPECT_LT(error_px(o.ttp[i], f.ttp[i]), 1.5)
              << "gap " << gap << " k " << k << " ttp " << i;
        } else {
          EXPECT_EQ(o.ttp[i].why, rt::TtpInvalid::kMerged) << "gap " << gap << " k " << k;
          ++merged;
        }
      }
    }
    if (gap < 16) {
      EXPECT_GT(merged, 0) << "the discs overlap near k = 40";
    } else {
      EXPECT_EQ(merged, 0);
    }
  }
}

// The gated search looks at less of the frame but must see the same blobs.
TEST(TtpTrackerSearch, GatedAndFullFrameGiveTheSameObservations) {
  TrackerConfig gated;
  TrackerConfig full;
  full.search = SearchMode::kFullFrame;
  TtpTracker a(gated), b(full);
  cv::Mat rgb;
  double max_diff = 0;
  for (int k = 0; k < 200; ++k) {
    SyntheticFrame f = path_frame(k);
    f.noise_sigma = 6;
    f.seed = static_cast<std::uint64_t>(k) + 3;
    draw_synthetic(f, rgb);
    const rt::Observation oa = track_mat(a, rgb, static_cast<std::uint64_t>(k) + 1);
    const rt::Observation ob = track_mat(b, rgb, static_cast<std::uint64_t>(k) + 1);
    for (unsigned i = 0; i < 2; ++i) {
      EXPECT_EQ(oa.ttp[i].valid, ob.ttp[i].valid) << k;
      max_diff =
          std::max(max_diff, std::hypot(oa.ttp[i].u - ob.ttp[i].u, oa.ttp[i].v - ob.ttp[i].v));
    }
    if (k > 0) {
      int searched = 0;
      for (int r = 0; r < a.search_rect_count(); ++r)
        searched += a.search_rects()[r].width * a.search_rects()[r].height;
      EXPECT_LT(searched, 640 * 480 / 2) << k;
    }
  }
  std::printf("[figures] gated vs full-frame search: max position difference %.4f px\n", max_diff);
  EXPECT_LT(max_diff, 0.2);
}

TEST(TtpTrackerSearch, DeterministicForTheSameFrames) {
  std::vector<rt::Observation> first;
  for (int run = 0; run < 2; ++run) {
    TtpTracker t;
    cv::Mat rgb;
    for (int k = 0; k < 50; ++k) {
      SyntheticFrame f = path_frame(k);
      f.noise_sigma = 10;
      f.seed = static_cast<std::uint64_t>(k) + 1;
      draw_synthetic(f, rgb);
      const rt::Observation o = track_mat(t, rgb, static_cast<std::uint64_t>(k) + 1);
      if (run == 0) {
        first.push_back(o);
      } else {
        EXPECT_EQ(o.ttp[0].u, first[static_cast<unsigned>(k)].ttp[0].u);
        EXPECT_EQ(o.ttp[1].v, first[static_cast<unsigned>(k)].ttp[1].v);
      }
    }
  }
}

// The rect gate (a camera reading out its windows one at a time): asked once
// per search rect, in plan order, before the rect is read; the observations
// are those of a tracker given whole frames. A gate that refuses a rect
// refuses the frame as a missing one.
TEST(TtpTrackerSearch, RectGateIsAskedPerRectInOrderAndCanRefuse) {
  struct Gate final : RectGate {
    std::vector<int> asked;
    int refuse = -1;  // the rect refused (-1: none)
    bool await_rect(int k) noexcept override {
      asked.push_back(k);
      return k != refuse;
    }
  } gate;
  TtpTracker gated, plain;
  gated.set_rect_gate(&gate);
  cv::Mat rgb;
  int two_window_frames = 0;
  for (int k = 0; k < 60; ++k) {
    gate.asked.clear();
    draw_synthetic(path_frame(k), rgb);
    const rt::Observation og = track_mat(gated, rgb, static_cast<std::uint64_t>(k) + 1);
    const rt::Observation op = track_mat(plain, rgb, static_cast<std::uint64_t>(k) + 1);
    const int rects = gated.search_rect_count();  // the rects it searched
    ASSERT_GE(rects, 1) << k;
    two_window_frames += rects == 2 ? 1 : 0;
    ASSERT_EQ(static_cast<int>(gate.asked.size()), rects) << k;
    for (int r = 0; r < rects; ++r) EXPECT_EQ(gate.asked[static_cast<std::size_t>(r)], r);
    for (unsigned i = 0; i < 2; ++i) {
      EXPECT_EQ(og.ttp[i].valid, op.ttp[i].valid) << k;
      EXPECT_EQ(og.ttp[i].u, op.ttp[i].u) << k;
      EXPECT_EQ(og.ttp[i].v, op.ttp[i].v) << k;
    }
  }
  EXPECT_GT(two_window_frames, 30) << "two windows once both TTPs are tracked";
  std::array<SearchRect, 2> plan{};
  gate.refuse = gated.plan_search(plan) - 1;  // the last window of the next frame
  draw_synthetic(path_frame(60), rgb);
  hal::FrameBuffer fb{rgb.ptr<std::uint8_t>(), rgb.cols, rgb.rows, rgb.total() * rgb.elemSize()};
  hal::FrameInfo info;
  info.sequence = 61;
  rt::Observation o;
  EXPECT_EQ(gated.track(fb, info, o), rt::Status::error(rt::Reason::kIoError));
  EXPECT_EQ(o.frame_error, rt::Reason::kIoError);
  EXPECT_FALSE(o.ttp[0].valid);
  EXPECT_FALSE(o.ttp[1].valid);
  EXPECT_NE(std::string(gated.last_error()).find("did not come"), std::string::npos);
}
