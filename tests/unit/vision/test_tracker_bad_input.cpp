// Bad frames and bad configuration: a clear error and an invalid Observation
// with the reason, never a crash, and the tracker keeps working afterwards.
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "tissueq/vision/synthetic_frames.hpp"
#include "tissueq/vision/ttp_tracker.hpp"
#include "vision_test_util.hpp"

using namespace tissueq;
using namespace tissueq::vision;
using namespace tissueq::rt;
using rt::TtpInvalid;

namespace {

void expect_refused(const rt::Status& st, const rt::Observation& o, rt::Reason why,
                    std::uint64_t seq) {
  EXPECT_FALSE(st.is_ok());
  EXPECT_EQ(st.reason, why);
  EXPECT_EQ(o.frame_error, why);
  EXPECT_EQ(o.sequence, seq) << "the refused frame's sequence is carried";
  for (const auto& t : o.ttp) {
    EXPECT_FALSE(t.valid);
    EXPECT_EQ(t.why, TtpInvalid::kNoFrame);
  }
}

cv::Mat good_frame() {
  SyntheticFrame f;
  f.ttp[0] = {200.4, 200.7, 8};
  f.ttp[1] = {400.2, 260.1, 8};
  cv::Mat rgb;
  draw_synthetic(f, rgb);
  return rgb;
}

}  // namespace

TEST(TtpTrackerBadInput, EmptyShortAndNullFramesAreRefused) {
  TtpTracker t;
  rt::Observation o;
  hal::FrameInfo info{123, 7};
  hal::FrameBuffer empty;
  expect_refused(t.track(empty, info, o), o, rt::Reason::kInvalidArgument, 7);
  EXPECT_NE(std::string(t.last_error()).find("empty"), std::string::npos) << t.last_error();
  EXPECT_EQ(o.frame_stamp_ns, 123);

  std::vector<std::uint8_t> small(100);
  hal::FrameBuffer shortbuf{small.data(), 640, 480, small.size()};
  expect_refused(t.track(shortbuf, info, o), o, rt::Reason::kInvalidArgument, 7);
  EXPECT_NE(std::string(t.last_error()).find("shorter"), std::string::npos) << t.last_error();

  hal::FrameBuffer negative{small.data(), -3, 10, small.size()};
  expect_refused(t.track(negative, info, o), o, rt::Reason::kInvalidArgument, 7);
}

TEST(TtpTrackerBadInput, WrongSizeAfterTheFirstFrameIsRefusedAndTracksSurvive) {
  TtpTracker t;
  const cv::Mat rgb = good_frame();
  rt::Observation o = test::track_mat(t, rgb, 1);
  ASSERT_TRUE(o.all_valid());
  cv::Mat small(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  o = test::track_mat(t, small, 2);
  expect_refused(rt::Status::error(o.frame_error), o, rt::Reason::kInvalidArgument, 2);
  EXPECT_NE(std::string(t.last_error()).find("320x240"), std::string::npos) << t.last_error();
  EXPECT_NEAR(o.ttp[0].u, 200.4, 0.5) << "the refused frame reports the last positions";
  o = test::track_mat(t, rgb, 3);
  EXPECT_TRUE(o.all_valid()) << "a good frame after a bad one is tracked again";
  EXPECT_STREQ(t.last_error(), "");
}

TEST(TtpTrackerBadInput, ConfiguredResolutionRefusesOtherSizesFromTheStart) {
  TrackerConfig cfg;
  cfg.width = 320;
  cfg.height = 240;
  TtpTracker t(cfg);
  rt::Observation o = test::track_mat(t, good_frame(), 1);
  EXPECT_EQ(o.frame_error, rt::Reason::kInvalidArgument);
}

TEST(TtpTrackerBadInput, WrongTypeAndEmptyMatsAreRefused) {
  TtpTracker t;
  rt::Observation o;
  const hal::FrameInfo info{0, 4};
  const cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(0));
  expect_refused(t.track(grey, ChannelOrder::kBgr, info, o), o, rt::Reason::kInvalidArgument, 4);
  EXPECT_NE(std::string(t.last_error()).find("CV_8UC3"), std::string::npos);
  const cv::Mat deep(480, 640, CV_16UC3, cv::Scalar(0, 0, 0));
  expect_refused(t.track(deep, ChannelOrder::kRgb, info, o), o, rt::Reason::kInvalidArgument, 4);
  const cv::Mat none;
  expect_refused(t.track(none, ChannelOrder::kRgb, info, o), o, rt::Reason::kInvalidArgument, 4);
  // A BGR Mat of the right kind works (the channel order is the caller's word).
  cv::Mat bgr;
  cv::cvtColor(good_frame(), bgr, cv::COLOR_RGB2BGR);
  EXPECT_TRUE(t.track(bgr, ChannelOrder::kBgr, info, o).is_ok());
  EXPECT_TRUE(o.all_valid());
}

