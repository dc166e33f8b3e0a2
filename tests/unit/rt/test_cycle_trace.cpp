// rt::CycleTrace keeps the N latest-ending cycles; rt::read_thread_usage.
#include <gtest/gtest.h>

#include <vector>

#include "tissueq/rt/cycle_trace.hpp"

using tissueq::rt::CycleTrace;
using tissueq::rt::CycleTraceRecord;

namespace {

CycleTraceRecord late_by(std::uint64_t index, std::int64_t ns) {
  CycleTraceRecord r;
  r.index = index;
  r.start_ns = 1'000'000 * static_cast<std::int64_t>(index);
  r.woke_ns = r.start_ns + ns / 2;
  r.task_ns = r.start_ns + ns;
  return r;
}

}  // namespace

TEST(CycleTrace, KeepsTheSlowestInOrder) {
  CycleTrace t(3);
  const std::vector<std::int64_t> lateness = {50, 10, 900, 30, 400, 20, 700, 60};
  for (std::size_t i = 0; i < lateness.size(); ++i) t.offer(late_by(i, lateness[i]));
  EXPECT_EQ(t.offered(), lateness.size());
  ASSERT_EQ(t.size(), 3);
  std::array<CycleTraceRecord, CycleTrace::kMaxKept> out{};
  ASSERT_EQ(t.sorted(out), 3);
  EXPECT_EQ(out[0].index, 2u);
  EXPECT_EQ(out[1].index, 6u);
  EXPECT_EQ(out[2].index, 4u);
  EXPECT_EQ(out[0].lateness_ns(), 900);
  EXPECT_EQ(out[0].wakeup_ns(), 450);
}

TEST(CycleTrace, FewerThanKeepAreAllKept) {
  CycleTrace t(10);
  t.offer(late_by(1, 5));
  t.offer(late_by(2, 7));
  EXPECT_EQ(t.size(), 2);
  t.reset();
  EXPECT_EQ(t.size(), 0);
  EXPECT_EQ(t.offered(), 0u);
}

TEST(CycleTrace, KeepIsClamped) {
  EXPECT_EQ(CycleTrace(0).keep(), 1);
  EXPECT_EQ(CycleTrace(-5).keep(), 1);
  EXPECT_EQ(CycleTrace(100000).keep(), CycleTrace::kMaxKept);
}

TEST(CycleTrace, ComputeExcludesTheUsageRead) {
  CycleTraceRecord r;
  r.start_ns = 0;
  r.woke_ns = 100;
  r.usage_ns = 30;
  r.task_ns = 200;
  EXPECT_EQ(r.compute_ns(), 70);
}

TEST(ThreadUsage, ReadsThisThreadsFaults) {
  tissueq::rt::ThreadUsage a, b;
  ASSERT_TRUE(tissueq::rt::read_thread_usage(a));
  std::vector<char> touched(8 << 20);
  for (std::size_t i = 0; i < touched.size(); i += 4096) touched[i] = 1;
  asm volatile("" : : "g"(touched.data()) : "memory");  // the pages must really be touched
  ASSERT_TRUE(tissueq::rt::read_thread_usage(b));
  const tissueq::rt::ThreadUsage d = b - a;
  EXPECT_GT(d.minor_faults, 0);  // new pages were touched
  EXPECT_GE(d.voluntary_switches, 0);
  EXPECT_GE(d.involuntary_switches, 0);
}
