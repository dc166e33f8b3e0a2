#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "tissueq/firmware_if/rx_queue.hpp"

namespace fi = tissueq::firmware_if;

TEST(RxDropCounter, DifferencesOfTheCumulativeCount) {
  fi::RxDropCounter c;
  EXPECT_EQ(c.advance(0), 0u);  // frames without the cmsg: nothing dropped yet
  EXPECT_EQ(c.advance(3), 3u);
  EXPECT_EQ(c.advance(3), 0u);  // the same count on the next frames
  EXPECT_EQ(c.advance(10), 7u);
  EXPECT_EQ(c.total(), 10u);
}

TEST(RxDropCounter, WrapsAsTheKernelCounter) {
  fi::RxDropCounter c;
  EXPECT_EQ(c.advance(0xFFFFFFFEu), 0xFFFFFFFEu);
  EXPECT_EQ(c.advance(5u), 7u);           // 0xFFFFFFFE -> 0xFFFFFFFF -> 0 -> ... -> 5
  EXPECT_EQ(c.advance(0u), 0xFFFFFFFBu);  // a wrap to exactly 0 (no cmsg) still adds up
  EXPECT_EQ(c.total(), 0xFFFFFFFEull + 7u + 0xFFFFFFFBull);
  c.reset();
  EXPECT_EQ(c.total(), 0u);
  EXPECT_EQ(c.advance(2u), 2u);
}

TEST(RxDropCounter, AllocatesNothing) {
  fi::RxDropCounter c;
  tissueq::test::AllocGuard g;
  std::uint64_t sum = 0;
  for (std::uint32_t i = 0; i < 1000; ++i) sum += c.advance(i * 3u);
  EXPECT_EQ(g.count(), 0u);
  EXPECT_EQ(sum, 999u * 3u);
  EXPECT_EQ(c.total(), 999u * 3u);
}

TEST(RxQueueSize, WorstCaseOfTheBus) {
  // Four axes: 4 TPDOs + EMCY + heartbeat each, 4 error frames = 28 frames a
  // cycle; max_missed_tpdo 2 -> 4 cycles -> 112 frames x 1024 B, halved.
  EXPECT_EQ(fi::rx_frames_per_cycle(4), 28u);
  EXPECT_EQ(fi::rx_cycles_behind(2), 4u);
  EXPECT_EQ(fi::rx_buffer_request_bytes(4, 2), 112 * 1024 / 2);
  EXPECT_EQ(fi::rx_frames_per_cycle(0), 4u);
  EXPECT_GT(fi::rx_buffer_request_bytes(8, 2), fi::rx_buffer_request_bytes(4, 2));
}
