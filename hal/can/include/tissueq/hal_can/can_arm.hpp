#pragma once
// hal::Arm over CiA 402 CSP drives (4 gantry axes, 6 RCM joints, 8 with jaws)
// on a SocketCAN interface: the thin
// socket shell around CanMaster (which makes every decision).
//
// The socket is CAN_RAW, non-blocking, with kernel filters for our COB-ids only
// (heartbeat, EMCY, TPDO1, SDO responses of our nodes), error frames on (bus-off,
// controller, protocol, ACK), SO_TIMESTAMP, SO_RXQ_OVFL (frames the kernel drops
// on a full receive queue are counted: counters().rx_queue_dropped) and a
// receive queue sized for the bus' worst case (SO_RCVBUF,
// firmware_if::rx_buffer_request_bytes). The cycle calls make only
// non-blocking send/recv calls on fixed buffers; ENOBUFS/EAGAIN on send is
// back-pressure: counted, the rest of that cycle's frames dropped, retried by the
// next cycle (never a busy loop).
//
// Life cycle: configure() -> enable() -> { read(); write(); } per period ->
// disable(). Call pattern per cycle: read() (TPDOs of the last SYNC), then write()
// (RPDO1 to every drive, then SYNC). Not thread-safe: one thread owns the arm.
#include <cstdint>

#include "tissueq/firmware_if/socketcan.hpp"
#include "tissueq/hal/arm.hpp"
#include "tissueq/hal_can/can_master.hpp"
#include "tissueq/hal_can/frame_log.hpp"

namespace tissueq::hal_can {

class CanArm final : public hal::Arm {
 public:
  // Not real-time safe. Validates `cfg` and opens `iface` ("can0", "vcan0").
  // ok; error(kInvalidArgument): bad cfg (see validate()); error(kIoError): the
  // socket could not be opened/bound/filtered (last_error() names the call).
  rt::Status configure(const char* iface, const CanArmConfig& cfg) noexcept;

  // Start-up. Not real-time safe; blocks up to boot + SDO + enable timeouts.
  // Waits for each drive's boot-up or heartbeat, reads 0x1000/0x1018, configures
  // by SDO and reads back, NMT start, CiA 402 enable with target = actual (a
  // drive in fault gets one fault reset), then with jaw axes the jaws' close
  // (CanMaster kJawClose, jaw.hpp). ok: every axis Operation enabled (and
  // every jaw closed).
  // error(kNotConfigured): configure() missing/failed. error(kTimeout |
  // kProtocol | kDeviceFault): start-up failed; last_error() names the drive,
  // its state and its last EMCY. error(kIoError): the socket failed.
  rt::Status enable() noexcept override;
  // Shutdown. Not real-time safe; blocks up to shutdown_timeout_us (plus
  // jaw.close_timeout_us when the jaws open first: a clean run with
  // jaw.open_at_end). Quick stop, disable voltage, NMT pre-operational; a
  // closed jaw not opened stays Operation enabled, holding (can_master.hpp). ok: every drive
  // acknowledged each step. error(kTimeout): one did not (last_error() names it).
  // error(kNotConfigured): no socket.
  rt::Status disable() noexcept override;
  // Real-time safe. Quick stop (controlword 0x02) to every axis, then SYNC; the
  // arm stays in fail-safe until the next enable(). ok: sent. error(kIoError):
  // the socket refused (the drives' heartbeat consumer, if configured, stops them).
  rt::Status quick_stop() noexcept override;
  // Real-time safe. Takes every queued frame (bounded: kMaxRxPerCycle), then
  // evaluates this cycle (CanMaster::read_cycle). ok / error(kMissingFeedback) /
  // error(kNotEnabled) / fail_safe(reason) as CanMaster::read_cycle; on a new
  // fault the quick stop has been sent before read() returns.
  // error(kIoError): receiving failed (feedback then counts as missing).
  rt::Status read(hal::ArmState& out) noexcept override;
  // Real-time safe. RPDO1 (enable operation, target counts) to every drive,
  // then SYNC. ok / error(kNotEnabled | kInvalidArgument | kOutOfRange) /
  // fail_safe as CanMaster::write_cycle (in fail-safe the quick stop is re-sent);
  // error(kWouldBlock): back-pressure, the cycle's remaining frames dropped.
  // error(kIoError): another send error.
  rt::Status write(const hal::ArmCommand& cmd) noexcept override;

  // Every frame sent (stamped with CLOCK_REALTIME after the write succeeded) and
  // every frame received, error frames included (stamped with the kernel's
  // SO_TIMESTAMP), in start-up, cycles and shutdown, is pushed into `log`
  // (nullptr: off, the default). Real-time safe: the push never blocks; a full
  // ring drops the frame and counts it (log->dropped()). Set it before
  // enable(); `log` must outlive the arm or be reset to nullptr.
  void set_frame_log(FrameLog* log) noexcept { log_ = log; }

  const CanMaster& master() const noexcept { return master_; }
  // The receive queue's size the kernel granted (getsockopt SO_RCVBUF, bytes);
  // -1 before configure(). Real-time safe (no system call).
  int receive_buffer_bytes() const noexcept { return rx_buffer_bytes_; }
  // The last start-up/shutdown failure or socket error; "" if none.
  const char* last_error() const noexcept;
  // CLOCK_MONOTONIC in microseconds: the time base given to the master.
  static std::uint64_t now_us() noexcept;

  static constexpr int kMaxRxPerCycle = 64;

 private:
  rt::Status flush(fi::Outbox& out) noexcept;
  void drain() noexcept;
  void log_rx(const fi::CanFrame& f, std::uint64_t stamp_us) noexcept;
  void take(const fi::CanFrame& f, std::uint64_t stamp_us) noexcept;
  rt::Status run_until(bool shutdown) noexcept;

  fi::SocketCan bus_;
  CanMaster master_;
  bool configured_ = false;
  bool io_failed_ = false;
  int rx_buffer_bytes_ = -1;
  FrameLog* log_ = nullptr;
};

}  // namespace tissueq::hal_can
