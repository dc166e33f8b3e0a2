#pragma once
// The CAN frame log: every frame CanArm sends or receives (error frames too),
// pushed from the cycle into a fixed-size lock-free ring that a non-real-time
// writer (hal_can_log's CanLogWriter) drains into a can-utils log file.
//
// The ring never blocks the cycle: when it is full the frame is dropped and
// counted (FrameLog::dropped()). 8192 records (32 bytes each, 256 KiB) hold
// ~1.6 s of a 4-axis 500 Hz bus (~10 frames per cycle) if the writer stalls.
#include <cstdint>

#include "tissueq/firmware_if/frame.hpp"
#include "tissueq/rt/log_ring.hpp"

namespace tissueq::hal_can {

struct LoggedFrame {
  // CLOCK_REALTIME microseconds: the send time (clock_gettime after a successful
  // write) for tx, the kernel receive stamp (SO_TIMESTAMP) for rx. Realtime, not
  // monotonic, because can-utils logs carry wall-clock stamps.
  std::uint64_t realtime_us = 0;
  firmware_if::CanFrame frame{};
  bool tx = false;  // true: sent by us; false: received
};

using FrameLog = rt::LogRing<LoggedFrame, 8192>;

}  // namespace tissueq::hal_can
