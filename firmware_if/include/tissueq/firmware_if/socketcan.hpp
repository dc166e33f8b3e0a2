#pragma once
// A raw SocketCAN socket carrying CanFrame, with kernel receive timestamps
// (SO_TIMESTAMP) and the kernel's receive-queue drop count (SO_RXQ_OVFL,
// rx_queue.hpp). Linux only; not part of the pure codec (it makes system calls)
// and not real-time core: use it from I/O threads (the drive emulator, HIL
// tests, the CAN HAL backend's I/O side). No allocation after open().
#include <cstdint>

#include "tissueq/firmware_if/frame.hpp"
#include "tissueq/firmware_if/rx_queue.hpp"

namespace tissueq::firmware_if {

class SocketCan {
 public:
  SocketCan() = default;
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;
  ~SocketCan();

  // Opens and binds a CAN_RAW socket on `iface` (e.g. "vcan0") with SO_TIMESTAMP
  // and SO_RXQ_OVFL. false on failure; error() then names the call and errno text.
  bool open(const char* iface) noexcept;
  void close() noexcept;
  // SO_RCVBUF: requests `bytes` for the receive queue (the kernel doubles it and
  // clamps it to net.core.rmem_max). false + error() if refused. Not real-time.
  bool set_receive_buffer(int bytes) noexcept;
  // The receive queue's size as the kernel keeps it (getsockopt SO_RCVBUF,
  // bytes of frame truesize); -1 if closed.
  int receive_buffer() const noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }

  // Sends one frame (blocking socket write; vcan never blocks). false + error().
  bool send(const CanFrame& f) noexcept;
  // Waits up to `timeout_us` (< 0: forever) for one frame. 1: `f` and
  // `stamp_us` (kernel receive time, CLOCK_REALTIME microseconds) are filled;
  // 0: timeout or EINTR; -1: error().
  int receive(CanFrame& f, std::uint64_t& stamp_us, int timeout_us) noexcept;
  // Frames the kernel dropped on this socket's full receive queue since open(),
  // as far as received frames have reported them (rx_queue.hpp: a drop is seen
  // with the next frame queued after it).
  std::uint64_t rx_dropped() const noexcept { return drops_.total(); }

  const char* error() const noexcept { return error_; }
  // errno of the last failed call (ENOBUFS: the interface queue is full).
  int last_errno() const noexcept { return errno_; }

 private:
  void set_error(const char* what) noexcept;
  int fd_ = -1;
  int errno_ = 0;
  RxDropCounter drops_;
  char error_[160] = {};
};

// CLOCK_REALTIME in microseconds: the clock SO_TIMESTAMP stamps are on.
std::uint64_t realtime_us() noexcept;

}  // namespace tissueq::firmware_if
