// The kernel's receive-queue drops (SO_RXQ_OVFL) counted by SocketCan on a
// real SocketCAN bus: a socket with the smallest receive buffer the kernel
// allows is sent a burst without reading; the frames it then receives plus
// the drops it counted add up to the frames sent, exactly. Count-based: the
// waits only decide when to look, never the result.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <sys/socket.h>

#include <array>
#include <cstdio>

#include "hil_support.hpp"
#include "tissueq/firmware_if/rx_queue.hpp"

namespace fi = tissueq::firmware_if;

namespace {
constexpr std::uint32_t kBurstId = 0x123, kMarkerId = 0x124;

fi::CanFrame frame(std::uint32_t id, int i) {
  fi::CanFrame f{};
  f.id = id;
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(i & 0xFF);
  f.data[1] = static_cast<std::uint8_t>(i >> 8);
  return f;
}
}  // namespace

TEST(HilRxQueue, SmallBufferDropsAreCounted) {
  fi::SocketCan rx, tx;
  ASSERT_TRUE(rx.open(tissueq::hil::kIface)) << rx.error();
  ASSERT_TRUE(tx.open(tissueq::hil::kIface)) << tx.error();
  const std::array<can_filter, 2> only{can_filter{kBurstId, CAN_SFF_MASK},
                                       can_filter{kMarkerId, CAN_SFF_MASK}};
  ASSERT_EQ(::setsockopt(rx.fd(), SOL_CAN_RAW, CAN_RAW_FILTER, only.data(), sizeof only), 0);
  // 8 KiB (granted doubled: 16 KiB), room for a dozen frames or more: enough to
  // bound what the kernel charges a frame, far fewer than the burst.
  ASSERT_TRUE(rx.set_receive_buffer(8192)) << rx.error();
  const int granted = rx.receive_buffer();
  constexpr int kBurst = 200;
  for (int i = 0; i < kBurst; ++i) ASSERT_TRUE(tx.send(frame(kBurstId, i))) << tx.error();
  fi::CanFrame f;
  std::uint64_t t = 0;
  int burst_received = 0;
  while (rx.receive(f, t, 0) == 1) ++burst_received;  // what the queue held, in order
  const int held = burst_received;  // vcan queues each frame before write() returns
  // The held frames were queued before any drop: none reports one yet.
  EXPECT_EQ(rx.rx_dropped(), 0u);
  // Markers until one arrives: it carries the cumulative drop count. A marker
  // (or burst frame) the softirq queued late is counted where it arrives.
  int markers_sent = 0, markers_received = 0;
  for (int k = 0; k < 20 && markers_received == 0; ++k) {
    ASSERT_TRUE(tx.send(frame(kMarkerId, k))) << tx.error();
    ++markers_sent;
    while (markers_received == 0 && rx.receive(f, t, 2000000) == 1) {
      if (f.id == kMarkerId)
        ++markers_received;
      else
        ++burst_received;
    }
  }
  while (rx.receive(f, t, 0) == 1) (f.id == kMarkerId ? markers_received : burst_received)++;
  ASSERT_GE(markers_received, 1);
  const auto dropped = rx.rx_dropped();
  std::printf(
      "rx queue: SO_RCVBUF granted %d B, held %d of %d frames, dropped %llu (a frame costs "
      "%d..%d B)\n",
      granted, held, kBurst, static_cast<unsigned long long>(dropped),
      held > 0 ? granted / held : 0, held > 1 ? granted / (held - 1) : 0);
  EXPECT_GT(dropped, 0u);
  EXPECT_EQ(static_cast<std::uint64_t>(burst_received + markers_received) + dropped,
            static_cast<std::uint64_t>(kBurst + markers_sent));
  // kRxFrameCostBytes bounds what the kernel charges a frame (truesize t): the
  // kernel queues while the queue holds less than `granted`, so
  // (held - 1) t < granted <= held t, and t < granted / (held - 1).
  ASSERT_GT(held, 1);
  EXPECT_LE(granted, (held - 1) * static_cast<int>(fi::kRxFrameCostBytes));
}
