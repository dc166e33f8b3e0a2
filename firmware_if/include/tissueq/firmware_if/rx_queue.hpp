#pragma once
// The CAN master's kernel receive queue: how large it is made (SO_RCVBUF) and
// how frames the kernel dropped on it are counted (SO_RXQ_OVFL). Pure,
// noexcept, no allocation; real-time safe. The socket side is socketcan.hpp.
//
// SO_RXQ_OVFL: each received frame carries (as a SOL_SOCKET / SO_RXQ_OVFL
// cmsg, absent while it is 0) the socket's cumulative drop count at the time
// the frame was queued, a uint32 that wraps. Drops are therefore seen with the
// first frame queued after them: after a burst that filled the queue, with the
// next frame once there is room again (in the servo cycle: a TPDO one cycle
// later).
#include <cstdint>

namespace tissueq::firmware_if {

// The last cumulative count seen and the drops since the socket was opened.
class RxDropCounter {
 public:
  // Takes the cumulative count carried by one frame (0 when the frame had no
  // SO_RXQ_OVFL cmsg); returns the frames dropped since the previous frame,
  // modulo 2^32 (wrap-safe: 5 after 0xFFFFFFFE is 7).
  std::uint32_t advance(std::uint32_t cumulative) noexcept {
    const std::uint32_t d = cumulative - last_;  // unsigned: wraps as the kernel's counter
    last_ = cumulative;
    total_ += d;
    return d;
  }
  // Frames dropped since reset(), summed from the differences (never wraps in practice).
  std::uint64_t total() const noexcept { return total_; }
  void reset() noexcept { *this = RxDropCounter{}; }

 private:
  std::uint32_t last_ = 0;
  std::uint64_t total_ = 0;
};

// Worst case of frames the master's socket accepts (its kernel filter) per
// servo cycle: per axis TPDO1..4, one EMCY and one heartbeat, plus four
// controller error frames for the bus.
constexpr std::uint32_t rx_frames_per_cycle(int axes) noexcept {
  return axes <= 0 ? 4u : 6u * static_cast<std::uint32_t>(axes) + 4u;
}

// What the kernel charges a received classic CAN frame against SO_RCVBUF
// (the skb's truesize): a bound, measured in the VM by
// HilRxQueue.SmallBufferDropsAreCounted (docs/hal_can_faults.md, "Receive queue").
inline constexpr std::uint32_t kRxFrameCostBytes = 1024;

// The cycles the master may fall behind with the frames still kept: the
// missed-TPDO limit, one cycle to decide the fail-safe on it, and one more so
// that the frames explaining it (an EMCY) are still read.
constexpr std::uint32_t rx_cycles_behind(std::uint32_t max_missed_tpdo) noexcept {
  return max_missed_tpdo + 2u;
}

// The SO_RCVBUF request for `axes` drives: frames per cycle x cycles behind x
// frame cost, halved because the kernel doubles the request (its bookkeeping
// share) before comparing it with the frames' truesize. The kernel clamps it
// to net.core.rmem_max; the size granted is what getsockopt reports.
constexpr int rx_buffer_request_bytes(int axes, std::uint32_t max_missed_tpdo) noexcept {
  return static_cast<int>(rx_frames_per_cycle(axes) * rx_cycles_behind(max_missed_tpdo) *
                          kRxFrameCostBytes / 2u);
}

}  // namespace tissueq::firmware_if
