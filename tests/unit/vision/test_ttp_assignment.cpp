// TtpAssigner on hand-made blobs: identities, gating, validity reasons.
#include <gtest/gtest.h>

#include <vector>

#include "tissueq/vision/ttp_assignment.hpp"

using namespace tissueq::rt;
using namespace tissueq::vision;

namespace {

Blob blob(double u, double v, double area = 200.0, bool border = false, double radius = 8.0) {
  Blob b;
  b.u = u;
  b.v = v;
  b.area_px = area;
  b.radius_px = radius;
  b.touches_border = border;
  return b;
}

Observation run(TtpAssigner& a, std::vector<Blob> blobs) {
  Observation o;
  a.update(blobs.data(), static_cast<int>(blobs.size()), 640, 480, o);
  return o;
}

}  // namespace

TEST(TtpAssigner, FirstFrameTakesTheTwoLargestLeftToRight) {
  TtpAssigner a;
  const Observation o = run(a, {blob(300, 100), blob(50, 50, 10), blob(100, 200, 210)});
  ASSERT_TRUE(o.all_valid());
  EXPECT_DOUBLE_EQ(o.ttp[0].u, 100);
  EXPECT_DOUBLE_EQ(o.ttp[0].v, 200);
  EXPECT_DOUBLE_EQ(o.ttp[1].u, 300);
  EXPECT_TRUE(a.tracking());
}

TEST(TtpAssigner, NoTracksUntilTwoBlobsAreSeen) {
  TtpAssigner a;
  Observation o = run(a, {blob(300, 100)});
  EXPECT_FALSE(a.tracking());
  EXPECT_EQ(o.ttp[0].why, TtpInvalid::kMissing);
  EXPECT_EQ(o.ttp[1].why, TtpInvalid::kMissing);
  o = run(a, {blob(300, 100), blob(400, 100)});
  EXPECT_TRUE(o.all_valid());
}

TEST(TtpAssigner, InitialPositionsDecideIdentities) {
  AssignmentConfig cfg;
  cfg.has_initial = true;
  cfg.initial_px = {{{400, 100}, {100, 100}}};  // TTP 1 on the right this time
  TtpAssigner a(cfg);
  const Observation o = run(a, {blob(99, 101), blob(402, 99)});
  ASSERT_TRUE(o.all_valid());
  EXPECT_DOUBLE_EQ(o.ttp[0].u, 402);
  EXPECT_DOUBLE_EQ(o.ttp[1].u, 99);
}

TEST(TtpAssigner, CrossingTtpsKeepTheirIdentities) {
  TtpAssigner a;
  // TTP 1 moves right, TTP 2 left, 4 px apart vertically (small blobs that do
  // not touch); at frame 20 both are at u = 200, one frame later each blob is
  // almost as near to the other TTP's last position as to its own.
  for (int k = 0; k <= 40; ++k) {
    const double u1 = 100 + 5.0 * k;
    const double u2 = 300 - 5.0 * k;
    // Blob order alternates so that index order cannot carry the identity.
    const Observation o = k % 2
                              ? run(a, {blob(u2, 104, 20, false, 1), blob(u1, 100, 20, false, 1)})
                              : run(a, {blob(u1, 100, 20, false, 1), blob(u2, 104, 20, false, 1)});
    ASSERT_TRUE(o.all_valid()) << k;
    EXPECT_DOUBLE_EQ(o.ttp[0].u, u1) << k;
    EXPECT_DOUBLE_EQ(o.ttp[1].u, u2) << k;
  }
}

TEST(TtpAssigner, OneBlobHoldingBothIsMergedThenTheyComeApartUnswapped) {
  TtpAssigner a;
  for (int k = 0; k < 10; ++k) run(a, {blob(100 + 4.0 * k, 100), blob(200 - 4.0 * k, 100)});
  // k = 10..14: the discs overlap and form one blob of about twice the area.
  for (int k = 10; k < 15; ++k) {
    const Observation o = run(a, {blob(150, 100, 380)});
    EXPECT_EQ(o.ttp[0].why, TtpInvalid::kMerged) << k;
    EXPECT_EQ(o.ttp[1].why, TtpInvalid::kMerged) << k;
    EXPECT_FALSE(o.ttp[0].valid);
  }
  // k = 15: apart again, TTP 1 now on the right.
  const Observation o = run(a, {blob(200 - 4.0 * 15, 100), blob(100 + 4.0 * 15, 100)});
  ASSERT_TRUE(o.all_valid());
  EXPECT_DOUBLE_EQ(o.ttp[0].u, 160);
  EXPECT_DOUBLE_EQ(o.ttp[1].u, 140);
}