TEST(TtpTrackerBadInput, ABlankOrSaturatedFrameGivesMissingNotACrash) {
  TtpTracker t;
  ASSERT_TRUE(test::track_mat(t, good_frame(), 1).all_valid());
  for (const double level : {0.0, 255.0}) {
    const cv::Mat flat(480, 640, CV_8UC3, cv::Scalar::all(level));
    const rt::Observation o = test::track_mat(t, flat, 2);
    EXPECT_EQ(o.frame_error, rt::Reason::kNone);
    EXPECT_EQ(o.ttp[0].why, TtpInvalid::kMissing);
    EXPECT_EQ(o.ttp[1].why, TtpInvalid::kMissing);
  }
  // An all-green frame: one blob touching every border.
  const cv::Mat green(480, 640, CV_8UC3, cv::Scalar(40, 180, 60));
  const rt::Observation o = test::track_mat(t, green, 3);
  EXPECT_FALSE(o.ttp[0].valid);
  EXPECT_FALSE(o.ttp[1].valid);
}

TEST(TtpTrackerBadInput, BadConfigIsNotConfiguredOnEveryFrame) {
  TrackerConfig cfg;
  cfg.blur_kernel = 2;
  TtpTracker t(cfg);
  rt::Observation o;
  const cv::Mat rgb = good_frame();
  const rt::Status st = t.track(rgb, ChannelOrder::kRgb, {0, 1}, o);
  EXPECT_EQ(st.reason, rt::Reason::kNotConfigured);
  EXPECT_NE(std::string(t.last_error()).find("blur_kernel"), std::string::npos) << t.last_error();
  EXPECT_EQ(t.configure(640, 480).reason, rt::Reason::kNotConfigured);
}

TEST(TtpTrackerBadInput, TinyFramesWork) {
  TtpTracker t;
  const cv::Mat one(1, 1, CV_8UC3, cv::Scalar(40, 180, 60));
  rt::Observation o;
  EXPECT_TRUE(t.track(one, ChannelOrder::kRgb, {0, 1}, o).is_ok()) << t.last_error();
  EXPECT_FALSE(o.ttp[0].valid);
}

TEST(TtpTrackerBadInput, ATtpLeavingTheImageIsOutsideImage) {
  TtpTracker t;
  cv::Mat rgb;
  rt::Observation o;
  bool saw_outside = false;
  for (int k = 0; k < 60; ++k) {
    SyntheticFrame f;
    f.ttp[0] = {300.0, 240.0, 8};
    f.ttp[1] = {560.0 + 2.0 * k, 240.0, 8};  // walks out of the right edge
    draw_synthetic(f, rgb);
    o = test::track_mat(t, rgb, static_cast<std::uint64_t>(k) + 1);
    EXPECT_TRUE(o.ttp[0].valid);
    if (f.ttp[1].u + 9 < 639) {
      EXPECT_TRUE(o.ttp[1].valid) << k;
    }
    if (f.ttp[1].u > 639.5 - 8.0) {
      EXPECT_FALSE(o.ttp[1].valid) << k;
      if (o.ttp[1].why == TtpInvalid::kOutsideImage) saw_outside = true;
    }
  }
  EXPECT_TRUE(saw_outside);
  EXPECT_EQ(o.ttp[1].why, TtpInvalid::kOutsideImage) << "gone past the edge";
}
