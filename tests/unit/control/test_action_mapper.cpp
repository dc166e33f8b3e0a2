#include <gtest/gtest.h>

#include "tissueq/control/action_mapper.hpp"

using namespace tissueq;
using control::ActionMapper;
using control::ActionMoves;
using control::GrasperTargets;

TEST(ActionMapper, MovesEachGrasperByOneStepInTheBaseFrame) {
  ActionMapper m;
  ASSERT_TRUE(m.configure(0.001).is_ok());
  const GrasperTargets cur{{{0.03, 0.05}, {0.07, 0.05}}};
  GrasperTargets out{};
  ASSERT_TRUE(m.apply(ActionMoves{{{+1, 0}, {0, -1}}}, cur, out).is_ok());
  EXPECT_DOUBLE_EQ(out[0].x, 0.031);
  EXPECT_DOUBLE_EQ(out[0].y, 0.05);
  EXPECT_DOUBLE_EQ(out[1].x, 0.07);
  EXPECT_DOUBLE_EQ(out[1].y, 0.049);
  ASSERT_TRUE(m.apply(ActionMoves{}, cur, out).is_ok());
  EXPECT_EQ(out, cur) << "both still";
}

TEST(ActionMapper, RejectsDiagonalOrOutOfRangeMoves) {
  ActionMapper m;
  const GrasperTargets cur{{{0.0, 0.0}, {1.0, 1.0}}};
  GrasperTargets out = cur;
  EXPECT_EQ(m.apply(ActionMoves{{{1, 1}, {0, 0}}}, cur, out).reason, rt::Reason::kInvalidArgument);
  EXPECT_EQ(m.apply(ActionMoves{{{0, 0}, {2, 0}}}, cur, out).reason, rt::Reason::kInvalidArgument);
  EXPECT_EQ(out, cur) << "untouched on error";
  EXPECT_FALSE(m.configure(0.0).is_ok());
  EXPECT_FALSE(m.configure(-1.0).is_ok());
  EXPECT_DOUBLE_EQ(m.step_m(), 0.001);
}
