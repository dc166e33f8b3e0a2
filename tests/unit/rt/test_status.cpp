#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>

#include "tissueq/rt/status.hpp"

namespace rt = tissueq::rt;
using tissueq::rt::Reason;
using tissueq::rt::Status;
using tissueq::rt::StatusCode;

TEST(Status, IsASmallTrivialValue) {
  static_assert(std::is_trivially_copyable_v<Status>);
  static_assert(sizeof(Status) <= 4);
  EXPECT_TRUE(Status::ok().is_ok());
  EXPECT_TRUE(static_cast<bool>(Status::ok()));
  EXPECT_FALSE(static_cast<bool>(Status::error(Reason::kTimeout)));
}

TEST(Status, FailSafeIsDistinctFromError) {
  const Status e = Status::error(Reason::kHeartbeatLost);
  const Status f = Status::fail_safe(Reason::kHeartbeatLost);
  EXPECT_FALSE(e.is_fail_safe());
  EXPECT_TRUE(f.is_fail_safe());
  EXPECT_NE(e, f);
  EXPECT_EQ(f.code, StatusCode::kFailSafe);
}

TEST(Status, WorstPicksTheMoreSevere) {
  const Status ok = Status::ok();
  const Status e = Status::error(Reason::kTimeout);
  const Status f = Status::fail_safe(Reason::kBusOff);
  EXPECT_EQ(tissueq::rt::worst(ok, e), e);
  EXPECT_EQ(tissueq::rt::worst(e, ok), e);
  EXPECT_EQ(tissueq::rt::worst(e, f), f);
  EXPECT_EQ(tissueq::rt::worst(f, e), f);
  // A tie keeps the first reason.
  EXPECT_EQ(tissueq::rt::worst(e, Status::error(Reason::kIoError)), e);
}

TEST(Status, EveryReasonHasADistinctName) {
  const int n = static_cast<int>(Reason::kCount);
  for (int i = 0; i < n; ++i) {
    const char* a = tissueq::rt::to_string(static_cast<Reason>(i));
    EXPECT_STRNE(a, "unknown") << i;
    for (int j = 0; j < i; ++j) {
      EXPECT_STRNE(a, tissueq::rt::to_string(static_cast<Reason>(j))) << i << " vs " << j;
    }
  }
  EXPECT_STREQ(tissueq::rt::to_string(StatusCode::kFailSafe), "fail_safe");
}
