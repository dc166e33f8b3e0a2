#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "tissueq/rt/mailbox.hpp"
#include "tissueq/rt/observation.hpp"

namespace rt = tissueq::rt;
using tissueq::rt::LatestMailbox;
using tissueq::rt::Observation;

TEST(LatestMailbox, EmptyUntilPublished) {
  LatestMailbox<int> m;
  int v = -1;
  EXPECT_FALSE(m.take(v));
  EXPECT_EQ(v, -1);
  m.publish(3);
  EXPECT_TRUE(m.take(v));
  EXPECT_EQ(v, 3);
  EXPECT_FALSE(m.take(v)) << "a value is taken once";
  EXPECT_EQ(m.last(), 3);
}

TEST(LatestMailbox, ReaderGetsTheNewestValue) {
  LatestMailbox<int> m;
  for (int i = 1; i <= 5; ++i) m.publish(i);
  int v = 0;
  EXPECT_TRUE(m.take(v));
  EXPECT_EQ(v, 5);
  EXPECT_EQ(m.published(), 5u);
}

// A value whose fields must always agree: a torn read would show a mismatch.
struct Checked {
  std::uint64_t seq;
  std::uint64_t copy[15];
};

TEST(LatestMailbox, ConcurrentReadsAreNeverTornAndNeverGoBack) {
  LatestMailbox<Checked> m;
  constexpr std::uint64_t kN = 200000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Checked c{};
    for (std::uint64_t i = 1; i <= kN; ++i) {
      c.seq = i;
      for (auto& x : c.copy) x = i * 2654435761u;
      m.publish(c);
    }
    done.store(true);
  });
  std::uint64_t last = 0;
  std::uint64_t reads = 0;
  bool torn = false;
  bool backwards = false;
  Checked c{};
  for (;;) {
    const bool finished = done.load();  // read before draining: nothing after it is missed
    while (m.take(c)) {
      ++reads;
      for (auto x : c.copy) torn |= (x != c.seq * 2654435761u);
      backwards |= (c.seq <= last);
      last = c.seq;
    }
    if (finished) break;
  }
  writer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_GT(reads, 0u);
  EXPECT_EQ(last, kN) << "the final value is always delivered";
}

TEST(LatestMailbox, CarriesObservations) {
  LatestMailbox<Observation> m;
  Observation o;
  o.sequence = 42;
  o.ttp[1].u = 12.5;
  o.ttp[1].valid = true;
  m.publish(o);
  Observation got;
  ASSERT_TRUE(m.take(got));
  EXPECT_EQ(got.sequence, 42u);
  EXPECT_DOUBLE_EQ(got.ttp[1].u, 12.5);
  EXPECT_FALSE(got.all_valid());
}
