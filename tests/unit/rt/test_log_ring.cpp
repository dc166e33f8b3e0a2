#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

#include "tissueq/rt/log_ring.hpp"

namespace rt = tissueq::rt;
using tissueq::rt::LogRing;

struct Rec {
  std::uint64_t seq;
  double value;
};

TEST(LogRing, FifoOrderAndDropsWhenFull) {
  LogRing<Rec, 4> r;
  for (std::uint64_t i = 0; i < 4; ++i) EXPECT_TRUE(r.push({i, 0.0}));
  EXPECT_FALSE(r.push({99, 0.0})) << "full: dropped, not blocked";
  EXPECT_EQ(r.dropped(), 1u);
  EXPECT_EQ(r.size(), 4u);
  Rec out{};
  for (std::uint64_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(r.pop(out));
    EXPECT_EQ(out.seq, i);
  }
  EXPECT_FALSE(r.pop(out));
  EXPECT_TRUE(r.push({5, 0.0})) << "room again after draining";
}

TEST(LogRing, ConcurrentProducerConsumerLosesNothingButWhatItCounts) {
  LogRing<Rec, 256> r;
  constexpr std::uint64_t kN = 300000;
  std::uint64_t pushed = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN; ++i) pushed += r.push({i, static_cast<double>(i)}) ? 1 : 0;
  });
  std::uint64_t got = 0;
  std::uint64_t last = 0;
  bool ordered = true;
  bool intact = true;
  Rec out{};
  auto drain = [&] {
    while (r.pop(out)) {
      ordered &= (got == 0 || out.seq > last);
      intact &= (out.value == static_cast<double>(out.seq));
      last = out.seq;
      ++got;
    }
  };
  while (got + r.dropped() < kN) drain();
  producer.join();
  drain();
  EXPECT_TRUE(ordered);
  EXPECT_TRUE(intact);
  EXPECT_EQ(got, pushed);
  EXPECT_EQ(got + r.dropped(), kN);
}