TEST(TtpAssigner, SmallBlobIsTooSmallAndBorderBlobIsOutside) {
  TtpAssigner a;
  run(a, {blob(100, 100), blob(300, 100)});
  Observation o = run(a, {blob(100, 100, 90), blob(300, 100, 190)});
  EXPECT_EQ(o.ttp[0].why, TtpInvalid::kTooSmall);
  EXPECT_FALSE(o.ttp[0].valid);
  EXPECT_TRUE(o.ttp[1].valid) << "95 % of the usual area is a visible TTP";
  o = run(a, {blob(100, 100), blob(301, 100, 200, true)});
  EXPECT_TRUE(o.ttp[0].valid);
  EXPECT_EQ(o.ttp[1].why, TtpInvalid::kOutsideImage);
}

TEST(TtpAssigner, MissingBlobThenOutsideWhenThePredictionLeavesTheImage) {
  TtpAssigner a;
  run(a, {blob(100, 100), blob(620, 100)});
  run(a, {blob(100, 100), blob(630, 100)});  // TTP 2 moves right: velocity 5 px/frame
  run(a, {blob(100, 100), blob(638, 100)});  // velocity 0.5 * 5 + 0.5 * 8 = 6.5
  Observation o = run(a, {blob(100, 100)});
  EXPECT_EQ(o.ttp[1].why, TtpInvalid::kOutsideImage) << "predicted at u = 644.5";
  EXPECT_DOUBLE_EQ(o.ttp[1].u, 644.5);
  AssignmentConfig cfg;
  TtpAssigner b(cfg);
  run(b, {blob(100, 100), blob(300, 100)});
  o = run(b, {blob(100, 100)});
  EXPECT_TRUE(o.ttp[0].valid);
  EXPECT_EQ(o.ttp[1].why, TtpInvalid::kMissing);
  EXPECT_DOUBLE_EQ(o.ttp[1].u, 300) << "an invalid TTP reports its prediction";
}

TEST(TtpAssigner, GateRefusesFarBlobsAndGrowsWhileLost) {
  AssignmentConfig cfg;
  cfg.gate_px = 20;
  cfg.gate_growth_px = 10;
  cfg.max_gate_px = 60;
  TtpAssigner a(cfg);
  run(a, {blob(100, 100), blob(300, 100)});
  // TTP 2 jumped 35 px: outside the 20 px gate.
  Observation o = run(a, {blob(100, 100), blob(335, 100)});
  EXPECT_EQ(o.ttp[1].why, TtpInvalid::kMissing);
  EXPECT_DOUBLE_EQ(a.gate(1), 30);
  o = run(a, {blob(100, 100), blob(335, 100)});
  EXPECT_EQ(o.ttp[1].why, TtpInvalid::kMissing);
  EXPECT_DOUBLE_EQ(a.gate(1), 40);
  o = run(a, {blob(100, 100), blob(335, 100)});
  EXPECT_TRUE(o.ttp[1].valid) << "found again once the gate reached 40 px";
  EXPECT_DOUBLE_EQ(a.gate(1), 20);
}

TEST(TtpAssigner, NoFrameLeavesTheTracksAlone) {
  TtpAssigner a;
  run(a, {blob(100, 100), blob(300, 100)});
  const TtpTrack before = a.track(0);
  Observation o;
  a.no_frame(o);
  EXPECT_EQ(o.ttp[0].why, TtpInvalid::kNoFrame);
  EXPECT_EQ(o.ttp[1].why, TtpInvalid::kNoFrame);
  EXPECT_EQ(a.track(0).frames_invalid, before.frames_invalid);
  EXPECT_DOUBLE_EQ(o.ttp[0].u, 100);
}

TEST(TtpAssigner, ConfigValidationNamesTheField) {
  TrackerConfig c;
  EXPECT_EQ(validate(c), nullptr);
  c.blur_kernel = 4;
  EXPECT_NE(validate(c), nullptr);
  c = {};
  c.hsv.low[0] = 90;
  EXPECT_NE(validate(c), nullptr);
  c = {};
  c.width = 640;
  EXPECT_NE(validate(c), nullptr) << "width without height";
  c = {};
  c.assign.min_area_fraction = 1.5;
  EXPECT_NE(validate(c), nullptr);
}
