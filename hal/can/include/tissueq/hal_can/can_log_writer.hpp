#pragma once
// The non-real-time side of the CAN frame log (tissueq::hal_can_log, not core):
// a thread that drains a FrameLog every few milliseconds and writes can-utils'
// log format, the format `candump -l` writes and `canplayer` replays:
//
//   (1436509052.249713) vcan0 18A#0F00A0860100
//
// i.e. "(seconds.microseconds) iface frame": seconds zero-padded to 10 digits;
// standard ids as 3 hex digits, extended ids as 8; error frames as 8 digits of
// the class mask with CAN_ERR_FLAG (0x20000000) set; data as upper-case hex
// pairs without separators; remote frames as "R" (or "R<dlc>" when the DLC is
// not zero). As lib.c's sprint_canframe() for classic CAN frames.
//
// The file is written to a temporary name next to `path` and renamed onto
// `path` by stop(): a run that ends without stop() (crash, exception) leaves
// no file at `path`, never a partial one that looks whole.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <thread>

#include "tissueq/hal_can/frame_log.hpp"

namespace tissueq::hal_can {

// One log line for `r` on `iface`, with its "\n", into `buf` (NUL-terminated).
// The line's length without the NUL; 0 if `n` is too small. Real-time safe
// (snprintf only; no allocation).
std::size_t format_can_log_line(const LoggedFrame& r, std::string_view iface, char* buf,
                                std::size_t n) noexcept;
// The same as a string (tools, tests).
std::string format_can_log_line(const LoggedFrame& r, std::string_view iface);

class CanLogWriter {
 public:
  // Nothing opened yet. `ring` must outlive the writer; the writer is its only
  // consumer (pop side).
  CanLogWriter(FrameLog& ring, std::string iface, std::string path);
  // Stops the thread if running. Without a successful stop() the temporary file
  // is removed: `path` is then not created (nor replaced).
  ~CanLogWriter();
  CanLogWriter(const CanLogWriter&) = delete;
  CanLogWriter& operator=(const CanLogWriter&) = delete;

  // Opens the temporary file and starts the draining thread. Throws
  // std::runtime_error naming the path and the OS error if it cannot open it,
  // or if already started.
  void start();
  // Stops the thread, writes what is left in the ring, flushes, fsyncs and
  // renames the file onto `path`. Throws std::runtime_error naming the path if
  // any write failed (the temporary file is then removed). Idempotent.
  void stop();

  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  // Frames the cycle could not push because the ring was full.
  std::uint64_t dropped() const noexcept { return ring_.dropped(); }
  const std::string& path() const noexcept { return path_; }

  // How often the thread drains the ring. 5 ms at ~5000 frames/s is ~25 records
  // per pass: far from the ring's 8192.
  static constexpr int kDrainPeriodMs = 5;

 private:
  void run() noexcept;
  void drain_once() noexcept;
  void discard() noexcept;

  FrameLog& ring_;
  std::string iface_;
  std::string path_;
  std::string tmp_;
  std::FILE* file_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0};
  bool write_failed_ = false;  // only the draining thread writes it before join
  int write_errno_ = 0;
  bool committed_ = false;
};

}  // namespace tissueq::hal_can
